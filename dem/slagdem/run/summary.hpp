// summary.json of a run folder: what was run (case name, particles, steps, time step, models), the
// state at the end (energies, contacts, impacts) and the cost of the last segment (wall time,
// throughput; on several processes the decomposition and its balance). README: Outputs.
#pragma once

#include <string>

namespace slagdem {

class System;
struct Case;
struct Derived;
namespace io {
struct OutputSchedule;
}

// The segment whose summary is written: its wall time [s] and steps.
struct Segment {
  double wall_seconds = 0.0;
  std::int64_t steps = 0;
  std::int64_t shortened_by = 0;  // SLAGDEM_MAX_STEPS when it ended this segment early (0: it did not)
};

// The text of summary.json (collective on several processes; the same text on every process).
std::string summary_json(const System& s, const Case& c, const Derived& d, const io::OutputSchedule& sch,
                         const Segment& segment);

}  // namespace slagdem
