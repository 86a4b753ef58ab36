// Running a case into a run folder, and continuing one from its last checkpoint.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "slagdem/case.hpp"
#include "slagdem/particles.hpp"

namespace slagdem {

struct RunOptions {
  bool quiet = false;
  bool force = false;                  // replace an existing run folder
  std::optional<std::int64_t> steps;   // restart: run this many more steps
  std::optional<double> end_tstar;     // restart: run until t/t* = this
};

// The case's initial particles (random insertion or particle file). Throws io::InputError
// (bad particle file) or InsertionError (they do not fit).
Particles initial_particles(const Case& c);

// `slagdem run`: validates everything and creates the particles before the folder is touched;
// an existing folder is refused unless opts.force. Returns the process exit status.
int run_case(const Case& c, const std::string& out_dir, const RunOptions& opts);

// `slagdem restart DIR`: continues from the newest valid checkpoint.
int restart_run(const std::string& dir, const RunOptions& opts);

}  // namespace slagdem
