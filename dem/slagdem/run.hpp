// Running a case into a run folder, and continuing one from its last checkpoint.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "slagdem/case.hpp"
#include "slagdem/io/checkpoint.hpp"
#include "slagdem/particles.hpp"

namespace slagdem {

class System;
namespace parallel {
class Domain;
}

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

// The case of a run folder (its case.resolved.yaml; collective). Throws io::InputError.
Case read_run_folder_case(const std::string& dir);

// Loads the newest valid checkpoint of run folder `dir` into s (a System of the folder's case, with no
// particles yet): on several processes the root reads it and every process takes its particles
// (s is attached to `domain`). `check` (may be empty) sees the loaded system at the root first and
// may throw io::InputError. Sets sch to the checkpoint's output schedule; returns its path.
// Collective; the errors (no usable checkpoint, check's) reach every process.
std::filesystem::path load_checkpoint(const std::string& dir, System& s, parallel::Domain& domain,
                                      io::OutputSchedule& sch, const std::function<void(const System&)>& check);

// `slagdem restart DIR`: continues from the newest valid checkpoint.
int restart_run(const std::string& dir, const RunOptions& opts);

}  // namespace slagdem
