// One run of the DEM, as `slagdem run`, `slagdem restart` and the coupled gas solver (through the
// bridge) all carry it out:
//
//   open(case)            the particles created and every input checked (the time step against the
//                         contacts included), the system and its domain set up; nothing written
//   create_folder(dir)    the run folder made (locked, one writer) and the outputs of step 0 written
//   resume(dir)           the same run continued from its folder's newest valid checkpoint
//   run_to_end / advance  steps, with the outputs of the schedule (schedule.hpp) at their steps
//   finish()              the last outputs, final_state.csv and summary.json
//
// It owns the case, the numbers derived from it (computed once), the system, the domain of a run on
// several processes and the output schedule. On several processes every call is collective (all
// processes, in the same order); the outputs are gathered and written by the first process, and an
// error in writing them ends every process the same way (parallel/collective.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "slagdem/case.hpp"
#include "slagdem/io/checkpoint.hpp"
#include "slagdem/io/folder_lock.hpp"
#include "slagdem/neighbor.hpp"
#include "slagdem/parallel/collective.hpp"
#include "slagdem/parallel/domain.hpp"
#include "slagdem/particles.hpp"
#include "slagdem/run/run_folder.hpp"
#include "slagdem/run/schedule.hpp"
#include "slagdem/run/summary.hpp"
#include "slagdem/system.hpp"

namespace slagdem {

// The case's initial particles (random insertion or particle file). Throws InputError (a bad
// particle file, or particles that do not fit, named like a bad value of the case).
Particles initial_particles(const Case& c);

// Refuses a time step too large for the contacts the run will have (SimulationError, exit 3): the
// Hertz contact against the wall at the fastest speed the particles start with or the swirl gives
// (at least 1 m/s) must last 10 steps. Warns (stderr) when dt exceeds 0.2 of the Rayleigh time.
void check_time_step(const Case& c, const Particles& p);

// SLAGDEM_MAX_STEPS, for trying commands out: when set, every `slagdem run`, `restart` and sweep
// point (and the coupled solver) ends at most that many steps after it starts, says so, and records
// it in summary.json (shortened_by_max_steps); a time asked of such a run beyond its end (analyze or
// compare --tstar) takes its last frame, with a warning. Unset or empty: no limit. Throws InputError
// for anything but a whole number >= 1.
std::optional<std::int64_t> run_step_limit();

// The case of a run folder (its case.resolved.yaml; collective). Throws InputError.
Case read_run_folder_case(const std::string& dir);

class Run {
 public:
  // How far a resumed run goes: the case's end, `steps` more steps, or to t/t* = end_tstar.
  // `by_host`: the coupled solver drives the steps (the folder is continued as for more steps, and
  // the checkpoint's frame, the gas's write time, is written again).
  struct Continuation {
    std::optional<std::int64_t> steps;
    std::optional<double> end_tstar;
    bool by_host = false;
  };

  // A run of case c, set up; nothing written. With `out_dir`, that folder is locked and checked
  // (refused if it exists, unless force) before anything else. Throws InputError, SimulationError.
  static std::unique_ptr<Run> open(const Case& c, const std::string& out_dir = {}, bool force = false);
  // Makes `dir` the run folder (checked as by open, locked), with the outputs of step 0. Throws
  // InputError (the folder), OutputError (energy.csv).
  void create_folder(const std::string& dir, bool force);
  // The run of folder `dir` continued from its newest valid checkpoint (the folder locked, its
  // outputs after the checkpoint dropped). Throws InputError.
  static std::unique_ptr<Run> resume(const std::string& dir, const Continuation& how);

  // Steps to the end step with the outputs due, the progress line unless quiet, and a stop with a
  // checkpoint at SIGINT/SIGTERM: returns 0, or 130 when stopped by a signal.
  int run_to_end(bool quiet);
  // Ends the run at most n steps from its current step (run_step_limit); true when that is earlier
  // than its end. The note on stderr names the variable, unless quiet.
  bool limit_steps(std::int64_t n, bool quiet);
  // The host (the coupled solver) ended the run early by SLAGDEM_MAX_STEPS = n: said in summary.json.
  void mark_shortened(std::int64_t n) { shortened_by_ = n; }
  // `steps` steps with the outputs due (the coupled solver's stepping; no signal handling).
  void advance(std::int64_t steps);
  // The outputs due at the current step (`last`: a segment's last step, which writes them all).
  void write_due_outputs(bool last);
  // A checkpoint now, with the outputs that must agree with it (energy rows so far, the impacts).
  void checkpoint();
  // A frame now (added to particles.pvd).
  void write_frame();
  // final_state.csv and summary.json (after the last step's outputs).
  void finish();

  System& system() { return *s_; }
  const System& system() const { return *s_; }
  const Case& config() const { return c_; }
  const Derived& derived() const { return d_; }
  bool has_folder() const { return folder_.has_value(); }
  bool finished() const { return finished_; }
  const std::filesystem::path& folder() const { return folder_->path(); }
  std::int64_t end_step() const { return end_step_; }
  // The checkpoint a resumed run started from.
  const std::filesystem::path& checkpoint_loaded() const { return loaded_; }
  const parallel::Comm& comm() const { return comm_; }

  // f at the root only (every process when there is one); its error is every process's.
  template <class F>
  void at_root(F&& f) {
    parallel::collective(comm_, std::forward<F>(f), true);
  }

 private:
  explicit Run(const Case& c);
  void attach_domain();
  void load_checkpoint(const std::string& dir, const Continuation& how);
  void start_segment();
  // The system to write from: the system itself, or the particles of every process gathered at
  // the root (nullptr elsewhere; with `pairs`, all pair histories there). Collective. Kept for
  // the other outputs of the same step (frame, checkpoint and final state often fall on one step).
  const System* output_system(NeighborList::Saved* pairs = nullptr);
  void release_gathered();

  static constexpr std::int64_t kPollSteps = 256;  // steps between looks at signals and the clock

  const parallel::Comm& comm_;
  Case c_;
  Derived d_;
  Schedule schedule_;
  io::OutputSchedule sch_;  // the next steps due and the peak of K (continued by checkpoints)
  std::unique_ptr<parallel::Domain> domain_;  // on several processes (outlives the system)
  std::unique_ptr<System> s_;
  std::optional<RunFolder> folder_;
  io::FolderLock lock_;
  std::string locked_;  // the folder lock_ holds (at the root)
  std::int64_t end_step_ = 0;
  std::int64_t shortened_by_ = 0;  // limit_steps: the limit that ended this segment early
  std::filesystem::path loaded_;
  std::unique_ptr<System> gathered_;
  NeighborList::Saved gathered_histories_;
  std::int64_t gathered_step_ = -1;
  std::int64_t energy_row_step_ = -1;  // the step of the last row of energy.csv (known to every process)
  std::int64_t segment_start_step_ = 0;
  double segment_t0_ = 0.0;  // steady-clock seconds at the segment's start
  double segment_wall_ = 0.0;
  bool finished_ = false;
};

}  // namespace slagdem
