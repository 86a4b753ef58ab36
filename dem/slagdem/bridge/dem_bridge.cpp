// The DEM bridge (dem_bridge.hpp): a slagdem run driven step by step from the coupled gas solver.
// The run is the Run of `slagdem run` (run/run.hpp): the same checks (the time step against the
// contacts included), run folder and output schedule; the bridge adds the particles in id order.
#include "slagdem/bridge/dem_bridge.hpp"

#include <algorithm>
#include <chrono>
#include <unordered_map>

#include <fmt/format.h>

#include "slagdem/errors.hpp"
#include "slagdem/io/case_reader.hpp"
#include "slagdem/parallel/collective.hpp"
#include "slagdem/run/run.hpp"
#include "slagdem/system.hpp"

namespace slagdem::bridge {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

struct DemRun::Impl {
  std::unique_ptr<Run> run;
  // slot k holds the particle with id ids[k]; storage index i (owned) is in slot slot_of[i]. The
  // slots are this process's particles in id order (the same after a restart, whatever the storage
  // order), renewed on several processes when a neighbour build may have moved particles between them.
  std::vector<std::int64_t> ids;
  std::unordered_map<std::int64_t, std::uint32_t> slot_by_id;
  std::vector<std::uint32_t> slot_of;
  std::int64_t sorts_seen = -1;
  std::int64_t builds_seen = -1;
  std::vector<Vec3> x, v, force;
  std::vector<double> radius, mass;
  Vec3 impulse = Vec3::Zero();
  std::string dir;  // the run folder, once there is one

  System& s() { return run->system(); }
  const Case& c() const { return run->config(); }
  bool decomposed() { return s().domain() != nullptr; }
  std::size_t owned() { return decomposed() ? s().owned_count() : s().particles().size(); }

  void init_slots() {
    builds_seen = s().neighbor_list().builds;
    reslot();
    sorts_seen = s().sorts();
    sync();
  }

  // the slots of this process's particles (in id order), their radii and masses
  void reslot() {
    const Particles& p = s().particles();
    const std::size_t n = owned();
    ids.assign(p.id.begin(), p.id.begin() + static_cast<std::ptrdiff_t>(n));
    std::sort(ids.begin(), ids.end());
    slot_by_id.clear();
    for (std::size_t k = 0; k < n; ++k) slot_by_id.emplace(ids[k], static_cast<std::uint32_t>(k));
    slot_of.resize(n);
    radius.resize(n);
    mass.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t k = slot_by_id.at(p.id[i]);
      slot_of[i] = k;
      radius[k] = p.radius[i];
      mass[k] = p.mass[i];
    }
    x.assign(n, Vec3::Zero());
    v.assign(n, Vec3::Zero());
    force.assign(n, Vec3::Zero());
  }

  // storage -> slot map after a re-sort (or, on several processes, a build), then the current
  // positions and velocities
  void sync() {
    const Particles& p = s().particles();
    if (decomposed() && s().neighbor_list().builds != builds_seen) {
      builds_seen = s().neighbor_list().builds;
      sorts_seen = s().sorts();
      reslot();
    }
    if (s().sorts() != sorts_seen) {
      sorts_seen = s().sorts();
      for (std::size_t i = 0; i < owned(); ++i) slot_of[i] = slot_by_id.at(p.id[i]);
    }
    for (std::size_t i = 0; i < owned(); ++i) {
      const std::uint32_t k = slot_of[i];
      x[k] = p.x[i];
      v[k] = p.v[i];
    }
  }

  // f with the DEM's errors as the bridge's (a physical fault names the run folder)
  template <class F>
  void guarded(F&& f) {
    try {
      f();
    } catch (...) {
      std::string message;
      const ErrorKind kind = classify(std::current_exception(), message);
      if (kind == ErrorKind::physical)
        throw PhysicalFault(fmt::format(
            "{}{}", message,
            dir.empty() ? "" : fmt::format(" (the DEM run folder {} holds the outputs up to the last checkpoint)", dir)));
      if (kind == ErrorKind::input || kind == ErrorKind::insertion) throw InputError(message);
      throw;  // (an output error, out of memory: as they are)
    }
  }
};

DemRun::DemRun() : impl_(std::make_unique<Impl>()) {}
DemRun::~DemRun() = default;

bool DemRun::join_host_mpi() { return parallel::join_running_mpi(); }

