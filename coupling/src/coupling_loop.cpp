// The exchange loop (see coupling_loop.hpp for the scheme and its bookkeeping).
#include "slagdem/coupling/coupling_loop.hpp"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <sstream>
#include <string>
#include <stdexcept>

namespace slagdem::coupling {

Interpolation parse_interpolation(const std::string& name) {
  return parse_choice(kInterpolations, name, "interpolation");
}

const char* to_string(Interpolation m) { return choice_name(kInterpolations, m); }

void DemStepper::step(double, FluidForce&) {
  throw std::logic_error("DemStepper: this DEM steps by count (run_steps), not by a length");
}

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

void FluidForce::evaluate(const ParticleArrays& p, double dt, Vec3* force) {
  const auto t0 = std::chrono::steady_clock::now();
  CouplingLoop& L = loop_;
  if (!L.by_id_ && p.n != L.b_.size())
    throw std::logic_error("FluidForce: the particle count changed inside a coupling interval");
  const CouplingSettings& s = L.settings_;
  const Vec3* u = L.u_old_.data();
  const Vec3* grad_p = s.model == InteractionModel::A ? L.gas_.pressure_gradient() : nullptr;
  const Vec3 buoyancy_per_volume = -s.gas.density * s.gravity;  // model B: -rho_g V_p g
  DragInput in;
  in.rho_g = s.gas.density;
  in.mu_g = s.gas.viscosity;
  for (std::size_t i = 0; i < p.n; ++i) {
    const std::size_t key = L.key(p, i);
    const CellId c = L.cell_of_key_[key];
    if (c == kNoCell) throw std::logic_error("FluidForce: a particle that was not located at the interval's start");
    const Vec3 ug = L.smoothing_ ? L.kernel_average(u, c) : interpolate(L.mesh_, s.interpolation, u, p.x[i], c);
    const Vec3 w = ug - p.v[i];
    in.diameter = 2.0 * p.radius[i];
    in.slip_speed = w.norm();
    in.alpha = L.vf_.alpha[static_cast<std::size_t>(c)];
    const double beta = effective_beta(s.model, L.law_->beta(in), in.alpha);
    const Vec3 fd = beta * w;
    L.b_[key] += beta * dt;
    L.impulse_[key] += fd * dt;
    Vec3 f = fd;
    if (s.model == InteractionModel::A) {
      if (grad_p) f -= sphere_volume(p.radius[i]) * grad_p[c];
    } else {
      f += sphere_volume(p.radius[i]) * buoyancy_per_volume;
    }
    force[i] = f;
  }
  L.times_.drag += seconds_since(t0);
}

CouplingLoop::CouplingLoop(const CellMesh& mesh, const CouplingSettings& settings, DemStepper& dem,
                           GasSolver& gas)
    : mesh_(mesh), settings_(settings), dem_(dem), gas_(gas), law_(make_drag_law(settings.drag_law)),
      fluid_(*this) {
  if (settings_.dem_steps_per_gas_step < 1 || !(settings_.dem_dt > 0.0))
    throw std::invalid_argument("coupling: need dem_steps_per_gas_step >= 1 and dem_dt > 0");
  if (settings_.dem_steps_per_drag < 1 || settings_.dem_steps_per_gas_step % settings_.dem_steps_per_drag != 0)
    throw std::invalid_argument("coupling: dem_steps_per_drag must be >= 1 and divide dem_steps_per_gas_step");
  if (!(settings_.gas.density > 0.0) || !(settings_.gas.viscosity > 0.0))
    throw std::invalid_argument("coupling: need gas density > 0 and viscosity > 0");
  if (!(settings_.smoothing_length >= 0.0) || !std::isfinite(settings_.smoothing_length))
    throw std::invalid_argument("coupling: the kernel's smoothing length must be >= 0 [m] (0: none)");
  if (settings_.smoothing_length > 0.0) smoothing_ = std::make_unique<KernelSmoothing>(mesh_, settings_.smoothing_length);
  by_id_ = mesh_.processes().parallel();
  if (by_id_) {
    const ParticleArrays p = dem_.particles();
    if (p.n > 0 && p.id == nullptr) throw std::logic_error("coupling on several processes: the DEM gives no particle ids");
    std::int64_t top_and_negative[2] = {-1, 0};  // the largest id; whether an id is negative
    double count = static_cast<double>(p.n);
    for (std::size_t i = 0; i < p.n; ++i) {
      top_and_negative[0] = std::max(top_and_negative[0], p.id[i]);
      if (p.id[i] < 0) top_and_negative[1] = 1;
    }
    mesh_.processes().max(top_and_negative, 2);  // every process decides alike
    mesh_.processes().sum(&count, 1);
    const std::int64_t top = top_and_negative[0];
    if (top_and_negative[1] != 0) throw std::invalid_argument("coupling: a particle with a negative id");
    // per-particle sums are kept in arrays indexed by id on every process
    if (static_cast<double>(top) >= 4.0 * count + 1024.0)
      throw std::invalid_argument("coupling on several processes: the particle ids must be about 0 .. n-1 (the "
                                  "largest is " + std::to_string(top) + " for " + std::to_string(static_cast<long long>(count)) +
                                  " particles)");
    n_keys_ = static_cast<std::size_t>(top + 1);
  }
  refresh_void_fraction();
}

void CouplingLoop::refresh_void_fraction() {
  const auto t0 = std::chrono::steady_clock::now();
  const ParticleArrays p = dem_.particles();
  // each particle's cell of the last interval as the guess of its lookup
  hints_.assign(p.n, kNoCell);
  for (std::size_t i = 0; i < p.n; ++i) {
    const std::size_t k = key(p, i);
    if (k < cell_of_key_.size()) hints_[i] = cell_of_key_[k];
  }
  compute_void_fraction(mesh_, settings_.void_fraction, p, vf_, hints_.data(), smoothing_.get());
  if (!(vf_.min_alpha > 0.0)) {
    std::ostringstream s;
    s << "coupling: the particles' volume exceeds the volume of gas cell " << vf_.min_alpha_cell
      << " (alpha = " << vf_.min_alpha << "); use a coarser gas mesh, the 'divided' void fraction or a longer smoothing length";
    throw std::runtime_error(s.str());
  }
  if (!by_id_) {
    n_keys_ = p.n;
    cell_of_key_ = vf_.particle_cell;
    times_.void_fraction += seconds_since(t0);
    return;
  }
  cell_of_key_.assign(n_keys_, kNoCell);
  for (std::size_t i = 0; i < p.n; ++i) cell_of_key_[static_cast<std::size_t>(p.id[i])] = vf_.particle_cell[i];
  mesh_.processes().max(cell_of_key_.data(), n_keys_);
  times_.void_fraction += seconds_since(t0);
}

Vec3 CouplingLoop::kernel_average(const Vec3* u, CellId c) const {
  const KernelSmoothing::Column col = smoothing_->column(c);
  Vec3 s = Vec3::Zero();
  for (std::size_t q = 0; q < col.size; ++q) s += col.weight[q] * u[static_cast<std::size_t>(col.cell[q])];
  return s;
}

IntervalReport CouplingLoop::advance() {
  const Processes& procs = mesh_.processes();
  const std::size_t nc = mesh_.n_cells();
  if (!by_id_ && dem_.particles().n != n_keys_) refresh_void_fraction();  // particles were added or removed
  const Vec3* ug = gas_.velocity();
  u_old_.assign(ug, ug + nc);
  b_.assign(n_keys_, 0.0);
  impulse_.assign(n_keys_, Vec3::Zero());

  // 1. N DEM steps with u^n, alpha^n
  const int m = settings_.dem_steps_per_drag;
  const double drag0 = times_.drag;
  auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < settings_.dem_steps_per_gas_step / m; ++k) dem_.run_steps(m, settings_.dem_dt * m, fluid_);
  times_.dem += seconds_since(t0) - (times_.drag - drag0);
  t0 = std::chrono::steady_clock::now();

