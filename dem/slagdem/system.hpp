// The DEM system: particles, walls, body force, neighbour list and the time loop
// (velocity Verlet: half kick, drift, forces, half kick).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "slagdem/case.hpp"
#include "slagdem/contact/pair_coeffs.hpp"
#include "slagdem/errors.hpp"
#include "slagdem/neighbor.hpp"
#include "slagdem/particles.hpp"

namespace slagdem {

namespace parallel {
class Domain;
}

struct Energies {
  double translational = 0.0;  // sum 1/2 m v^2 [J]
  double rotational = 0.0;     // sum 1/2 I w^2 [J]
  double total() const { return translational + rotational; }
};

// Walls of the case. Index into Particles::wall_hist.
enum WallIndex : int { kCylinder = 0, kZMin = 1, kZMax = 2 };

struct ContactCounts {
  std::int64_t pair_contacts = 0;   // pairs in contact at the last force evaluation
  std::int64_t wall_contacts = 0;   // particle-wall contacts at the last force evaluation
  std::int64_t pair_impacts = 0;    // contacts that started, cumulative
  std::int64_t wall_impacts = 0;
};

// A particle's first contact with a wall, recorded during the run.
struct WallImpact {
  std::int64_t id = 0;
  std::int64_t step = 0;
  double time = 0.0;            // s
  double x[3] = {0.0, 0.0, 0.0};  // position [m] (plain doubles: the record is trivially copyable)
  double normal_speed = 0.0;    // towards the wall [m/s]
  double tangential_speed = 0.0;  // along the wall [m/s]
  int wall = 0;                 // WallIndex
};

// The largest kinetic energy at the end of any step so far, and when.
struct KineticPeak {
  double energy = 0.0;  // J
  double time = 0.0;    // s
};

// Where a run stands besides its particles and their contact histories: the step and the time,
// the counters, and what the system has recorded on the way. A checkpoint stores it; a restart, a
// resumed decomposed run and a gathered image continue from it (System::restore).
struct RunRecord {
  std::int64_t step = 0;
  double time = 0.0;              // s
  std::int64_t sorts = 0;         // particle re-sorts done
  std::int64_t builds = 0;        // neighbour-list builds done
  ContactCounts counts;           // (with a decomposition: this process's; a gathered image: the totals)
  KineticPeak kinetic_peak;
  std::vector<WallImpact> impacts;  // first wall contacts, in the order they happened
};

class System;

// The force computation for one model combination (see contact/model.hpp). Built once per run.
class ForceEngine {
 public:
  virtual ~ForceEngine() = default;
  // Adds the contact forces and torques of the listed pairs `pairs` (indices into the neighbour
  // list, increasing; nullptr: all pairs) and of the wall contacts to the particles' f and torque.
  virtual void contacts(System& s, const std::vector<std::uint32_t>* pairs) = 0;
  // With a domain decomposition: the pairs `first`, the wall contacts, between() (the ghosts
  // arrive), then the pairs `second`.
  virtual void contacts_in_two_parts(System& s, const std::vector<std::uint32_t>& first,
                                     const std::vector<std::uint32_t>& second,
                                     const std::function<void()>& between) = 0;
  virtual int history_size() const = 0;
};

class System {
 public:
  explicit System(const Case& c);
  ~System();
  System(System&&) noexcept;
  System& operator=(System&&) noexcept;

  // Takes the particles (positions, velocities, spins, radius, material set; mass is derived).
  // With a domain decomposition, each process passes the particles it holds (any of them, e.g. all
  // on the first process): the first neighbour build sends each to its process.
  void set_particles(Particles p);
  // Runs this system as one part of a domain decomposition (parallel/domain.hpp): the particles
  // are then the owned ones, followed by ghosts. Call before set_particles. Without it (one
  // process) nothing here communicates.
  void attach(parallel::Domain* domain);
  parallel::Domain* domain() const { return domain_; }
  // Particles of this process (the first owned_count() of particles()); the rest are ghosts.
  std::size_t owned_count() const { return n_owned_; }
  // Builds the neighbour list and computes the forces of the initial state.
  void setup();
  // Advances `steps` time steps. Nothing outside may look at the particles in between, which
  // lets the end of one step and the start of the next share one pass over the particles.
  void advance(std::int64_t steps);
  void step() { advance(1); }
  void run(std::int64_t steps) { advance(steps); }