std::int64_t DemRun::step_limit() {
  try {
    return run_step_limit().value_or(0);
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
}
int DemRun::process_count() { return parallel::Comm::world().size(); }

// (setting a run up, any error but a physical fault means the case cannot be started: bad input)
namespace {
template <class F>
void setting_up(F&& f) {
  try {
    f();
  } catch (const SimulationError& e) {
    throw PhysicalFault(e.what());
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
}
}  // namespace

std::unique_ptr<DemRun> DemRun::open(const std::string& case_path, const std::vector<std::string>& overrides) {
  std::unique_ptr<DemRun> r(new DemRun());
  Impl& m = *r->impl_;
  setting_up([&] {
    Case c;
    parallel::collective(parallel::Comm::world(), [&] { c = io::read_case(case_path, overrides); });
    m.run = Run::open(c);
  });
  m.init_slots();
  return r;
}

std::unique_ptr<DemRun> DemRun::resume(const std::string& dir) {
  std::unique_ptr<DemRun> r(new DemRun());
  Impl& m = *r->impl_;
  setting_up([&] { m.run = Run::resume(dir, Run::Continuation{{}, {}, true}); });
  m.dir = dir;
  m.init_slots();
  return r;
}

const std::string& DemRun::name() const { return impl_->c().name; }
double DemRun::cylinder_radius() const { return impl_->c().domain.cylinder_radius; }
double DemRun::z_min() const { return impl_->c().domain.z_min; }
double DemRun::z_max() const { return impl_->c().domain.z_max; }
bool DemRun::periodic_z() const { return impl_->run->system().geometry().periodic_z; }
double DemRun::dt() const { return impl_->c().time.dt; }
std::int64_t DemRun::case_steps() const { return impl_->run->derived().total_steps; }
bool DemRun::has_body_force() const { return impl_->c().body_force.type == BodyForceType::swirl; }

void DemRun::create_run_folder(const std::string& dir, bool force) {
  Impl& m = *impl_;
  if (m.run->has_folder()) throw std::logic_error("DemRun: the run folder exists already");
  m.guarded([&] { m.run->create_folder(dir, force); });
  m.dir = dir;
}

bool DemRun::has_run_folder() const { return impl_->run->has_folder(); }

std::size_t DemRun::size() const { return impl_->ids.size(); }
std::int64_t DemRun::total_size() const { return parallel::Comm::world().sum(static_cast<std::int64_t>(impl_->ids.size())); }
Span<double> DemRun::x() const { return {impl_->x.data()->data(), 3 * impl_->x.size()}; }
Span<double> DemRun::v() const { return {impl_->v.data()->data(), 3 * impl_->v.size()}; }
Span<double> DemRun::radius() const { return {impl_->radius.data(), impl_->radius.size()}; }
Span<double> DemRun::mass() const { return {impl_->mass.data(), impl_->mass.size()}; }
Span<std::int64_t> DemRun::id() const { return {impl_->ids.data(), impl_->ids.size()}; }

void DemRun::step(const ForceFunction& force, std::int64_t steps) {
  Impl& m = *impl_;
  if (steps <= 0) return;
  if (force) {
    force(m.force.data()->data());
    Particles& p = m.s().particles();
    const double h = m.c().time.dt * static_cast<double>(steps);
    Vec3 imp = Vec3::Zero();
    for (std::size_t i = 0; i < m.slot_of.size(); ++i) {
      const Vec3 dv = m.force[m.slot_of[i]] * (h * p.inv_mass[i]);
      p.v[i] += dv;
      imp += p.mass[i] * dv;
    }
    m.impulse += imp;
  }
  m.guarded([&] { m.run->advance(steps); });
  m.sync();
}

void DemRun::advance(std::int64_t steps) {
  Impl& m = *impl_;
  m.guarded([&] { m.run->advance(steps); });
  m.sync();
}

void DemRun::add_velocity(const double* dv) {
  Impl& m = *impl_;
  Particles& p = m.s().particles();
  Vec3 imp = Vec3::Zero();
  for (std::size_t i = 0; i < m.slot_of.size(); ++i) {
    const double* d = dv + 3 * static_cast<std::size_t>(m.slot_of[i]);
    const Vec3 k(d[0], d[1], d[2]);
    p.v[i] += k;
    imp += p.mass[i] * k;
  }
  m.impulse += imp;
  m.sync();
}

std::array<double, 3> DemRun::external_impulse() const {
  std::vector<double> q{impl_->impulse.x(), impl_->impulse.y(), impl_->impulse.z()};
  parallel::Comm::world().sum(q);
  return {q[0], q[1], q[2]};
}
void DemRun::reset_external_impulse() { impl_->impulse = Vec3::Zero(); }

std::int64_t DemRun::step_count() const { return impl_->run->system().step_count(); }
double DemRun::time() const { return impl_->run->system().time(); }
double DemRun::kinetic_energy() const { return impl_->run->system().energies().total(); }
std::array<double, 3> DemRun::momentum() const {
  const Vec3 q = impl_->run->system().momentum();
  return {q.x(), q.y(), q.z()};
}
std::int64_t DemRun::wall_impacts() const {
  return parallel::Comm::world().sum(static_cast<std::int64_t>(impl_->run->system().impacts().size()));
}

void DemRun::checkpoint() {
  Impl& m = *impl_;
  m.guarded([&] { m.run->checkpoint(); });
}

void DemRun::write_frame() {
  Impl& m = *impl_;
  m.guarded([&] { m.run->write_frame(); });
}

void DemRun::mark_shortened(std::int64_t limit) { impl_->run->mark_shortened(limit); }

void DemRun::finish() {
  Impl& m = *impl_;
  if (!m.run->has_folder() || m.run->finished()) return;
  m.guarded([&] {
    m.run->write_due_outputs(true);
    m.run->finish();
  });
}

}  // namespace slagdem::bridge
