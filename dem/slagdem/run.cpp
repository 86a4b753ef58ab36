#include "slagdem/run.hpp"

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "slagdem/insertion.hpp"
#include "slagdem/io/case_reader.hpp"
#include "slagdem/io/checkpoint.hpp"
#include "slagdem/io/output.hpp"
#include "slagdem/io/particle_file.hpp"
#include "slagdem/parallel/collective.hpp"
#include "slagdem/parallel/domain.hpp"
#include "slagdem/parallel/gather.hpp"
#include "slagdem/system.hpp"

namespace slagdem {

namespace fs = std::filesystem;
using io::InputError;

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

std::int64_t steps_per_tstar(double every_tstar, double t_star, double dt) {
  if (every_tstar <= 0.0 || t_star <= 0.0) return 0;
  return std::max<std::int64_t>(1, std::llround(every_tstar * t_star / dt));
}


// The processes of a run: one, or those of the system's domain decomposition.
const parallel::Comm& comm_of(const System& s) {
  return s.domain() != nullptr ? s.domain()->comm() : parallel::Comm::world();
}

// Runs the time loop and writes the outputs. With a domain decomposition every process runs it
// in step; the outputs are gathered (parallel/gather.hpp) and written by the root, and an error
// in writing them ends every process the same way (parallel::collective).
class Runner {
 public:
  static constexpr std::int64_t kPollSteps = 256;

  Runner(System& s, const Case& c, fs::path dir, const RunOptions& opts, std::int64_t end_step)
      : s_(s), c_(c), d_(derive(c)), dir_(std::move(dir)), opts_(opts), end_step_(end_step), comm_(comm_of(s)) {
    frame_steps_ = steps_per_tstar(c.output.frame_every_tstar, d_.t_star, c.time.dt);
    ckpt_steps_ = steps_per_tstar(c.output.checkpoint_every_tstar, d_.t_star, c.time.dt);
  }

  // f at the root only (every process when there is one); its error is every process's.
  template <class F>
  void at_root(F&& f) {
    parallel::collective(comm_, std::forward<F>(f), true);
  }
  // The system to write from: the system itself, or the particles of every process gathered at
  // the root (nullptr elsewhere). Collective.
  const System* output_system(bool with_history, std::unique_ptr<System>& holder) {
    if (s_.domain() == nullptr) return &s_;
    holder = parallel::gather_system(s_, with_history);
    return holder.get();
  }

  // Writes the outputs of the current step that the schedule asks for.
  void outputs(io::OutputSchedule& sch, bool last) {
    const std::int64_t k = s_.step_count;
    if (k == 0) {
      const double ke = s_.last_step_energies().total();
      if (ke > s_.kinetic_peak.energy) s_.kinetic_peak = {ke, s_.time};
    }
    sch.max_kinetic_energy = s_.kinetic_peak.energy;  // the peak over every step, kept by the system
    sch.max_kinetic_energy_time = s_.kinetic_peak.time;
    if (k >= sch.next_energy || last) {
      if (k >= sch.next_energy) sch.next_energy = k + c_.output.energy_every;
      const std::string row = io::energy_row(s_, d_.t_star);  // collective
      at_root([&] {
        energy_ << row;
        check_energy();
      });
    }
    if ((frame_steps_ > 0 && k >= sch.next_frame) || last) {
      if (frame_steps_ > 0 && k >= sch.next_frame) sch.next_frame = k + frame_steps_;
      write_frame();
    }
    if (k == 0) sch.next_checkpoint = ckpt_steps_;  // checkpoints at multiples of the interval
    if ((ckpt_steps_ > 0 && k >= sch.next_checkpoint) || last) {
      if (ckpt_steps_ > 0 && k >= sch.next_checkpoint) sch.next_checkpoint = k + ckpt_steps_;
      checkpoint(sch);
    }
  }

  // A checkpoint and the outputs that must agree with it (energy rows so far, the impacts).
  void checkpoint(const io::OutputSchedule& sch) {
    std::unique_ptr<System> holder;
    const System* w = output_system(true, holder);
    at_root([&] {
      energy_.flush();
      check_energy();
      io::write_file_atomic(dir_ / "wall_impacts.csv", io::wall_impacts_csv(*w));
      io::write_checkpoint(dir_, *w, sch);
    });
  }

