// The progress line of a run on stderr: step, simulated time and t/t*, the share done, the kinetic
// energy, the throughput and the time elapsed and left. On a terminal it is rewritten in place
// every second, otherwise a line is printed every 30 s. The time left is estimated from the recent
// rate (the wall layer that grows during a run makes later steps slower than the first ones).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace slagdem {

class Progress {
 public:
  using Clock = std::chrono::steady_clock;

  // A segment from step `start` to `end` of `particles` particles; t_star 0: no t/t*.
  Progress(std::int64_t start, std::int64_t end, double particles, double t_star);

  // Whether a line is due now (at most one a second on a terminal, every 30 s otherwise).
  bool due();
  // Prints the line of `step` (simulated time `time` s, kinetic energy `ke` J).
  void print(std::int64_t step, double time, double ke);
  // The last line, and a newline on a terminal.
  void finish(std::int64_t step, double time, double ke);


 private:
  // The line itself: elapsed and left in seconds.
  static std::string line(std::int64_t step, std::int64_t start, std::int64_t end, double time, double t_star,
                          double ke, double rate, double elapsed, double left);

  std::int64_t start_, end_;
  double particles_, t_star_;
  bool tty_;
  Clock::time_point t0_, last_print_, last_rate_time_;
  std::int64_t last_rate_step_;
  double recent_steps_per_s_ = 0.0;  // moving average over the last minutes
};

}  // namespace slagdem
