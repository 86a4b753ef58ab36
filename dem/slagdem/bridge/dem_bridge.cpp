// The DEM bridge (dem_bridge.hpp): a slagdem run driven step by step from the coupled gas solver.
// It reuses the run folder and output schedule of `slagdem run` (runner.hpp) and the System's
// public interface only.
#include "slagdem/bridge/dem_bridge.hpp"

#include <algorithm>
#include <chrono>
#include <unordered_map>

#include <fmt/format.h>

#include "slagdem/io/case_reader.hpp"
#include "slagdem/io/output.hpp"
#include "slagdem/parallel/collective.hpp"
#include "slagdem/parallel/domain.hpp"
#include "slagdem/run.hpp"
#include "slagdem/runner.hpp"
#include "slagdem/system.hpp"

namespace slagdem::bridge {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

struct DemRun::Impl {
  Case c;
  Derived d;
  std::unique_ptr<parallel::Domain> domain;  // on several processes
  std::unique_ptr<System> s;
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
  // run folder
  std::unique_ptr<Runner> runner;
  io::OutputSchedule sch;
  std::string dir;
  std::chrono::steady_clock::time_point t0;
  std::int64_t start_step = 0;
  bool finished = false;

  void init_slots();
  // the run folder's outputs, on the schedule of `slagdem run` (quiet: the host reports progress)
  void make_runner(const std::string& folder) {
    dir = folder;
    RunOptions opts;
    opts.quiet = true;
    runner = std::make_unique<Runner>(*s, c, fs::path(folder), opts, d.total_steps);
  }
  std::size_t owned() const { return domain ? s->owned_count() : s->particles().size(); }

  // the slots of this process's particles (in id order), their radii and masses
  void reslot() {
    const Particles& p = s->particles();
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
    const Particles& p = s->particles();
    if (domain && s->neighbor_list().builds != builds_seen) {
      builds_seen = s->neighbor_list().builds;
      sorts_seen = s->sorts;
      reslot();
    }
    if (s->sorts != sorts_seen) {
      sorts_seen = s->sorts;
      for (std::size_t i = 0; i < owned(); ++i) slot_of[i] = slot_by_id.at(p.id[i]);
    }
    for (std::size_t i = 0; i < owned(); ++i) {
      const std::uint32_t k = slot_of[i];
      x[k] = p.x[i];
      v[k] = p.v[i];
    }
  }

  // `steps` steps, stopping at every step the output schedule asks for
  void run(std::int64_t steps) {
    const std::int64_t end = s->step_count + steps;
    while (s->step_count < end) {
      std::int64_t next = end;
      if (runner) {
        next = std::min(next, std::max(sch.next_energy, s->step_count + 1));
        if (runner->frame_steps() > 0) next = std::min(next, std::max(sch.next_frame, s->step_count + 1));
        if (runner->checkpoint_steps() > 0) next = std::min(next, std::max(sch.next_checkpoint, s->step_count + 1));
      }
      guarded([&] { s->advance(next - s->step_count); });
      outputs(false);
    }
    sync();
  }

  void outputs(bool last) {
    if (runner) runner->outputs(sch, last);
  }