  void write_frame() {
    const std::string name = io::frame_file(s_.step_count);
    if (!frames_.empty() && frames_.back().second == name) return;
    std::unique_ptr<System> holder;
    const System* w = output_system(false, holder);
    frames_.emplace_back(s_.time, name);
    at_root([&] {
      io::write_particle_vtp(*w, dir_ / name);
      io::write_file_atomic(dir_ / "particles.pvd", io::particle_pvd(frames_));
    });
  }

  int loop(io::OutputSchedule& sch) {
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);
    const bool tty = isatty(STDERR_FILENO);
    const auto t0 = std::chrono::steady_clock::now();
    auto last_print = t0;
    const std::int64_t start_step = s_.step_count;
    const double n = static_cast<double>(s_.total_particles());
    s_.kinetic_peak = {sch.max_kinetic_energy, sch.max_kinetic_energy_time};
    if (start_step == 0) outputs(sch, end_step_ == 0);
    while (s_.step_count < end_step_) {
      // run up to the next step that writes something, and at most kPollSteps steps, so that
      // a signal and the progress line are handled promptly
      std::int64_t next = std::min(end_step_, (s_.step_count / kPollSteps + 1) * kPollSteps);
      next = std::min(next, std::max(sch.next_energy, s_.step_count + 1));
      if (frame_steps_ > 0) next = std::min(next, std::max(sch.next_frame, s_.step_count + 1));
      if (ckpt_steps_ > 0) next = std::min(next, std::max(sch.next_checkpoint, s_.step_count + 1));
      s_.advance(next - s_.step_count);
      outputs(sch, s_.step_count == end_step_);
      // every process stops at the same step when any of them got the signal
      const int stop = comm_.parallel() ? static_cast<int>(comm_.max(static_cast<std::int64_t>(g_stop_signal)))
                                        : static_cast<int>(g_stop_signal);
      if (stop != 0) {
        checkpoint(sch);
        // the command that continues to this segment's end (the case's end needs no option)
        const std::string more =
            end_step_ == d_.total_steps ? std::string() : fmt::format(" --steps {}", end_step_ - s_.step_count);
        if (comm_.root())
          std::cerr << (tty ? "\n" : "")
                    << fmt::format("slagdem: stopped by signal {} at step {}; checkpoint written. Resume with: "
                                   "slagdem restart {}{}\n", stop, s_.step_count, dir_.string(), more);
        return 130;
      }
      if (!opts_.quiet && comm_.root()) {
        const auto now = std::chrono::steady_clock::now();
        const double since = std::chrono::duration<double>(now - last_print).count();
        if (since >= (tty ? 1.0 : 30.0)) {
          last_print = now;
          progress(t0, now, start_step, n, tty, s_.last_step_energies().total());
        }
      }
    }
    wall_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    steps_done_ = s_.step_count - start_step;
    if (!opts_.quiet) {
      const double ke = s_.last_step_energies().total();  // collective when no step was done
      if (comm_.root()) {
        progress(t0, std::chrono::steady_clock::now(), start_step, n, tty, ke);
        if (tty) std::cerr << "\n";
      }
    }
    return 0;
  }

  // (at the root only; ke: the kinetic energy of the last step)
  void progress(std::chrono::steady_clock::time_point t0, std::chrono::steady_clock::time_point now,
                std::int64_t start_step, double n, bool tty, double ke) const {
    const double el = std::chrono::duration<double>(now - t0).count();
    const double done = static_cast<double>(s_.step_count - start_step);
    const double rate = el > 0.0 ? done * n / el : 0.0;
    const double left = done > 0.0 ? el / done * static_cast<double>(end_step_ - s_.step_count) : 0.0;
    const std::string line = fmt::format(
        "step {}/{}  t = {:.4e} s  t/t* = {:.3f}  K = {:.4e} J  {:.3e} particle-steps/s  left {}", s_.step_count,
        end_step_, s_.time, d_.t_star > 0 ? s_.time / d_.t_star : 0.0, ke, rate,
        left >= 3600 ? fmt::format("{:.1f} h", left / 3600) : left >= 60 ? fmt::format("{:.1f} min", left / 60)
                                                                           : fmt::format("{:.0f} s", left));
    if (tty) std::cerr << "\r" << line << "\x1b[K" << std::flush;
    else std::cerr << line << "\n";
  }

