// The `slagdem` command: run, check and restart DEM cases; analyse and compare run folders.
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "slagdem/analysis/analyze.hpp"
#include "slagdem/case.hpp"
#include "slagdem/errors.hpp"
#include "slagdem/insertion.hpp"
#include "slagdem/io/case_keys.hpp"
#include "slagdem/io/case_reader.hpp"
#include "slagdem/io/output.hpp"
#include "slagdem/parallel/collective.hpp"
#include "slagdem/parallel/comm.hpp"
#include "slagdem/run/commands.hpp"
#include "slagdem/run/run.hpp"
#include "slagdem/sweep/sweep.hpp"
#include "slagdem/system.hpp"

namespace {

// Checks of numeric options, in slagdem's words (CLI11's own print their range to 300 digits).
CLI::Validator number_check(bool strict, bool integer) {
  return CLI::Validator(
      [strict, integer](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        bool ok = !text.empty() && end != text.c_str() && *end == '\0' && std::isfinite(v) && (strict ? v > 0 : v >= 0);
        if (integer) ok = ok && text.find_first_not_of("0123456789+") == std::string::npos;
        return ok ? std::string()
                  : fmt::format("must be {} {} 0, got '{}'", integer ? "a whole number" : "a finite number",
                                strict ? ">" : ">=", text);
      },
      integer ? (strict ? "INTEGER > 0" : "INTEGER >= 0") : (strict ? "NUMBER > 0" : "NUMBER >= 0"));
}
const CLI::Validator kPositive = number_check(true, false);
const CLI::Validator kNonNegative = number_check(false, false);
const CLI::Validator kPositiveInt = number_check(true, true);
const CLI::Validator kNonNegativeInt = number_check(false, true);

int check(const std::string& path, const std::vector<std::string>& overrides) {
  const slagdem::Case c = slagdem::io::read_case(path, overrides);
  slagdem::io::check_insertion_capacity(c);
  const slagdem::Derived d = slagdem::derive(c);
  std::cout << "# resolved case\n" << slagdem::io::write_case_yaml(c);
  const std::string tstar_line =
      d.a_star > 0.0 || !c.time.t_star
          ? fmt::format("#   t* = sqrt(l*/a*)                  {:.6g} s   (l* = {:.4g} m, a* = (1+a) w^2 r' = {:.6g} m/s^2)\n",
                        d.t_star, d.l_star, d.a_star)
          : fmt::format("#   t* (time.t_star)                  {:.6g} s   (no turning swirl)\n", d.t_star);
  std::cout << "# derived numbers\n" << tstar_line;
  std::cout << fmt::format(
      "#   Rayleigh time                     {:.6g} s   (dt = {:.3g} s is {:.4f} of it; advised <= 0.2)\n"
      "#   Hertz contact time, wall, 1 m/s   {:.6g} s   ({:.1f} steps)\n"
      "#   particles per unit volume         {:.6g} 1/m^3\n"
      "#   steps to the end                  {}\n",
      d.rayleigh_time, c.time.dt, d.dt_over_rayleigh, d.hertz_contact_time_wall_1ms,
      d.hertz_contact_time_wall_1ms / c.time.dt, d.particles_per_m3, d.total_steps);
  if (c.particles.insertion.type == slagdem::InsertionType::file) {
    const slagdem::Particles p = slagdem::initial_particles(c);  // validates the particle file
    std::cout << fmt::format("#   particle file                     {} particles, valid\n", p.size());
  }
  if (d.dt_over_rayleigh > 0.2) std::cout << "# warning: dt exceeds 0.2 of the Rayleigh time\n";
  return 0;
}

// Processes the launcher started (mpirun, srun), from its environment; 1 without one.
int launched_processes() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(name)) return std::max(1, std::atoi(v));
  return 1;
}

// A stream that drops everything (the messages of every process but the first).
struct NullBuffer : std::streambuf {
  int overflow(int c) override { return c; }
};