  template <class F>
  void guarded(F&& f) {
    try {
      f();
    } catch (const SimulationError& e) {
      throw PhysicalFault(fmt::format(
          "{}{}", e.what(),
          dir.empty() ? "" : fmt::format(" (the DEM run folder {} holds the outputs up to the last checkpoint)", dir)));
    }
  }
};

DemRun::DemRun() : impl_(std::make_unique<Impl>()) {}
DemRun::~DemRun() = default;

bool DemRun::join_host_mpi() { return parallel::join_running_mpi(); }
int DemRun::process_count() { return parallel::Comm::world().size(); }

std::unique_ptr<DemRun> DemRun::open(const std::string& case_path, const std::vector<std::string>& overrides) {
  std::unique_ptr<DemRun> r(new DemRun());
  Impl& m = *r->impl_;
  const parallel::Comm& comm = parallel::Comm::world();
  try {
    // every process reads the case; the first creates the particles and holds them until the
    // first neighbour build sends each to its process (as `slagdem run` on several processes)
    parallel::collective(comm, [&] { m.c = io::read_case(case_path, overrides); });
    Particles p;
    parallel::collective(comm, [&] { p = initial_particles(m.c); }, true);
    m.d = derive(m.c);
    m.s = std::make_unique<System>(m.c);
    if (comm.parallel()) {
      m.domain = std::make_unique<parallel::Domain>(comm);
      m.s->attach(m.domain.get());
    }
    m.s->set_particles(std::move(p));
    m.s->setup();
  } catch (const io::InputError& e) {
    throw InputError(e.what());
  } catch (const SimulationError& e) {
    throw PhysicalFault(e.what());
  } catch (const std::exception& e) {  // InsertionError and the like: the case cannot be started
    throw InputError(e.what());
  }
  m.init_slots();
  return r;
}

void DemRun::Impl::init_slots() {
  Impl& m = *this;
  m.builds_seen = m.s->neighbor_list().builds;
  m.reslot();
  m.sorts_seen = m.s->sorts;
  m.sync();
}

std::unique_ptr<DemRun> DemRun::resume(const std::string& dir) {
  std::unique_ptr<DemRun> r(new DemRun());
  Impl& m = *r->impl_;
  const parallel::Comm& comm = parallel::Comm::world();
  try {
    m.c = read_run_folder_case(dir);
    m.d = derive(m.c);
    m.s = std::make_unique<System>(m.c);
    m.domain = std::make_unique<parallel::Domain>(comm);
    load_checkpoint(dir, *m.s, *m.domain, m.sch, {});
    if (!comm.parallel()) m.domain.reset();
  } catch (const io::InputError& e) {
    throw InputError(e.what());
  } catch (const SimulationError& e) {
    throw PhysicalFault(e.what());
  }
  m.make_runner(dir);
  try {
    m.runner->continue_outputs(m.sch, true);
    // the host writes a frame with every checkpoint (the gas's write times): the checkpoint's
    // frame, dropped above as the end of the earlier segment, belongs to the continued run
    m.runner->write_frame();
  } catch (const io::OutputError& e) {
    throw InputError(e.what());
  }
  m.t0 = std::chrono::steady_clock::now();
  m.start_step = m.s->step_count;
  m.init_slots();
  return r;
}

const std::string& DemRun::name() const { return impl_->c.name; }
double DemRun::cylinder_radius() const { return impl_->c.domain.cylinder_radius; }
double DemRun::z_min() const { return impl_->c.domain.z_min; }
double DemRun::z_max() const { return impl_->c.domain.z_max; }
bool DemRun::periodic_z() const { return impl_->s->geometry().periodic_z; }
double DemRun::dt() const { return impl_->c.time.dt; }
std::int64_t DemRun::case_steps() const { return impl_->d.total_steps; }
bool DemRun::has_body_force() const { return impl_->c.body_force.type == BodyForceType::swirl; }

void DemRun::create_run_folder(const std::string& dir, bool force) {
  Impl& m = *impl_;
  if (m.runner) throw std::logic_error("DemRun: the run folder exists already");
  const parallel::Comm& comm = parallel::Comm::world();
  try {
    parallel::collective(comm, [&] {
      check_run_folder(dir, force);
      slagdem::create_run_folder(m.c, dir);
    }, true);
  } catch (const io::InputError& e) {
    throw InputError(e.what());
  }
  m.make_runner(dir);
  try {
    m.runner->at_root([&] { m.runner->open_energy(true); });
  } catch (const io::OutputError& e) {
    throw InputError(e.what());
  }
  m.sch = io::OutputSchedule{};
  m.s->kinetic_peak = {0.0, 0.0};
  m.t0 = std::chrono::steady_clock::now();
  m.start_step = m.s->step_count;
  try {
    m.outputs(false);
  } catch (const io::InputError& e) {
    throw InputError(e.what());
  }
}

bool DemRun::has_run_folder() const { return static_cast<bool>(impl_->runner); }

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
    Particles& p = m.s->particles();
    const double h = m.c.time.dt * static_cast<double>(steps);
    Vec3 imp = Vec3::Zero();
    for (std::size_t i = 0; i < m.slot_of.size(); ++i) {
      const Vec3 dv = m.force[m.slot_of[i]] * (h * p.inv_mass[i]);
      p.v[i] += dv;
      imp += p.mass[i] * dv;
    }
    m.impulse += imp;
  }
  m.run(steps);
}

void DemRun::advance(std::int64_t steps) { impl_->run(steps); }

void DemRun::add_velocity(const double* dv) {
  Impl& m = *impl_;
  Particles& p = m.s->particles();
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

std::int64_t DemRun::step_count() const { return impl_->s->step_count; }
double DemRun::time() const { return impl_->s->time; }
double DemRun::kinetic_energy() const { return impl_->s->energies().total(); }
std::array<double, 3> DemRun::momentum() const {
  const Vec3 q = impl_->s->momentum();
  return {q.x(), q.y(), q.z()};
}
std::int64_t DemRun::wall_impacts() const {
  return parallel::Comm::world().sum(static_cast<std::int64_t>(impl_->s->impacts.size()));
}

void DemRun::checkpoint() {
  Impl& m = *impl_;
  if (m.runner) m.runner->checkpoint(m.sch);
}

void DemRun::write_frame() {
  Impl& m = *impl_;
  if (m.runner) m.runner->write_frame();
}

void DemRun::finish() {
  Impl& m = *impl_;
  if (!m.runner || m.finished) return;
  m.finished = true;
  m.outputs(true);
  m.runner->set_segment(std::chrono::duration<double>(std::chrono::steady_clock::now() - m.t0).count(),
                        m.s->step_count - m.start_step);
  m.runner->finish(m.sch);
}

}  // namespace slagdem::bridge
