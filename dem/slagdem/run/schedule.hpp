// When a run writes: an energy row every output.energy_every steps, a frame and a checkpoint every
// so many t* (computed once, in steps), and all three at the last step of a segment. What of the
// schedule continues with a checkpoint (the next steps due, the peak of K) is io::OutputSchedule.
#pragma once

#include <algorithm>
#include <cstdint>

#include "slagdem/case.hpp"
#include "slagdem/io/checkpoint.hpp"

namespace slagdem {

// Steps of an interval given in t* (0: none).
std::int64_t steps_per_tstar(double every_tstar, double t_star, double dt);

struct Schedule {
  std::int64_t energy_every = 1;      // steps between energy rows
  std::int64_t frame_steps = 0;       // steps between frames (0: only the last step's)
  std::int64_t checkpoint_steps = 0;  // steps between checkpoints (0: only the last step's)

  Schedule() = default;
  Schedule(const Case& c, const Derived& d)
      : energy_every(c.output.energy_every),
        frame_steps(steps_per_tstar(c.output.frame_every_tstar, d.t_star, c.time.dt)),
        checkpoint_steps(steps_per_tstar(c.output.checkpoint_every_tstar, d.t_star, c.time.dt)) {}

  // The first step after `step`, and at most `end`, at which something is due: the steps between
  // two outputs are run in one go.
  std::int64_t next_stop(const io::OutputSchedule& sch, std::int64_t step, std::int64_t end) const {
    std::int64_t next = std::min(end, std::max(sch.next_energy, step + 1));
    if (frame_steps > 0) next = std::min(next, std::max(sch.next_frame, step + 1));
    if (checkpoint_steps > 0) next = std::min(next, std::max(sch.next_checkpoint, step + 1));
    return next;
  }
};

}  // namespace slagdem
