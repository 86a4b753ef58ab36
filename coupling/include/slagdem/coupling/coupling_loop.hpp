// The exchange loop of CFD-DEM coupling. One gas step dt_g = N dt:
//   1. the DEM runs N steps; at each it asks FluidForce for the force on every particle, computed
//      from the gas velocity u^n of the last gas step at the particle (interpolated), the void
//      fraction alpha^n of its cell and its current velocity v^k;
//   2. alpha^{n+1}, K_sl and U_s are put on the cells and the gas advances to u^{n+1} with the
//      implicit exchange source K_sl (U_s - u^{n+1}) in its momentum equation (per unit volume);
//   3. two-way only: each particle gets the velocity kick B_p (u^{n+1}_c - u^n_c) / m_p, c its cell,
//      B_p = sum_k beta_p^k dt, so that in total it felt sum_k beta_p^k (u^{n+1}_c - v_p^k) dt + the
//      interpolation part: the same u^{n+1} the gas solved for (the implicit velocity on both sides).
//
// Bookkeeping (exact up to round-off): a particle's cell c_p is the one that holds its centre at the
// start of the interval (where the void fraction located it) and stays its cell for the N steps. Per
// cell, with B_c = sum_{p in c} B_p and I_c = sum_{p in c} sum_k F_d,p^k dt (the drag impulse the
// particles received during the N steps, with u^n):
//     K_sl,c = B_c / (V_c dt_g),      U_s,c = u^n_c - I_c / B_c       (K = 0, U_s = 0 where B_c = 0).
// With "cell" interpolation I_c = sum_p sum_k beta (u^n_c - v^k) dt, so U_s,c is exactly the
// beta-weighted mean particle velocity sum beta v dt / sum beta dt; with "trilinear" U_s absorbs the
// interpolation so that the cell still gets exactly the impulse its particles received.
// The gas gets  G = sum_c V_c K_sl,c (U_s,c - u^{n+1}_c) dt_g = sum_c [B_c (u^n_c - u^{n+1}_c) - I_c],
// the particles get  P = sum_c I_c + sum_p B_p (u^{n+1}_c - u^n_c) = -G.
// beta here is the interaction model's beta (model B: beta_law / alpha). Model A's pressure-gradient
// force -V_p grad p and model B's buoyancy -rho_g V_p g act on the particles but are not part of the
// exchange (the gas balances them through its pressure term).
// One-way: the gas advances with alpha = 1, K = 0 (no particle feedback) and there is no kick.
//
// Kernel smoothing (smoothing_length sigma > 0; KernelSmoothing's weights w_ij, each column summing to
// 1): every transfer between a particle and the cells goes through the kernel of its cell c_p instead
// of c_p alone, in both directions: its solid volume, B_p and I_p are spread over the cells i by
// w_{i c_p} (B_i = sum_p w_{i c_p} B_p, ...), and it sees the gas velocity sum_i w_{i c_p} u_i (in place of
// the `interpolation`) and gets the kick B_p sum_i w_{i c_p} (u^{n+1}_i - u^n_i). The transpose pair keeps
// the bookkeeping exact: the particles get sum_p I_p + sum_i B_i (u^{n+1}_i - u^n_i) = -G. A clump's edge
// then acts on the gas over about 3 sigma instead of on the cells' faces.
//
// Several processes (CellMesh::processes()): each runs the loop with its own particles (the DEM's
// decomposition) and its view of the mesh, whose cell arrays are those of the whole mesh: the gas's
// velocity() and the exchange fields are global arrays, identical on every process. The per-cell
// sums of the particles are added over the processes; B_p and I_p are kept by particle id, so that a
// particle that changes process in the middle of an interval keeps its cell c_p and gets its whole
// kick. The report is the same on every process. Every call is then collective.
//
// The DEM side's contract (DemStepper::run_steps): call FluidForce::evaluate once at the start of each
// step with the particles' state at that time and add force * dt / m to their velocities (an
// operator-split kick of the full step), then do the DEM's own step (contacts, Verlet, ...).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "slagdem/coupling/drag.hpp"
#include "slagdem/coupling/interpolation.hpp"
#include "slagdem/coupling/mesh.hpp"
#include "slagdem/coupling/types.hpp"
#include "slagdem/coupling/void_fraction.hpp"

namespace slagdem::coupling {

struct CouplingSettings {
  std::string drag_law = "DiFelice";  // one of drag_law_names()
  InteractionModel model = InteractionModel::B;
  VoidFractionModel void_fraction = VoidFractionModel::Divided;
  // sigma [m] of the kernel smoothing (KernelSmoothing, void_fraction.hpp) of every transfer between
  // the particles and the cells (file comment); 0: none
  double smoothing_length = 0.0;
  Interpolation interpolation = Interpolation::Cell;
  bool two_way = true;                // false: one-way (the gas does not feel the particles)
  int dem_steps_per_gas_step = 100;   // N
  // M: DEM steps per drag evaluation (divides N). The DEM is stepped N/M times by M dt; the drag of
  // each such step is evaluated at its start and acts for M dt (1: every DEM step).
  int dem_steps_per_drag = 1;
  double dem_dt = 1e-8;               // dt [s]: the DEM's own time step (slagdemFoam: time.dt of the DEM case)
  GasProperties gas;
  Vec3 gravity = Vec3::Zero();        // only for model B's buoyancy [m/s^2]
};

// What the gas solver gets for one gas step (per cell).
struct ExchangeFields {
  std::vector<double> alpha;  // gas volume fraction
  std::vector<double> K;      // K_sl [kg/(m^3 s)]: the gas momentum equation gets K (U_s - u) per unit volume
  std::vector<Vec3> Us;       // U_s [m/s]
};

class GasSolver {
 public:
  virtual ~GasSolver() = default;
  // Cell-centred gas velocity of the last completed gas step (n_cells entries).
  virtual const Vec3* velocity() const = 0;
  // Cell-centred pressure gradient [Pa/m] for model A's force on particles; nullptr: zero.
  virtual const Vec3* pressure_gradient() const { return nullptr; }
  // Advance one gas step dt_g with the exchange fields (K treated implicitly).
  virtual void advance(const ExchangeFields& exchange, double dt_gas) = 0;
};

class CouplingLoop;

// The fluid force on the particles during the DEM steps of one coupling interval.
class FluidForce {
 public:
  // force[i] = beta_eff,i (u_g(x_i) - v_i) [+ -V_p grad p (A) or -rho_g V_p g (B)] for the state p
  // (same particles, same order as the loop's DEM); the DEM applies it for the time dt.
  void evaluate(const ParticleArrays& p, double dt, Vec3* force);