  // Restart: brings the folder back to the checkpoint. Drops the energy rows and frames written after
  // it (a run stopped between checkpoints; an unfinished last line of a killed run), and, when the run
  // continues, the row and frame that only marked the end of the earlier segment (off the schedule), so
  // that the continued folder is the one of a run that never stopped. Rewrites the frame list and the
  // impacts of the checkpoint.
  void resume_outputs(const io::OutputSchedule& sch, bool continuing) {
    const std::int64_t k = s_.step_count;
    const bool energy_at_k = !continuing || sch.next_energy == k + c_.output.energy_every;
    const bool frame_at_k = !continuing || k == 0 || (frame_steps_ > 0 && sch.next_frame == k + frame_steps_);
    const fs::path ef = dir_ / "energy.csv";
    std::ifstream in(ef, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: missing or unreadable; the run folder cannot be continued", ef.string()));
    const std::string text(std::istreambuf_iterator<char>(in), {});
    std::string kept;
    std::size_t pos = 0;
    for (int lineno = 1; pos < text.size(); ++lineno) {
      const std::size_t eol = text.find('\n', pos);
      if (eol == std::string::npos) break;  // an unfinished last line (the run was killed while writing it)
      const std::string_view line(text.data() + pos, eol - pos);
      if (lineno == 1) {
        if (line != io::kEnergyHeader)
          throw InputError(fmt::format("{}:1: not the header of energy.csv (expected {})", ef.string(), io::kEnergyHeader));
      } else {
        std::int64_t st = -1;
        const auto [p, ec] = std::from_chars(line.data(), line.data() + line.size(), st);
        if (ec != std::errc() || p == line.data() + line.size() || *p != ',')
          throw InputError(fmt::format("{}:{}: not a row of energy.csv (it starts with the step number)", ef.string(), lineno));
        if (st > k || (st == k && !energy_at_k)) break;  // rows are in step order
      }
      kept.append(text, pos, eol + 1 - pos);
      pos = eol + 1;
    }
    if (kept.empty())
      throw InputError(fmt::format("{}: empty; the run folder cannot be continued", ef.string()));
    io::write_file_atomic(ef, kept);

    const fs::path pdir = dir_ / "particles";
    fs::create_directories(pdir);
    for (const auto& e : fs::directory_iterator(pdir)) {
      const std::optional<std::int64_t> st = io::frame_step(e.path());
      if (!st) continue;
      if (*st > k || (*st == k && !frame_at_k)) fs::remove(e.path());
      else frames_.emplace_back(static_cast<double>(*st) * s_.dt, io::frame_file(*st));
    }
    std::sort(frames_.begin(), frames_.end());
    io::write_file_atomic(dir_ / "particles.pvd", io::particle_pvd(frames_));
    io::write_file_atomic(dir_ / "wall_impacts.csv", io::wall_impacts_csv(s_));
  }

  void open_energy(bool fresh) {
    energy_.open(dir_ / "energy.csv", fresh ? std::ios::trunc : std::ios::app);
    check_energy();
    if (fresh) energy_ << io::kEnergyHeader << "\n";
  }

  void check_energy() const {
    if (!energy_)
      throw io::OutputError(fmt::format("cannot write {}: {}", (dir_ / "energy.csv").string(),
                                        errno != 0 ? std::strerror(errno) : "write failed"));
  }

  void finish(const io::OutputSchedule& sch) {
    at_root([&] {
      energy_.close();
      check_energy();
    });
    {
      std::unique_ptr<System> holder;
      const System* w = output_system(false, holder);
      at_root([&] { io::write_particle_csv(*w, dir_ / "final_state.csv"); });
    }
    const Energies e = s_.energies();
    const ContactCounts cc = s_.total_counts();
    const std::int64_t n = s_.total_particles();
    const std::string par = parallel_summary();
    const double rate = wall_seconds_ > 0 ? static_cast<double>(steps_done_) * static_cast<double>(n) / wall_seconds_ : 0.0;
    const std::string json = fmt::format(
        "{{\n  \"name\": \"{}\",\n  \"particles\": {},\n  \"steps\": {},\n  \"dt\": {:.17g},\n  \"time\": {:.17g},\n"
        "  \"t_star\": {:.17g},\n  \"t_over_tstar\": {:.17g},\n  \"models\": {{\"normal\": \"{}\", \"tangential\": \"{}\", "
        "\"rolling\": \"{}\", \"cohesion\": \"{}\"}},\n  \"steps_this_segment\": {},\n  \"wall_seconds\": {:.6g},\n"
        "  \"particle_steps_per_second\": {:.6g},\n  \"max_kinetic_energy\": {:.17g},\n  \"max_kinetic_energy_time\": {:.17g},\n"
        "  \"final_kinetic_energy\": {:.17g},\n  \"final_kinetic_energy_translational\": {:.17g},\n"
        "  \"final_kinetic_energy_rotational\": {:.17g},\n  \"pair_impacts\": {},\n  \"wall_impacts\": {},\n"
        "  \"pair_contacts\": {},\n  \"wall_contacts\": {},\n  \"neighbor_builds\": {},\n  \"particle_sorts\": {}{}\n}}\n",
        c_.name, n, s_.step_count, c_.time.dt, s_.time, d_.t_star,
        d_.t_star > 0 ? s_.time / d_.t_star : 0.0, c_.models.normal, c_.models.tangential, c_.models.rolling,
        c_.models.cohesion, steps_done_, wall_seconds_, rate, sch.max_kinetic_energy, sch.max_kinetic_energy_time,
        e.total(), e.translational, e.rotational, cc.pair_impacts, cc.wall_impacts, cc.pair_contacts, cc.wall_contacts,
        s_.neighbor_list().builds, s_.sorts, par);
    at_root([&] { io::write_file_atomic(dir_ / "summary.json", json); });
  }

  // The decomposition's entries of summary.json (collective): processes, and per process the
  // particles and ghosts at the end, the seconds spent computing and communicating (waiting
  // included) in the time loop; empty for one process.
  std::string parallel_summary() const {
    const parallel::Domain* dom = s_.domain();
    if (dom == nullptr) return {};
    const double mine[4] = {static_cast<double>(s_.owned_count()), static_cast<double>(dom->ghost_count()),
                            wall_seconds_ - s_.communication_seconds, s_.communication_seconds};
    const std::vector<double> all = comm_.all_gather(mine, 4);
    const std::int64_t migrated = comm_.sum(dom->migrated());
    const auto list = [&](int k, const char* f) {
      std::string out;
      for (std::size_t r = static_cast<std::size_t>(k); r < all.size(); r += 4)
        out += fmt::format(fmt::runtime(r == static_cast<std::size_t>(k) ? std::string(f) : ", " + std::string(f)), all[r]);
      return "[" + out + "]";
    };
    const auto imbalance = [&](int k) {
      double mx = 0.0, sum = 0.0;
      for (std::size_t r = static_cast<std::size_t>(k); r < all.size(); r += 4) mx = std::max(mx, all[r]), sum += all[r];
      return sum > 0.0 ? mx * static_cast<double>(comm_.size()) / sum : 1.0;
    };
    return fmt::format(",\n  \"processes\": {},\n  \"decomposition\": \"azimuthal sectors, balanced by particle count at "
                       "every neighbour build\",\n  \"particles_per_process\": {},\n  \"ghosts_per_process\": {},\n"
                       "  \"compute_seconds_per_process\": {},\n  \"communication_seconds_per_process\": {},\n"
                       "  \"imbalance_particles\": {:.6g},\n  \"imbalance_compute_seconds\": {:.6g},\n  \"migrations\": {}",
                       comm_.size(), list(0, "{:.0f}"), list(1, "{:.0f}"), list(2, "{:.6g}"), list(3, "{:.6g}"), imbalance(0),
                       imbalance(2), migrated);
  }

  // The root's list of frames (read from the folder on restart) on every process.
  void share_frames() {
    if (!comm_.parallel()) return;
    std::string b;
    for (const auto& [t, name] : frames_) b += fmt::format("{:a}\t{}\n", t, name);
    comm_.broadcast(b);
    frames_.clear();
    std::istringstream in(b);
    for (std::string line; std::getline(in, line);) {
      const std::size_t tab = line.find('\t');
      frames_.emplace_back(std::strtod(line.substr(0, tab).c_str(), nullptr), line.substr(tab + 1));
    }
  }

  std::vector<std::pair<double, std::string>> frames_;
  const System& system() const { return s_; }

 private:
  System& s_;
  const Case& c_;
  Derived d_;
  fs::path dir_;
  RunOptions opts_;
  std::int64_t end_step_;
  std::int64_t frame_steps_ = 0, ckpt_steps_ = 0;
  const parallel::Comm& comm_;
  std::ofstream energy_;
  double wall_seconds_ = 0.0;
  std::int64_t steps_done_ = 0;
};

void warn_time_step(const Case& c) {
  const Derived d = derive(c);
  if (d.dt_over_rayleigh > 0.2)
    std::cerr << fmt::format("slagdem: warning: time.dt = {:.3g} s is {:.2f} of the Rayleigh time {:.3g} s "
                             "(advised: at most 0.2)\n", c.time.dt, d.dt_over_rayleigh, d.rayleigh_time);
}

// Steps a contact must last at least: a Hertz contact resolved in fewer steps gains or loses energy
// at random (and a faster particle goes through the wall).
constexpr double kMinContactSteps = 10.0;

// Refuses a time step too large for the contacts the run will have: the Hertz contact against the
// wall (t_c ~ v^-1/5) at the fastest speed the particles start with or the swirl gives
// (omega r' sqrt(1 + a^2)), at least 1 m/s, must last kMinContactSteps steps. A physical fault
// (exit 3), raised before the run folder is touched.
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

int report_fault(const SimulationError& e, const fs::path& dir, const System& s) {
  const Case& c = s.config();
  const Derived d = derive(c);
  std::string more;
  // a particle whose centre is beyond the wall went through it within a step
  const Particles& p = s.particles();
  for (std::size_t i = 0; i < s.owned_count(); ++i) {
    const double rho = std::hypot(p.x[i].x(), p.x[i].y());
    if (rho > c.domain.cylinder_radius) {
      more += fmt::format("\nParticle {} is outside the cylinder (at radius {:.6g} m > {:.6g} m): it went through the "
                          "wall within one step; it moves at {:.3g} m/s, {:.3g} m per step, {:.2g} R.", p.id[i], rho,
                          c.domain.cylinder_radius, p.v[i].norm(), p.v[i].norm() * s.dt, p.v[i].norm() * s.dt / p.radius[i]);
      break;
    }
  }
  if (d.dt_over_rayleigh > 0.2)
    more += fmt::format("\ntime.dt = {:.3g} s ({}) is {:.2f} of the Rayleigh time {:.3g} s; at most 0.2 is advised.",
                        c.time.dt, c.where("time.dt"), d.dt_over_rayleigh, d.rayleigh_time);
  const parallel::Comm& comm = comm_of(s);
  const bool alone = comm.parallel() && !parallel::error_is_collective();  // met by this process in a step
  if (comm.root() || alone)
    std::cerr << fmt::format("\nslagdem: physical fault{}: {}{}\nThe run folder {} holds the outputs up to the last "
                             "checkpoint; `slagdem restart` continues from it (after changing the case if needed).\n",
                             alone ? fmt::format(" (process {} of {})", comm.rank(), comm.size()) : std::string(),
                             e.what(), more, dir.string());
  if (alone) comm.abort(3);  // the other processes wait for this one in the next step: end them all
  return 3;
}

int report_output_error(const io::OutputError& e, const fs::path& dir) {
  if (parallel::Comm::world().root())
    std::cerr << fmt::format("\nslagdem: error: {}\nThe run folder {} keeps its outputs up to the last complete "
                             "checkpoint; make room (or fix the folder) and continue with `slagdem restart {}`.\n",
                             e.what(), dir.string(), dir.string());
  return 4;
}

// The time loop and the end of the run; faults and output errors are reported with the folder.
int run_and_finish(Runner& r, io::OutputSchedule& sch, const fs::path& dir) {
  try {
    if (const int status = r.loop(sch); status != 0) return status;
    r.finish(sch);
  } catch (const SimulationError& e) {
    return report_fault(e, dir, r.system());
  } catch (const io::OutputError& e) {
    return report_output_error(e, dir);
  }
  return 0;
}

// `--out DIR` must be a new or empty folder, or with --force a run folder.
void check_out_folder(const fs::path& dir, const std::string& out_dir, const RunOptions& opts) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw InputError(fmt::format("--out {}: exists and is not a folder; give the path of a new run folder", out_dir));
  const bool empty = fs::exists(st) && fs::is_empty(dir, ec) && !ec;
  if (fs::exists(st) && !empty) {
    if (!opts.force)
      throw InputError(fmt::format("--out {}: the output folder exists; choose another --out, or pass --force to replace "
                                   "it (a finished or stopped run is continued with `slagdem restart {}`)", out_dir, out_dir));
    if (!fs::is_regular_file(dir / "case.resolved.yaml", ec))
      throw InputError(fmt::format("--out {}: the folder exists and is not a slagdem run folder (no case.resolved.yaml); "
                                   "--force replaces only a run folder: choose another --out", out_dir));
  }
}

