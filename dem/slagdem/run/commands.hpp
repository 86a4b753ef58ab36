// `slagdem run` and `slagdem restart`: a Run (run/run.hpp) carried out from the command line, with
// its faults reported beside the run folder they leave behind.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "slagdem/case.hpp"

namespace slagdem {

struct RunOptions {
  bool quiet = false;
  bool force = false;                  // replace an existing run folder
  std::optional<std::int64_t> steps;   // restart: run this many more steps
  std::optional<double> end_tstar;     // restart: run until t/t* = this
};

// `slagdem run`: validates everything and creates the particles before the folder is touched;
// an existing folder is refused unless opts.force. Returns the process exit status.
int run_case(const Case& c, const std::string& out_dir, const RunOptions& opts);

// `slagdem restart DIR`: continues from the newest valid checkpoint.
int restart_run(const std::string& dir, const RunOptions& opts);

}  // namespace slagdem
