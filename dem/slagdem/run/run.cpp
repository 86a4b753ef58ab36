#include "slagdem/run/run.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <vector>

#include <fmt/format.h>

#include "slagdem/errors.hpp"
#include "slagdem/insertion.hpp"
#include "slagdem/io/case_reader.hpp"
#include "slagdem/io/output.hpp"
#include "slagdem/io/particle_file.hpp"
#include "slagdem/run/gather.hpp"
#include "slagdem/run/progress.hpp"
#include "slagdem/run/signals.hpp"

namespace slagdem {

namespace fs = std::filesystem;

namespace {

double clock_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Steps a contact must last at least: a Hertz contact resolved in fewer steps gains or loses energy
// at random (and a faster particle goes through the wall).
constexpr double kMinContactSteps = 10.0;

// Steps stay exact as doubles (times, t/t*).
constexpr std::int64_t kMaxSteps = std::int64_t{1} << 53;

void warn_time_step(const Case& c, const Derived& d) {
  if (d.dt_over_rayleigh > 0.2)
    std::cerr << fmt::format("slagdem: warning: time.dt = {:.3g} s is {:.3g} of the Rayleigh time {:.3g} s "
                             "(advised: at most 0.2)\n", c.time.dt, d.dt_over_rayleigh, d.rayleigh_time);
}

}  // namespace

std::int64_t steps_per_tstar(double every_tstar, double t_star, double dt) {
  if (every_tstar <= 0.0 || t_star <= 0.0) return 0;
  return std::max<std::int64_t>(1, std::llround(every_tstar * t_star / dt));
}

Particles initial_particles(const Case& c) {
  if (c.particles.insertion.type == InsertionType::file) return io::read_particle_file(c.particles.insertion.path, c);
  io::check_insertion_capacity(c);
  try {
    return c.particles.insertion.type == InsertionType::lattice ? insert_lattice_cylinder(c) : insert_random_cylinder(c);
  } catch (const InsertionError& e) {  // named like a bad value of the case: where, key, what to change
    throw InputError(fmt::format("{}: {} (at key 'particles.count')", c.where("particles.count"), e.what()));
  }
}

// The Hertz contact against the wall (t_c ~ v^-1/5) at the fastest speed the particles start with or
// the swirl gives (omega r' sqrt(1 + a^2)), at least 1 m/s, must last kMinContactSteps steps. Raised
// before the run folder is touched.
void check_time_step(const Case& c, const Particles& p) {
  const Derived d = derive(c);
  if (!(d.hertz_contact_time_wall_1ms > 0.0)) return;
  double v = 1.0;
  std::size_t fastest = p.size();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (const double vi = p.v[i].norm(); vi > v) v = vi, fastest = i;
  const BodyForce& b = c.body_force;
  const double v_swirl = b.type == BodyForceType::swirl ? b.omega * b.cutoff_radius * std::sqrt(1.0 + b.tangential_ratio * b.tangential_ratio) : 0.0;
  std::string who = "a particle at 1 m/s";
  if (v_swirl > v) {
    v = v_swirl, fastest = p.size();
    who = fmt::format("a particle at the swirl's speed omega r' sqrt(1 + a^2) = {:.3g} m/s", v);
  } else if (fastest < p.size()) {
    who = fmt::format("particle {} at ({:.6g}, {:.6g}, {:.6g}) m, moving at {:.3g} m/s at the start", p.id[fastest],
                      p.x[fastest].x(), p.x[fastest].y(), p.x[fastest].z(), v);
  }
  const double tc = d.hertz_contact_time_wall_1ms * std::pow(v, -0.2);
  if (tc / c.time.dt >= kMinContactSteps) return;
  throw SimulationError(fmt::format(
      "time step too large for the contact time, at step 0 (the start): {} hits the wall in a Hertz contact of "
      "{:.3g} s, {:.2g} steps of time.dt = {:.3g} s ({}); a contact needs at least {} steps. Set time.dt to at most "
      "{:.2g} s (the Rayleigh time is {:.3g} s)", who, tc, tc / c.time.dt, c.time.dt, c.where("time.dt"),
      kMinContactSteps, tc / kMinContactSteps, d.rayleigh_time));
}

Case read_run_folder_case(const std::string& dir_s) {
  const fs::path dir(dir_s);
  Case c;
  parallel::collective(parallel::Comm::world(), [&] {
    if (!fs::is_regular_file(dir / "case.resolved.yaml"))
      throw InputError(fmt::format("{}: not a slagdem run folder (no case.resolved.yaml)", dir_s));
    c = io::read_case((dir / "case.resolved.yaml").string());
  });
  return c;
}

std::optional<std::int64_t> run_step_limit() {
  const char* v = std::getenv("SLAGDEM_MAX_STEPS");
  if (v == nullptr || *v == '\0') return std::nullopt;
  const std::string text(v);
  std::size_t used = 0;
  long long n = 0;
  try {
    n = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || n < 1)
    throw InputError(fmt::format("SLAGDEM_MAX_STEPS (environment): expected a whole number of steps >= 1, got '{}' "
                                 "(unset it for runs to their end)", text));
  return static_cast<std::int64_t>(n);
}

bool Run::limit_steps(std::int64_t n, bool quiet) {
  const std::int64_t k = s_->step_count();
  if (n < 1 || end_step_ - k <= n) return false;
  const std::int64_t asked = end_step_;
  end_step_ = k + n;
  shortened_by_ = n;
  if (!quiet && comm_.root()) {
    const double ts = d_.t_star;
    auto at = [&](std::int64_t step) {
      return ts > 0.0 ? fmt::format("step {} (t/t* = {:.4g})", step, static_cast<double>(step) * c_.time.dt / ts)
                      : fmt::format("step {}", step);
    };
    std::cerr << fmt::format("slagdem: SLAGDEM_MAX_STEPS={}: this run ends at {} instead of {}\n", n, at(end_step_),
                             at(asked));
  }
  return true;
}

Run::Run(const Case& c)
    : comm_(parallel::Comm::world()), c_(c), d_(derive(c_)), schedule_(c_, d_), end_step_(d_.total_steps) {}

void Run::attach_domain() {
  if (!comm_.parallel()) return;
  domain_ = std::make_unique<parallel::Domain>(comm_);
  s_->attach(domain_.get());
}

std::unique_ptr<Run> Run::open(const Case& c, const std::string& out_dir, bool force) {
  std::unique_ptr<Run> r(new Run(c));
  // everything that can fail on input happens before a folder is touched; on several processes the
  // root does it and holds all particles until the first neighbour build sends them out
  Particles p;
  parallel::collective(r->comm_, [&] {
    if (!out_dir.empty()) {
      if (r->comm_.root()) r->lock_ = io::FolderLock(out_dir, "run folder");  // an existing folder (--force)
      r->locked_ = out_dir;
      RunFolder::check_new(out_dir, force);
    }
    p = initial_particles(r->c_);
    check_time_step(r->c_, p);
    warn_time_step(r->c_, r->d_);
  }, true);
  r->s_ = std::make_unique<System>(r->c_);
  r->attach_domain();
  r->s_->set_particles(std::move(p));
  r->s_->setup();
  return r;
}

void Run::create_folder(const std::string& dir, bool force) {
  if (folder_) throw std::logic_error("Run: the run folder exists already");
  parallel::collective(comm_, [&] {
    // an existing folder (force) is locked before it is checked and replaced (open() may hold it already)
    if (comm_.root() && locked_ != dir) lock_ = io::FolderLock(dir, "run folder");
    RunFolder::check_new(dir, force);
    RunFolder::create(c_, dir);
    if (comm_.root()) lock_ = io::FolderLock(dir, "run folder");  // the new folder
    locked_ = dir;
  }, true);
  folder_.emplace(dir);
  at_root([&] { folder_->open_energy(true, d_.t_star > 0.0); });
  sch_ = io::OutputSchedule{};
  s_->restore_kinetic_peak({0.0, 0.0});
  energy_row_step_ = -1;
  write_due_outputs(false);
  start_segment();
}

std::unique_ptr<Run> Run::resume(const std::string& dir, const Continuation& how) {
  const parallel::Comm& comm = parallel::Comm::world();
  io::FolderLock lock;
  parallel::collective(comm, [&] {
    if (comm.root()) lock = io::FolderLock(dir, "run folder");
  }, true);
  std::unique_ptr<Run> r(new Run(read_run_folder_case(dir)));
  r->lock_ = std::move(lock);
  r->load_checkpoint(dir, how);
  r->folder_.emplace(dir);
  // the outputs after the checkpoint's step dropped, energy.csv opened for appending, the frames
  // shared; when steps follow, the row and frame that only marked the earlier segment's end go too
  const std::int64_t k = r->s_->step_count();
  const bool continuing = how.by_host || r->end_step_ > k;
  const bool energy_at_k = !continuing || r->sch_.next_energy == k + r->schedule_.energy_every;
  const bool frame_at_k = !continuing || k == 0 ||
                          (r->schedule_.frame_steps > 0 && r->sch_.next_frame == k + r->schedule_.frame_steps);
  r->at_root([&] {
    r->folder_->rewind(k, energy_at_k, frame_at_k, *r->s_);
    r->folder_->open_energy(false);
  });
  r->folder_->share_frames(comm);
  r->energy_row_step_ = energy_at_k ? k : -1;
  r->s_->restore_kinetic_peak({r->sch_.max_kinetic_energy, r->sch_.max_kinetic_energy_time});
  // the host writes a frame with every checkpoint (the gas's write times): the checkpoint's frame,
  // dropped above as the end of the earlier segment, belongs to the continued run
  if (how.by_host) r->write_frame();
  r->start_segment();
  return r;
}

void Run::load_checkpoint(const std::string& dir_s, const Continuation& how) {
  const fs::path dir(dir_s);
  s_ = std::make_unique<System>(c_);
  // the root reads the checkpoint (written by any number of processes) into a one-process system
  std::unique_ptr<System> image;
  System& target = comm_.parallel() ? *(image = std::make_unique<System>(c_)) : *s_;
  std::optional<fs::path> ck;
  std::int64_t end = d_.total_steps;
  parallel::collective(comm_, [&] {
    std::vector<std::string> warnings;
    ck = io::find_checkpoint(dir, warnings, true);
    for (const auto& w : warnings) std::cerr << "slagdem: warning: " << w << "\n";
    if (!ck && !warnings.empty())  // there were checkpoints, and every one is damaged
      throw InputError(fmt::format(
          "{}: no usable checkpoint: every checkpoint in {}/checkpoints is damaged (set aside as *.damaged, see the "
          "warnings above), so the run cannot be continued. The folder and its outputs are kept; to run the case "
          "again from the start, into a new folder: slagdem run {}/case.resolved.yaml --out NEW_FOLDER",
          dir_s, dir_s, dir_s));
    if (!ck)
      throw InputError(fmt::format("{}: no usable checkpoint in {}/checkpoints (the run stopped before its first "
                                   "checkpoint); start it again with slagdem run CASE --out {} --force",
                                   dir_s, dir_s, dir_s));
    sch_ = io::read_checkpoint(*ck, target);
    if (how.by_host) return;  // the host decides how far it goes
    if (how.steps) {
      if (*how.steps < 0 || *how.steps > kMaxSteps - target.step_count())
        throw InputError(fmt::format("--steps {}: more steps than a run can count (at most {} in all)", *how.steps, kMaxSteps));
      end = target.step_count() + *how.steps;
    }
    if (how.end_tstar) {
      if (d_.t_star <= 0) throw InputError("--end-tstar: the case has no t* (no swirl body force); use --steps");
      const double steps = *how.end_tstar * d_.t_star / c_.time.dt;
      if (!std::isfinite(steps) || steps < 0 || steps > static_cast<double>(kMaxSteps))
        throw InputError(fmt::format("--end-tstar {}: expected a finite t/t* >= 0 of at most {:.6g} (2^53 steps of {:.3g} s)",
                                     *how.end_tstar, static_cast<double>(kMaxSteps) * c_.time.dt / d_.t_star, c_.time.dt));
      end = std::llround(steps);
    }
    if (end < target.step_count())
      throw InputError(fmt::format("{}: the checkpoint is at step {}, beyond the requested end {}", dir_s,
                                   target.step_count(), end));
  }, true);
  if (comm_.parallel()) {
    // every process takes its particles (by their x_build) and their pair histories from the root
    struct Scalars {
      io::OutputSchedule sch;
      std::int64_t step, sorts, builds;
      double time;
    } v{sch_, 0, 0, 0, 0.0};
    RunRecord rec;  // the root's: the totals of the counts and every impact
    NeighborList::Saved saved;
    attach_domain();
    if (comm_.root()) {
      rec = image->record();
      v = {sch_, rec.step, rec.sorts, rec.builds, rec.time};
      saved = image->neighbor_list().save_history(image->particles());
      s_->set_particles(image->particles());
      image.reset();
    } else {
      s_->set_particles(Particles{});
    }
    parallel::broadcast_value(comm_, v);
    sch_ = v.sch;
    s_->distribute_from_build_positions(std::move(saved));
    rec.step = v.step;  // (after the build, which counts itself)
    rec.time = v.time;
    rec.sorts = v.sorts;
    rec.builds = v.builds;
    s_->restore(std::move(rec));
  }
  parallel::broadcast_value(comm_, end);
  end_step_ = end;
  std::string name = ck->string();
  comm_.broadcast(name);
  loaded_ = name;
}

void Run::start_segment() {
  segment_start_step_ = s_->step_count();
  segment_t0_ = clock_seconds();
}

const System* Run::output_system(NeighborList::Saved* pairs) {
  if (s_->domain() == nullptr) return s_.get();
  if (gathered_step_ != s_->step_count()) {  // (the same on every process: the gathering is collective)
    gathered_ = parallel::gather_system(*s_, &gathered_histories_);
    gathered_step_ = s_->step_count();
  }
  if (pairs != nullptr) *pairs = gathered_histories_;
  return gathered_.get();
}

void Run::release_gathered() {
  gathered_.reset();
  gathered_histories_ = {};
  gathered_step_ = -1;
}

void Run::write_due_outputs(bool last) {
  if (!folder_) return;
  System& s = *s_;
  const std::int64_t k = s.step_count();
  if (k == 0) {
    const double ke = s.last_step_energies().total();
    s.note_kinetic_energy(ke);
  }
  sch_.max_kinetic_energy = s.kinetic_peak().energy;  // the peak over every step, kept by the system
  sch_.max_kinetic_energy_time = s.kinetic_peak().time;
  // a row when due, and at the last step unless it has one (a coupled run's last step: the row of
  // its interval's end, before the kick, as at every interval)
  const bool due = k >= sch_.next_energy;
  if (due || (last && energy_row_step_ != k)) {
    if (due) sch_.next_energy = k + schedule_.energy_every;
    const std::string row = io::energy_row(s, d_.t_star, folder_->tstar_column());  // collective
    at_root([&] { folder_->append_energy(row); });
    energy_row_step_ = k;
  }
  const std::int64_t fst = schedule_.frame_steps, cs = schedule_.checkpoint_steps;
  if ((fst > 0 && k >= sch_.next_frame) || last) {
    if (fst > 0 && k >= sch_.next_frame) sch_.next_frame = k + fst;
    write_frame();
  }
  if (k == 0) sch_.next_checkpoint = cs;  // checkpoints at multiples of the interval
  if ((cs > 0 && k >= sch_.next_checkpoint) || last) {
    if (cs > 0 && k >= sch_.next_checkpoint) sch_.next_checkpoint = k + cs;
    checkpoint();
  }
}

void Run::checkpoint() {
  if (!folder_) return;
  NeighborList::Saved pairs;
  const System* w = output_system(&pairs);
  at_root([&] {
    folder_->flush_energy();
    folder_->write_impacts(*w);
    folder_->write_checkpoint(*w, sch_, w == s_.get() ? nullptr : &pairs);
  });
}

void Run::write_frame() {
  if (!folder_) return;
  const std::string name = io::frame_file(s_->step_count());
  if (folder_->has_frame(name)) return;
  const System* w = output_system();
  folder_->add_frame(s_->time(), name);
  at_root([&] { folder_->write_last_frame(*w); });
}

int Run::run_to_end(bool quiet) {
  install_stop_handlers();
  start_segment();
  System& s = *s_;
  const double n = static_cast<double>(s.total_particles());  // (collective)
  std::optional<Progress> progress;
  if (!quiet && comm_.root()) progress.emplace(s.step_count(), end_step_, n, d_.t_star);
  if (s.step_count() == 0) write_due_outputs(end_step_ == 0);
  while (s.step_count() < end_step_) {
    // run up to the next step that writes something, and at most kPollSteps steps, so that a signal
    // and the progress line are handled promptly
    const std::int64_t next =
        std::min((s.step_count() / kPollSteps + 1) * kPollSteps, schedule_.next_stop(sch_, s.step_count(), end_step_));
    s.advance(next - s.step_count());
    write_due_outputs(s.step_count() == end_step_);
    if (s.step_count() != end_step_) release_gathered();  // (the last step's is kept for finish)
    // every process stops at the same step when any of them got the signal
    const int stop = comm_.parallel() ? static_cast<int>(comm_.max(static_cast<std::int64_t>(stop_signal())))
                                      : stop_signal();
    if (stop != 0) {
      checkpoint();
      // the command that continues to this segment's end (the case's end needs no option)
      const std::string more =
          end_step_ == d_.total_steps ? std::string() : fmt::format(" --steps {}", end_step_ - s.step_count());
      if (comm_.root())
        std::cerr << (progress && isatty(STDERR_FILENO) ? "\n" : "")
                  << fmt::format("slagdem: stopped by signal {} at step {}; checkpoint written. Resume with: "
                                 "slagdem restart {}{}\n", stop, s.step_count(), folder_->path().string(), more);
      return 130;
    }
    if (progress && progress->due()) progress->print(s.step_count(), s.time(), s.last_step_energies().total());
  }
  segment_wall_ = clock_seconds() - segment_t0_;
  segment_t0_ = -1.0;  // (closed)
  if (!quiet) {
    const double ke = s.last_step_energies().total();  // collective when no step was done
    if (progress) progress->finish(s.step_count(), s.time(), ke);
  }
  return 0;
}

void Run::advance(std::int64_t steps) {
  System& s = *s_;
  const std::int64_t end = s.step_count() + steps;
  while (s.step_count() < end) {
    const std::int64_t next = folder_ ? schedule_.next_stop(sch_, s.step_count(), end) : end;
    s.advance(next - s.step_count());
    write_due_outputs(false);
  }
}

void Run::finish() {
  if (!folder_ || finished_) return;
  finished_ = true;
  if (segment_t0_ >= 0.0) segment_wall_ = clock_seconds() - segment_t0_;
  at_root([&] { folder_->close_energy(); });
  {
    const System* w = output_system();
    at_root([&] { folder_->write_final_state(*w); });
    release_gathered();
  }
  const std::string json = summary_json(*s_, c_, d_, sch_,
                                        Segment{segment_wall_, s_->step_count() - segment_start_step_, shortened_by_});
  at_root([&] { folder_->write_summary(json); });
}

}  // namespace slagdem