// A fresh folder next to the target, moved into place once it holds a valid start.
void create_run_folder(const Case& c, const fs::path& dir, const std::string& out_dir) {
  std::error_code ec;
  const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
  if (fs::exists(parent, ec) && !fs::is_directory(parent, ec))
    throw InputError(fmt::format("--out {}: cannot create the output folder: {} is a file, not a folder", out_dir,
                                 parent.string()));
  fs::create_directories(parent, ec);
  if (ec) throw InputError(fmt::format("--out {}: cannot create the output folder: {}", out_dir, ec.message()));
  const fs::path staging = parent / fmt::format(".{}.new-{}", dir.filename().string(), ::getpid());
  fs::remove_all(staging, ec);
  if (!fs::create_directories(staging / "particles", ec) || ec) {
    fs::remove_all(staging, ec);
    throw InputError(fmt::format("--out {}: cannot create the output folder: {}", out_dir,
                                 ec ? ec.message() : "unknown error"));
  }
  try {
    io::write_file_atomic(staging / "case.resolved.yaml", io::write_case_yaml(c));
  } catch (const std::exception& e) {
    fs::remove_all(staging, ec);
    throw InputError(fmt::format("--out {}: cannot write the output folder: {}", out_dir, e.what()));
  }
  if (fs::exists(dir)) fs::remove_all(dir, ec);
  fs::rename(staging, dir, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove_all(staging, ec);
    throw InputError(fmt::format("--out {}: cannot create the output folder: {}", out_dir, why));
  }
}

}  // namespace

