// The `slagdem` command: run, check and restart DEM cases.
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "slagdem/case.hpp"
#include "slagdem/insertion.hpp"
#include "slagdem/io/case_reader.hpp"
#include "slagdem/run.hpp"
#include "slagdem/system.hpp"

namespace {

int check(const std::string& path, const std::vector<std::string>& overrides) {
  const slagdem::Case c = slagdem::io::read_case(path, overrides);
  const slagdem::Derived d = slagdem::derive(c);
  std::cout << "# resolved case\n" << slagdem::io::write_case_yaml(c);
  std::cout << fmt::format(
      "# derived numbers\n"
      "#   t* = sqrt(l*/a*)                  {:.6g} s   (l* = {:.4g} m, a* = (1+a) w^2 r' = {:.6g} m/s^2)\n"
      "#   Rayleigh time                     {:.6g} s   (dt = {:.3g} s is {:.4f} of it; advised <= 0.2)\n"
      "#   Hertz contact time, wall, 1 m/s   {:.6g} s   ({:.1f} steps)\n"
      "#   particles per unit volume         {:.6g} 1/m^3\n"
      "#   steps to the end                  {}\n",
      d.t_star, d.l_star, d.a_star, d.rayleigh_time, c.time.dt, d.dt_over_rayleigh, d.hertz_contact_time_wall_1ms,
      d.hertz_contact_time_wall_1ms / c.time.dt, d.particles_per_m3, d.total_steps);
  if (c.particles.insertion.type == slagdem::InsertionType::file) {
    const slagdem::Particles p = slagdem::initial_particles(c);  // validates the particle file
    std::cout << fmt::format("#   particle file                     {} particles, valid\n", p.size());
  }
  if (d.dt_over_rayleigh > 0.2) std::cout << "# warning: dt exceeds 0.2 of the Rayleigh time\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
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

  CLI::App* rst = app.add_subcommand("restart", "continue a run from its newest valid checkpoint");
  rst->add_option("dir", restart_dir, "run folder")->required();
  auto* o_steps = rst->add_option("--steps", more_steps, "run this many more steps")->check(CLI::NonNegativeNumber);
  rst->add_option("--end-tstar", end_tstar, "run until t/t* reaches this")->excludes(o_steps)->check(CLI::NonNegativeNumber);
  rst->add_flag("--quiet,-q", opts.quiet, "no progress line");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    if (*chk) return check(case_path, overrides);
    if (*run) return slagdem::run_case(slagdem::io::read_case(case_path, overrides), out_dir, opts);
    if (*rst) {
      if (more_steps >= 0) opts.steps = more_steps;
      if (end_tstar >= 0) opts.end_tstar = end_tstar;
      return slagdem::restart_run(restart_dir, opts);
    }
  } catch (const slagdem::io::InputError& e) {
    std::cerr << "slagdem: error: " << e.what() << "\n";
    return 2;
  } catch (const slagdem::InsertionError& e) {
    std::cerr << "slagdem: error: " << e.what() << "\n";
    return 2;
  } catch (const slagdem::SimulationError& e) {
    std::cerr << "slagdem: physical fault: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "slagdem: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