  // Kinetic energies of all particles (of every process: collective with a decomposition).
  Energies energies() const;
  // adds the kinetic energies of a particle of mass m, radius r, velocity v and spin w to e (the
  // one expression both sums use)
  static void add_energies(double m, double r, const Vec3& v, const Vec3& w, Energies& e) {
    e.translational += 0.5 * m * v.squaredNorm();
    e.rotational += 0.5 * (0.4 * m * r * r) * w.squaredNorm();
  }
  void add_energies(std::size_t i, Energies& e) const {
    add_energies(p_.mass[i], p_.radius[i], p_.v[i], p_.omega[i], e);
  }
  // The kinetic energies at the end of the last step(), summed during its final half kick
  // (bitwise equal to energies() then); energies() before the first step.
  Energies last_step_energies() const { return stepped_ ? step_energies_ : energies(); }
  Vec3 momentum() const;  // of all particles (collective with a decomposition)
  // Contact counts of all processes (collective with a decomposition; counts() are this process's).
  ContactCounts total_counts() const;
  // Particles of all processes (collective with a decomposition).
  std::int64_t total_particles() const;
  const Particles& particles() const { return p_; }
  Particles& particles() { return p_; }
  const Case& config() const { return case_; }
  const Geometry& geometry() const { return geom_; }
  const contact::PairTable& pairs() const { return table_; }
  const NeighborList& neighbor_list() const { return nl_; }
  const ContactCounts& counts() const { return rec_.counts; }
  // Drops every pair's contact history: the touching pairs start afresh at the next force loop, as
  // in a code that loses the history at a rebuild (a check that the history matters).
  void forget_pair_history() { nl_.forget_history(); }
  int history_size() const;

  std::int64_t step_count() const { return rec_.step; }
  double time() const { return rec_.time; }  // s
  double dt() const { return dt_; }          // s, the case's time.dt (the case owns it)
  std::int64_t sorts() const { return rec_.sorts; }           // particle re-sorts done
  std::int64_t pair_selections() const { return pair_selections_; }  // see select_near_pairs
  // with a decomposition: time spent exchanging and waiting [s]
  double communication_seconds() const { return communication_seconds_; }
  int wall_material_index() const { return wall_material_index_; }
  // first wall contacts of this process's particles, in the order they happened
  const std::vector<WallImpact>& impacts() const { return rec_.impacts; }
  const KineticPeak& kinetic_peak() const { return rec_.kinetic_peak; }
  // wall candidates: particles within reach of the wall since the last build
  const std::vector<std::uint32_t>& wall_candidates(WallIndex w) const { return near_wall_[w]; }

  // The run's record as it stands (a copy: for checkpoints and gathered images).
  RunRecord record() const;
  // Continues from a record: after the particles and the neighbour list are restored (the list's
  // build is then counted in `r.builds` already).
  void restore(RunRecord r);
  // The peak kinetic energy of a continued run (the run's output schedule keeps it).
  void restore_kinetic_peak(const KineticPeak& k) { rec_.kinetic_peak = k; }
  // Takes a kinetic energy of the current state into the peak (the initial state's: the steps
  // take their own).
  void note_kinetic_energy(double ke);
  // The force loop visits only the listed pairs that can touch (on by default); off, it visits
  // every listed pair. Same forces either way: the switch is there to check that.
  void set_pair_pruning(bool on) { prune_ = on, near_reach_ = -1.0; }
  // One flag per particle (ghosts included): 0 means f and torque are exactly +0 (cleared, and no
  // contact since); whatever adds to a particle's f or torque sets it (any non-zero: may be loaded).
  std::uint8_t* loaded_forces(std::size_t n) {
    if (loaded_.size() < n) loaded_.resize(n, 1);
    return loaded_.data();
  }
  // The pass over the particles between two steps handles two particles at a time in SIMD lanes
  // when the particles are uniform (on by default where the CPU has SSE2); off, it runs the scalar
  // loop. The same results either way: the switch is there to check that.
  void set_lane_pass(bool on) { lanes_ = on; }
  // Whether the lane pass runs for these particles (compiled in, on, and the particles uniform).
  bool lane_pass_active() const;
  // The pair contacts are evaluated two at a time in SIMD lanes (on by default where the CPU has
  // SSE2; contact/lane_math.hpp); off, one at a time. The same results either way.
  void set_lane_contacts(bool on) { lane_contacts_ = on; }
  bool lane_contacts() const;
  std::size_t visited_pair_count() const { return near_pairs_[0].size() + near_pairs_[1].size(); }
  // Called by the wall loop when particle i touches a wall for the first time, with n the wall's
  // normal into the particle: the system records the impact (WallImpact).
  void note_first_wall_contact(std::size_t i, int wall, const Vec3& n);