Particles initial_particles(const Case& c) {
  if (c.particles.insertion.type == InsertionType::file)
    return io::read_particle_file(c.particles.insertion.path, c);
  io::check_insertion_capacity(c);
  try {
    return insert_random_cylinder(c);
  } catch (const InsertionError& e) {  // named like a bad value of the case: where, key, what to change
    throw InputError(fmt::format("{}: {} (at key 'particles.count')", c.where("particles.count"), e.what()));
  }
}

int run_case(const Case& c, const std::string& out_dir, const RunOptions& opts) {
  const parallel::Comm& comm = parallel::Comm::world();
  const fs::path dir(out_dir);
  // everything that can fail on input happens before the folder is touched; on several processes
  // the root does it and holds all particles until the first neighbour build sends them out
  Particles p;
  parallel::collective(comm, [&] {
    check_out_folder(dir, out_dir, opts);
    p = initial_particles(c);
    check_time_step(c, p);
    warn_time_step(c);
  }, true);
  System s(c);
  parallel::Domain domain(comm);
  if (comm.parallel()) s.attach(&domain);
  s.set_particles(std::move(p));
  s.setup();
  const Derived d = derive(c);
  parallel::collective(comm, [&] { create_run_folder(c, dir, out_dir); }, true);

  const std::int64_t n = s.total_particles();
  if (!opts.quiet && comm.root())
    std::cerr << fmt::format("slagdem: {} — {} particles, dt = {:.3g} s, t* = {:.4g} s, {} steps -> {}{}\n", c.name, n,
                             c.time.dt, d.t_star, d.total_steps, out_dir,
                             comm.parallel() ? fmt::format(" ({} processes)", comm.size()) : std::string());
  Runner r(s, c, dir, opts, d.total_steps);
  io::OutputSchedule sch;
  try {
    r.at_root([&] { r.open_energy(true); });
  } catch (const io::OutputError& e) {
    return report_output_error(e, dir);
  }
  return run_and_finish(r, sch, dir);
}