int slagdem_main(int argc, char** argv);

}  // namespace

// Under mpirun or srun every process runs this; `run` and `restart` share the work (the domain
// decomposition), the other commands are done by the first process alone.
int main(int argc, char** argv) {
  if (!slagdem::parallel::built_with_mpi() && launched_processes() > 1) {
    std::cerr << "slagdem: error: started as one of " << launched_processes()
              << " processes, but this slagdem was built without MPI (configure with -DSLAGDEM_MPI=ON and Open MPI "
                 "installed: tools/install-deps.sh)\n";
    return 2;
  }
  // a file-size limit (ulimit -f) makes a write fail with EFBIG, reported like a full disk (exit 4,
  // the folder resumable), instead of killing the process with SIGXFSZ
  std::signal(SIGXFSZ, SIG_IGN);
  slagdem::parallel::init(argc, argv);
  const int status = slagdem_main(argc, argv);
  slagdem::parallel::finalize();
  return status;
}

namespace {

int slagdem_main(int argc, char** argv) {
  const slagdem::parallel::Comm& comm = slagdem::parallel::Comm::world();
  NullBuffer null_buffer;
  std::ostream null_stream(&null_buffer);
  std::ostream& out = comm.root() ? std::cout : null_stream;
  std::ostream& err = comm.root() ? std::cerr : null_stream;
  CLI::App app{"slagdem: DEM of char and ash particles thrown at the slag-covered wall of an entrained-flow gasifier"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "slagdem 0.1.0");

  std::string case_path, out_dir, restart_dir;
  std::vector<std::string> overrides;
  slagdem::RunOptions opts;
  std::int64_t more_steps = -1;
  double end_tstar = -1.0;

  CLI::App* run = app.add_subcommand("run", "run a case into a new run folder");
  run->add_option("case", case_path, "case file (YAML)")->required();
  run->add_option("--out,-o", out_dir, "run folder to create")->required();
  run->add_option("--set", overrides, "override a case key: path.to.key=value (repeatable)");
  run->add_flag("--force", opts.force, "replace the run folder if it exists");
  run->add_flag("--quiet,-q", opts.quiet, "no progress line");

  CLI::App* chk = app.add_subcommand("check", "validate a case and print it resolved, with derived numbers");
  chk->add_option("case", case_path, "case file (YAML)")->required();
  chk->add_option("--set", overrides, "override a case key: path.to.key=value (repeatable)");

  CLI::App* keys = app.add_subcommand("keys", "print every case key: unit, default, what is allowed (docs/case-keys.md)");

  CLI::App* rst = app.add_subcommand("restart", "continue a run from its newest valid checkpoint");
  rst->add_option("dir", restart_dir, "run folder")->required();
  auto* o_steps = rst->add_option("--steps", more_steps, "run this many more steps")->check(kNonNegativeInt);
  auto* o_end = rst->add_option("--end-tstar", end_tstar, "run until t/t* reaches this")->excludes(o_steps)->check(kNonNegative);
  rst->add_flag("--quiet,-q", opts.quiet, "no progress line");

  // analysis options shared by `analyze` and `compare`
  slagdem::analysis::Options an_opts;
  slagdem::analysis::EquilibriumOptions eq_opts;
  auto add_analysis_options = [&](CLI::App* sub) {
    sub->add_option("--bins", an_opts.bins, "radial profile bins (default 40)")->check(kPositiveInt);
    sub->add_option("--bin-width", an_opts.bin_width, "profile bin width in particle diameters (default 0.25)")
        ->check(kPositive);
    sub->add_option("--near-wall-width", an_opts.near_wall_width,
                    "width W of the near-wall region in m (default: max(R_c - r', 5 d))")
        ->check(kPositive);
    sub->add_option("--contact-tolerance", an_opts.contact_tolerance,
                    "count a contact when the gap is below this fraction of R (default 0: overlap > 0)")
        ->check(kNonNegative);
    sub->add_option("--coverage-resolution", an_opts.coverage_cells_per_radius,
                    "wall-coverage raster cells per particle radius (default 16)")
        ->check(kPositiveInt);
    sub->add_option("--window", eq_opts.window, "equilibrium window W in t* (default 10)")->check(kPositive);
    sub->add_option("--drift-tol", eq_opts.drift_tolerance, "equilibrium: largest relative drift of the window mean (0.05)")
        ->check(kPositive);
    sub->add_option("--cv-tol", eq_opts.cv_tolerance, "equilibrium: largest coefficient of variation (0.05)")
        ->check(kPositive);
  };

  std::string an_dir, an_out;
  std::int64_t an_frame = -1;
  double an_tstar = -1.0;
  bool an_quiet = false;
  CLI::App* ana = app.add_subcommand("analyze", "wall-layer analysis of a run folder -> DIR/analysis/");
  ana->add_option("dir", an_dir, "run folder")->required();
  auto* o_frame = ana->add_option("--frame", an_frame, "analyse the VTK frame nearest this step (default: final_state.csv)")
                      ->check(kNonNegativeInt);
  auto* o_atstar = ana->add_option("--tstar", an_tstar, "analyse the VTK frame nearest this t/t*")->excludes(o_frame)->check(kNonNegative);
  std::int64_t an_reached = -1;
  ana->add_option("--wall-reached", an_reached,
                  "analyse the VTK frame nearest the step at which this many particles had touched a wall")
      ->excludes(o_frame)
      ->excludes(o_atstar)
      ->check(kPositiveInt);
  ana->add_option("--out", an_out, "output folder (default DIR/analysis)");
  ana->add_flag("--quiet,-q", an_quiet, "no summary");
  add_analysis_options(ana);

  std::vector<std::string> cmp_dirs;
  slagdem::analysis::CompareOptions cmp;
  bool no_plots = false;
  CLI::App* cmpc = app.add_subcommand("compare", "compare run folders: REPORT/report.md, metrics table and figures");
  cmpc->add_option("dirs", cmp_dirs, "run folders")->required();
  cmpc->add_option("--out,-o", cmp.out, "report folder")->required();
  cmpc->add_option("--labels", cmp.labels, "one label per run (default: the run names)");
  cmpc->add_option("--reference", cmp.reference, "run folder or label whose max K is K_ref (default: the nsp-nsw run)");
  double cmp_tstar = -1.0;
  cmpc->add_flag("--reanalyze", cmp.reanalyze,
                 "analyse every run again (default: a run whose stored analysis is not of the state asked for, "
                 "or of an earlier state of the run)");
  auto* o_ctstar = cmpc->add_option("--tstar", cmp_tstar, "compare every run at its VTK frame nearest this t/t* (default: each run's final state)")
      ->check(kNonNegative);
  std::int64_t cmp_reached = -1;
  cmpc->add_option("--wall-reached", cmp_reached,
                   "compare every run at its VTK frame nearest the step at which this many particles had touched a "
                   "wall (runs matched by the particles that have reached the wall)")
      ->excludes(o_ctstar)
      ->check(kPositiveInt);
  cmpc->add_flag("--no-plots", no_plots, "write the report without figures");
  cmpc->add_flag("--quiet,-q", cmp.quiet, "no progress messages");
  add_analysis_options(cmpc);

  std::string sw_file;
  slagdem::sweep::Options sw;
  bool sw_no_plots = false;
  CLI::App* swc = app.add_subcommand("sweep", "run a case at every point of a parameter sweep -> DIR/points/, DIR/sweep.csv, figures");
  swc->add_option("sweep", sw_file, "sweep file (YAML; tools/analysis/README.md, Sweeps)")->required();
  swc->add_option("--out,-o", sw.out, "sweep folder (created, or continued when it holds this sweep)")->required();
  swc->add_option("-j,--jobs", sw.jobs, "points at a time (default: the number of cores / --mpi)")->check(kPositiveInt);
  swc->add_option("--mpi", sw.mpi, "processes per point (mpirun -np K; $MPIRUN names the launcher)")->check(kPositiveInt);
  swc->add_flag("--dry-run", sw.dry_run, "list the points and what would be done; run nothing");
  swc->add_flag("--table", sw.table_only,
                "write sweep.csv, sweep.json and the figures of the points as they are (finished, stopped, not run); "
                "run nothing");
  swc->add_option("--reuse", sw.reuse, "another sweep folder: its finished points of the same case (name and end aside) are copied in (repeatable)");
  swc->add_option("--defer", sw.defer, "a point to run or resume after the others (repeatable)");
  swc->add_flag("--reanalyze", sw.reanalyze,
                "analyse every finished point again (default: a point whose stored analysis is not of its run as it is "
                "now, or was made with other analysis options)");
  swc->add_flag("--no-plots", sw_no_plots, "write sweep.csv without figures");
  swc->add_flag("--quiet,-q", sw.quiet, "no progress messages");
  add_analysis_options(swc);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, out, err);
    return code == 0 ? 0 : 2;
  }

  // an error that every process met is reported once, by the first; one that a single process met
  // while the others carry on (a fault in its part of the particles) ends them all
  auto fail = [&](int status, const std::string& message) {
    if (!comm.parallel() || !(*run || *rst) || slagdem::parallel::error_is_collective()) {
      err << message;
      return status;
    }
    std::cerr << "[process " << comm.rank() << " of " << comm.size() << "] " << message << std::flush;
    comm.abort(status);
  };
  try {
    if (!*run && !*rst && comm.parallel() && !comm.root()) return 0;  // the first process does it alone
    if (*chk) return check(case_path, overrides);
    if (*keys) {
      out << slagdem::io::case_keys_reference();
      return 0;
    }
    if (*run) {
      slagdem::Case c;
      slagdem::parallel::collective(comm, [&] { c = slagdem::io::read_case(case_path, overrides); });
      return slagdem::run_case(c, out_dir, opts);
    }
    if (*rst) {
      if (o_steps->count() > 0) opts.steps = more_steps;
      if (o_end->count() > 0) opts.end_tstar = end_tstar;  // checked by restart_run (nan, inf, too many steps)
      return slagdem::restart_run(restart_dir, opts);
    }
    if (*ana) {
      slagdem::analysis::FrameChoice f;
      if (an_frame >= 0) f = {slagdem::analysis::FrameChoice::Kind::step, static_cast<double>(an_frame)};
      if (an_tstar >= 0) f = {slagdem::analysis::FrameChoice::Kind::tstar, an_tstar};
      if (an_reached >= 1) f = {slagdem::analysis::FrameChoice::Kind::wall_reached, static_cast<double>(an_reached)};
      return slagdem::analysis::analyze_command(an_dir, f, an_opts, eq_opts, an_out, an_quiet);
    }
    if (*swc) {
      sw.plots = !sw_no_plots;
      sw.analysis = an_opts;
      sw.equilibrium = eq_opts;
      return slagdem::sweep::sweep_command(sw_file, sw);
    }
    if (*cmpc) {
      cmp.plots = !no_plots;
      if (cmp_tstar >= 0.0) cmp.frame = {slagdem::analysis::FrameChoice::Kind::tstar, cmp_tstar};
      if (cmp_reached >= 1)
        cmp.frame = {slagdem::analysis::FrameChoice::Kind::wall_reached, static_cast<double>(cmp_reached)};
      cmp.analysis = an_opts;
      cmp.equilibrium = eq_opts;
      return slagdem::analysis::compare_command(cmp_dirs, cmp);
    }
  } catch (...) {  // the exit status and the message's first words: slagdem/errors.hpp
    std::string message;
    const slagdem::ErrorKind kind = slagdem::classify(std::current_exception(), message);
    return fail(slagdem::exit_status(kind), slagdem::error_line(kind, message));
  }
  return 0;
}

}  // namespace