 private:
  friend class CouplingLoop;
  explicit FluidForce(CouplingLoop& loop) : loop_(loop) {}
  CouplingLoop& loop_;
};

class DemStepper {
 public:
  virtual ~DemStepper() = default;
  virtual ParticleArrays particles() const = 0;
  // `steps` DEM steps of the DEM's own time step (steps = M = dem_steps_per_drag), of total length
  // dt = steps dem_dt (contract in the file comment: evaluate once at the start, kick by force dt / m,
  // then the steps). The loop calls this one: a DEM that counts its steps overrides it and takes the
  // count as it is; the default hands the length to step(dt, fluid).
  virtual void run_steps(int steps, double dt, FluidForce& fluid) {
    (void)steps;
    step(dt, fluid);
  }
  // The same for a DEM that is given the length only (e.g. one step of length dt). The default, for a
  // DEM that overrides run_steps instead, throws std::logic_error.
  virtual void step(double dt, FluidForce& fluid);
  // Add dv[i] to particle i's velocity (two-way's end-of-interval kick).
  virtual void add_velocity(const Vec3* dv) = 0;
};

// Momentum bookkeeping of one coupling interval [kg m/s].
struct IntervalReport {
  Vec3 particle_drag_impulse = Vec3::Zero();  // P: drag impulse of the N steps + the kicks
  Vec3 gas_exchange = Vec3::Zero();           // G = sum_c V_c K_c (U_s,c - u^{n+1}_c) dt_g (0 one-way)
  Vec3 dem_impulse = Vec3::Zero();            // sum_c I_c (the N steps only)
  double min_alpha = 1.0;                     // of the void fraction the gas got
  std::size_t reassigned_points = 0;
};

// Where the time of the coupling intervals went [s, wall clock, since the loop was made].
struct CouplingTimes {
  double dem = 0.0;            // the DEM's own steps (contacts, integration, its outputs)
  double drag = 0.0;           // FluidForce::evaluate
  double void_fraction = 0.0;  // locating the particles, alpha
  double gas = 0.0;            // GasSolver::advance
  double exchange = 0.0;       // the per-cell sums, K_sl and U_s, the kick (and the sums over processes)
};

class CouplingLoop {
 public:
  // The meshes, the DEM and the gas must outlive the loop. The void fraction of the particles' current
  // positions is computed here (alpha^0).
  CouplingLoop(const CellMesh& mesh, const CouplingSettings& settings, DemStepper& dem, GasSolver& gas);
  // One coupling interval (N DEM steps, then the gas step and the kick).
  IntervalReport advance();

  double gas_dt() const { return settings_.dem_dt * settings_.dem_steps_per_gas_step; }
  const CouplingSettings& settings() const { return settings_; }
  const VoidFraction& void_fraction() const { return vf_; }
  const ExchangeFields& exchange() const { return ex_; }
  const DragLaw& drag_law() const { return *law_; }
  const CouplingTimes& times() const { return times_; }

 private:
  friend class FluidForce;
  void refresh_void_fraction();

  const CellMesh& mesh_;
  CouplingSettings settings_;
  DemStepper& dem_;
  GasSolver& gas_;
  std::unique_ptr<DragLaw> law_;
  FluidForce fluid_;
  std::unique_ptr<KernelSmoothing> smoothing_;  // null: none (smoothing_length 0)
  Vec3 kernel_average(const Vec3* u, CellId c) const;  // sum_i w_ic u_i
  VoidFraction vf_;             // alpha^n and the particles' cells of this interval
  ExchangeFields ex_;
  std::vector<Vec3> u_old_;     // u^n (copy: the gas overwrites its field)
  // Per-particle values, by key: the particle's index (one process) or its id (several processes:
  // then for all particles, zero for those not here, so that a particle may change process)
  bool by_id_ = false;
  std::size_t n_keys_ = 0;
  std::size_t key(const ParticleArrays& p, std::size_t i) const {
    return by_id_ ? static_cast<std::size_t>(p.id[i]) : i;
  }
  std::vector<CellId> cell_of_key_;  // c_p of this interval (all particles' on several processes)
  std::vector<double> b_;       // B_p = sum_k beta_eff dt [kg]
  std::vector<Vec3> impulse_;   // sum_k F_d dt per particle
  std::vector<Vec3> dv_;
  std::vector<CellId> hints_;
  CouplingTimes times_;
};

}  // namespace slagdem::coupling