int restart_run(const std::string& dir_s, const RunOptions& opts) {
  const parallel::Comm& comm = parallel::Comm::world();
  const fs::path dir(dir_s);
  Case c;
  parallel::collective(comm, [&] {
    if (!fs::is_regular_file(dir / "case.resolved.yaml"))
      throw InputError(fmt::format("{}: not a slagdem run folder (no case.resolved.yaml)", dir_s));
    c = io::read_case((dir / "case.resolved.yaml").string());
  });
  // the root reads the checkpoint (written by any number of processes) into a one-process system
  System s(c);
  parallel::Domain domain(comm);
  std::unique_ptr<System> image;
  System& target = comm.parallel() ? *(image = std::make_unique<System>(c)) : s;
  std::optional<fs::path> ck;
  io::OutputSchedule sch;
  std::int64_t end = 0;
  const Derived d = derive(c);
  parallel::collective(comm, [&] {
    std::vector<std::string> warnings;
    ck = io::find_checkpoint(dir, warnings, true);
    for (const auto& w : warnings) std::cerr << "slagdem: warning: " << w << "\n";
    if (!ck)
      throw InputError(fmt::format("{}: no usable checkpoint in {}/checkpoints (the run stopped before its first "
                                   "checkpoint); start it again with slagdem run CASE --out {} --force",
                                   dir_s, dir_s, dir_s));
    sch = io::read_checkpoint(*ck, target);
    end = d.total_steps;
    if (opts.steps) end = target.step_count + *opts.steps;
    if (opts.end_tstar) {
      if (d.t_star <= 0) throw InputError("--end-tstar: the case has no t* (no swirl body force); use --steps");
      end = std::llround(*opts.end_tstar * d.t_star / c.time.dt);
    }
    if (end < target.step_count)
      throw InputError(fmt::format("{}: the checkpoint is at step {}, beyond the requested end {}", dir_s,
                                   target.step_count, end));
  }, true);
  if (comm.parallel()) {
    // every process takes its particles (by their x_build) and their pair histories from the root
    struct Scalars {
      io::OutputSchedule sch;
      std::int64_t end, step, sorts, builds;
      double time, dt;
    } v{sch, end, 0, 0, 0, 0.0, 0.0};
    NeighborList::Saved saved;
    s.attach(&domain);
    if (comm.root()) {
      v = {sch, end, image->step_count, image->sorts, image->neighbor_list().builds, image->time, image->dt};
      saved = image->neighbor_list().save_history(image->particles());
      s.set_particles(image->particles());
      s.counts() = image->counts();  // the totals, kept by the root
      s.impacts = image->impacts;
      image.reset();
    } else {
      s.set_particles(Particles{});
    }
    parallel::broadcast_value(comm, v);
    sch = v.sch;
    end = v.end;
    s.step_count = v.step;
    s.time = v.time;
    s.dt = v.dt;
    s.sorts = v.sorts;
    s.distribute_from_build_positions(std::move(saved));
    s.neighbor_list().builds = v.builds;  // after the build, which counts itself
  }

  Runner r(s, c, dir, opts, end);
  try {
    r.at_root([&] {
      r.resume_outputs(sch, end > s.step_count);
      r.open_energy(false);
    });
    r.share_frames();
  } catch (const io::OutputError& e) {
    return report_output_error(e, dir);
  }
  if (!opts.quiet && comm.root())
    std::cerr << fmt::format("slagdem: restart {} from {} (step {}) to step {}{}\n", dir_s, ck->filename().string(),
                             s.step_count, end, comm.parallel() ? fmt::format(" on {} processes", comm.size()) : std::string());
  return run_and_finish(r, sch, dir);
}

}  // namespace slagdem