  // 2. exchange fields from the interval's sums (of all processes: a particle that changed process
  // during the interval has parts of its sums on both)
  const double dtg = gas_dt();
  std::vector<double> bsum(nc, 0.0);
  std::vector<Vec3> isum(nc, Vec3::Zero());
  IntervalReport rep;
  for (std::size_t k = 0; k < n_keys_; ++k) {
    if (cell_of_key_[k] == kNoCell) continue;
    rep.dem_impulse += impulse_[k];
    if (smoothing_) {  // spread from the particle's cell by the kernel's weights
      const KernelSmoothing::Column col = smoothing_->column(cell_of_key_[k]);
      for (std::size_t q = 0; q < col.size; ++q) {
        const auto c = static_cast<std::size_t>(col.cell[q]);
        bsum[c] += col.weight[q] * b_[k];
        isum[c] += col.weight[q] * impulse_[k];
      }
      continue;
    }
    const auto c = static_cast<std::size_t>(cell_of_key_[k]);
    bsum[c] += b_[k];
    isum[c] += impulse_[k];
  }
  if (procs.parallel()) {
    procs.sum(bsum.data(), nc);
    procs.sum(isum.data()->data(), 3 * nc);
    procs.sum(rep.dem_impulse.data(), 3);
    procs.sum(b_.data(), n_keys_);  // each particle's whole B_p, for its kick
  }
  const std::vector<CellId> cells = cell_of_key_;  // this interval's cells (for the kick)
  times_.exchange += seconds_since(t0);
  refresh_void_fraction();                         // alpha^{n+1} at the new positions
  t0 = std::chrono::steady_clock::now();
  ex_.alpha.assign(nc, 1.0);
  ex_.K.assign(nc, 0.0);
  ex_.Us.assign(nc, Vec3::Zero());
  if (settings_.two_way) {
    ex_.alpha = vf_.alpha;
    for (std::size_t c = 0; c < nc; ++c) {
      if (bsum[c] > 0.0) {
        ex_.K[c] = bsum[c] / (mesh_.cell_volume(static_cast<CellId>(c)) * dtg);
        ex_.Us[c] = u_old_[c] - isum[c] / bsum[c];
      }
    }
  }
  rep.min_alpha = settings_.two_way ? vf_.min_alpha : 1.0;
  rep.reassigned_points = vf_.reassigned_points;

