#include "slagdem/run/commands.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "slagdem/errors.hpp"
#include "slagdem/parallel/collective.hpp"
#include "slagdem/run/run.hpp"

namespace slagdem {

namespace fs = std::filesystem;

namespace {

int report_fault(const SimulationError& e, const Run& r) {
  const Case& c = r.config();
  const Derived& d = r.derived();
  const System& s = r.system();
  std::string more;
  // a particle whose centre is beyond the wall went through it within a step
  const Particles& p = s.particles();
  for (std::size_t i = 0; i < s.owned_count(); ++i) {
    const double rho = std::hypot(p.x[i].x(), p.x[i].y());
    if (rho > c.domain.cylinder_radius) {
      more += fmt::format("\nParticle {} is outside the cylinder (at radius {:.6g} m > {:.6g} m): it went through the "
                          "wall within one step; it moves at {:.3g} m/s, {:.3g} m per step, {:.2g} R.", p.id[i], rho,
                          c.domain.cylinder_radius, p.v[i].norm(), p.v[i].norm() * s.dt(), p.v[i].norm() * s.dt() / p.radius[i]);
      break;
    }
  }
  if (d.dt_over_rayleigh > 0.2)
    more += fmt::format("\ntime.dt = {:.3g} s ({}) is {:.3g} of the Rayleigh time {:.3g} s; at most 0.2 is advised.",
                        c.time.dt, c.where("time.dt"), d.dt_over_rayleigh, d.rayleigh_time);
  const parallel::Comm& comm = r.comm();
  const bool alone = comm.parallel() && !parallel::error_is_collective();  // met by this process in a step
  if (comm.root() || alone)
    std::cerr << fmt::format("\nslagdem: physical fault{}: {}{}\nThe run folder {} holds the outputs up to the last "
                             "checkpoint; `slagdem restart` continues from it (after changing the case if needed).\n",
                             alone ? fmt::format(" (process {} of {})", comm.rank(), comm.size()) : std::string(),
                             e.what(), more, r.folder().string());
  if (alone) comm.abort(exit_status(ErrorKind::physical));  // the others wait for this one in the next step
  return exit_status(ErrorKind::physical);
}

int report_output_error(const OutputError& e, const fs::path& dir) {
  if (parallel::Comm::world().root())
    std::cerr << fmt::format("\nslagdem: error: {}\nThe run folder {} keeps its outputs up to the last complete "
                             "checkpoint; make room (or fix the folder) and continue with `slagdem restart {}`.\n",
                             e.what(), dir.string(), dir.string());
  return exit_status(ErrorKind::output);
}

// The time loop and the end of the run; faults and output errors are reported with the folder.
int run_and_finish(Run& r, bool quiet) {
  try {
    if (const int status = r.run_to_end(quiet); status != 0) return status;
    r.finish();
  } catch (const SimulationError& e) {
    return report_fault(e, r);
  } catch (const OutputError& e) {
    return report_output_error(e, r.folder());
  }
  return 0;
}

}  // namespace

int run_case(const Case& c, const std::string& out_dir, const RunOptions& opts) {
  const std::optional<std::int64_t> limit = run_step_limit();  // (before anything is touched)
  std::unique_ptr<Run> r = Run::open(c, out_dir, opts.force);
  try {
    r->create_folder(out_dir, opts.force);
  } catch (const OutputError& e) {
    return report_output_error(e, out_dir);
  }
  const parallel::Comm& comm = r->comm();
  const std::int64_t n = r->system().total_particles();  // (collective)
  if (!opts.quiet && comm.root())
    std::cerr << fmt::format("slagdem: {} — {} particles, dt = {:.3g} s, t* = {:.4g} s, {} steps -> {}{}\n", c.name, n, c.time.dt, r->derived().t_star, r->derived().total_steps,
                             out_dir, comm.parallel() ? fmt::format(" ({} processes)", comm.size()) : std::string());
  if (limit) r->limit_steps(*limit, opts.quiet);
  return run_and_finish(*r, opts.quiet);
}

int restart_run(const std::string& dir, const RunOptions& opts) {
  const std::optional<std::int64_t> limit = run_step_limit();
  std::unique_ptr<Run> r;
  try {
    r = Run::resume(dir, Run::Continuation{opts.steps, opts.end_tstar, false});
  } catch (const OutputError& e) {
    return report_output_error(e, dir);
  }
  const parallel::Comm& comm = r->comm();
  // (the root's view of the folder, for every process)
  int finished = comm.root() && fs::is_regular_file(fs::path(dir) / "final_state.csv") &&
                 fs::is_regular_file(fs::path(dir) / "summary.json");
  parallel::broadcast_value(comm, finished);
  if (!opts.steps && !opts.end_tstar && r->system().step_count() == r->end_step() && finished) {
    // a finished run asked to continue with no new end: nothing is run and nothing is written
    if (comm.root()) {
      const double ts = r->derived().t_star;
      const double t = r->system().time();
      std::cerr << fmt::format(
          "slagdem: {} is finished at step {}{}: nothing to do. To continue it: slagdem restart {} --steps N "
          "(N more steps){}\n",
          dir, r->system().step_count(), ts > 0.0 ? fmt::format(" (t/t* = {:.6g})", t / ts) : std::string(), dir,
          ts > 0.0 ? fmt::format(", or --end-tstar T (until t/t* = T, e.g. {:g})", std::ceil(2.0 * t / ts)) : std::string());
    }
    return 0;
  }
  if (!opts.quiet && comm.root())
    std::cerr << fmt::format("slagdem: restart {} from {} (step {}) to step {}{}\n", dir,
                             r->checkpoint_loaded().filename().string(), r->system().step_count(), r->end_step(),
                             comm.parallel() ? fmt::format(" on {} processes", comm.size()) : std::string());
  if (limit) r->limit_steps(*limit, opts.quiet);
  return run_and_finish(*r, opts.quiet);
}

}  // namespace slagdem