  // Recomputes forces and torques for the current state (used by setup and tests).
  void compute_forces();
  // Rebuilds the neighbour list now (wraps periodic z, may re-sort particles by cell).
  void rebuild(bool allow_sort = true);
  // Rebuilds the list from the stored x_build positions without moving or re-sorting
  // particles: used on restart, gives the same list as the run that wrote the checkpoint.
  void rebuild_from_build_positions(const NeighborList::Saved& history);
  // The same for a decomposed run whose particles are not yet on their processes (a restart):
  // each goes to the process of its x_build, with its pair histories from `history`.
  void distribute_from_build_positions(NeighborList::Saved history);

  // Body force of eqs. 10-11 on a particle of mass m at x (zero for `none`):
  // F = m w^2 rho (e_rho + a e_theta) = m w^2 (x - a y, y + a x, 0) for rho < r'.
  Vec3 body_force(double m, const Vec3& x) const {
    if (case_.body_force.type != BodyForceType::swirl) return Vec3::Zero();
    return Swirl(case_.body_force)(m, x);
  }
  // The swirl force with its numbers taken out of the case once (the pass over the particles keeps
  // them in registers; stores to the particles cannot change them).
  struct Swirl {
    double omega, a, cutoff2;
    explicit Swirl(const BodyForce& b)
        : omega(b.omega), a(b.tangential_ratio), cutoff2(b.cutoff_radius * b.cutoff_radius) {}
    Vec3 operator()(double m, const Vec3& x) const {
      const double rho2 = x.x() * x.x() + x.y() * x.y();
      if (rho2 >= cutoff2) return Vec3::Zero();
      const double k = m * omega * omega;
      return Vec3(k * (x.x() - a * x.y()), k * (x.y() + a * x.x()), 0.0);
    }
  };

 private:
  friend class ForceEngineAccess;  // (system.cpp: what the force loops update)
  struct PassState {
    double maxd2 = 0.0;  // largest squared displacement since the last build (first half)
    Energies e;          // kinetic energies after the second half
  };
  template <bool kBodyAndSecondHalf, bool kFirstHalf, bool kUniform>
  void pass(PassState& ps);
  // pass<...> for this system's particles: one radius and mass for all (uniform_) or each its own
  template <bool kBodyAndSecondHalf, bool kFirstHalf>
  void pass(PassState& ps) {
    if (uniform_.on) pass<kBodyAndSecondHalf, kFirstHalf, true>(ps);
    else pass<kBodyAndSecondHalf, kFirstHalf, false>(ps);
  }
  void note_uniformity();
  void end_of_step(const Energies& e);
  void rebuild_decomposed(bool allow_sort);
  void sort_by_cell_if_due(bool allow_sort);
  // with a decomposition: the largest displacement and the energies of all processes; the ghosts
  void synchronize(PassState& ps, bool ghosts);
  void finish_ghosts();  // waits for the ghosts' positions started by synchronize
  void check_displacement(double maxd2);
  void check_escape() const;
  [[noreturn]] void report_nan() const;

  Case case_;
  Geometry geom_;
  contact::PairTable table_;
  Particles p_;
  NeighborList nl_;
  std::unique_ptr<ForceEngine> engine_;
  parallel::Domain* domain_ = nullptr;
  std::size_t n_owned_ = 0;
  bool ghosts_pending_ = false;
  std::vector<std::uint32_t> interior_spans_, boundary_spans_;  // with a decomposition, see rebuild_from_build_positions
  // The listed pairs that can touch while no particle is farther than near_reach_ from its
  // position at the last build (see select_near_pairs); near_reach_ < 0: to be selected.
  std::vector<std::uint32_t> near_pairs_[2];
  double near_reach_ = -1.0;
  bool prune_ = true;
  bool lanes_ = true;
  bool lane_contacts_ = true;
  std::vector<std::uint8_t> loaded_;
  // Whether every owned particle has the same radius, mass, inverse mass and inverse inertia (as
  // doubles, exactly), and those numbers: the pass then uses them instead of reading four arrays
  // (the same operations on the same numbers). Set at every neighbour build.
  struct Uniform {
    bool on = false;
    double mass = 0.0, radius = 0.0, inv_mass = 0.0, inv_inertia = 0.0;
  } uniform_;
  void select_near_pairs();
  RunRecord rec_;
  double dt_ = 0.0;
  std::int64_t pair_selections_ = 0;
  double communication_seconds_ = 0.0;
  int wall_material_index_ = 0;
  std::vector<std::uint32_t> near_wall_[3];  // by WallIndex
  double max_disp2_ = 0.0;
  bool need_rebuild_ = true;
  bool stepped_ = false;
  Energies step_energies_;
};

}  // namespace slagdem