  // 3. the gas step
  times_.exchange += seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  gas_.advance(ex_, dtg);
  times_.gas += seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  if (!settings_.two_way) {
    rep.particle_drag_impulse = rep.dem_impulse;
    times_.exchange += seconds_since(t0);
    return rep;
  }
  const Vec3* un = gas_.velocity();
  for (std::size_t c = 0; c < nc; ++c) {
    if (ex_.K[c] > 0.0)
      rep.gas_exchange += mesh_.cell_volume(static_cast<CellId>(c)) * ex_.K[c] * (ex_.Us[c] - un[c]) * dtg;
  }
  // 4. the kick: the particles' drag with the u^{n+1} the gas solved for
  std::vector<Vec3> du_cell(nc);  // u^{n+1} - u^n on the cells
  for (std::size_t c = 0; c < nc; ++c) du_cell[c] = un[c] - u_old_[c];
  const ParticleArrays p1 = dem_.particles();
  dv_.assign(p1.n, Vec3::Zero());
  Vec3 kicks = Vec3::Zero();
  for (std::size_t i = 0; i < p1.n; ++i) {
    const std::size_t k = key(p1, i);
    // with the kernel: the kernel average of the change, the transpose of the spreading
    const Vec3 di = b_[k] * (smoothing_ ? kernel_average(du_cell.data(), cells[k])
                                        : du_cell[static_cast<std::size_t>(cells[k])]);
    dv_[i] = di / p1.mass[i];
    kicks += di;
  }
  procs.sum(kicks.data(), 3);
  rep.particle_drag_impulse = rep.dem_impulse + kicks;
  dem_.add_velocity(dv_.data());
  times_.exchange += seconds_since(t0);
  return rep;
}

}  // namespace slagdem::coupling
