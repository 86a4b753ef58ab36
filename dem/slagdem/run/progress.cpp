#include "slagdem/run/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <iostream>

#include <fmt/format.h>

namespace slagdem {

namespace {

std::string duration(double s) {
  if (s >= 3600) return fmt::format("{:.1f} h", s / 3600);
  if (s >= 60) return fmt::format("{:.1f} min", s / 60);
  return fmt::format("{:.0f} s", s);
}

}  // namespace

Progress::Progress(std::int64_t start, std::int64_t end, double particles, double t_star)
    : start_(start), end_(end), particles_(particles), t_star_(t_star), tty_(isatty(STDERR_FILENO) != 0),
      t0_(Clock::now()), last_print_(t0_), last_rate_time_(t0_), last_rate_step_(start) {}

bool Progress::due() {
  const auto now = Clock::now();
  if (std::chrono::duration<double>(now - last_print_).count() < (tty_ ? 1.0 : 30.0)) return false;
  last_print_ = now;
  return true;
}

std::string Progress::line(std::int64_t step, std::int64_t start, std::int64_t end, double time, double t_star,
                           double ke, double rate, double elapsed, double left) {
  const double share = end > start ? 100.0 * static_cast<double>(step - start) / static_cast<double>(end - start) : 100.0;
  return fmt::format("step {}/{} ({:.1f} %)  t = {:.4e} s  t/t* = {:.3f}  K = {:.4e} J  {:.3e} particle-steps/s  "
                     "elapsed {}  left {}",
                     step, end, share, time, t_star > 0 ? time / t_star : 0.0, ke, rate, duration(elapsed),
                     duration(left));
}

void Progress::print(std::int64_t step, double time, double ke) {
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - t0_).count();
  const double done = static_cast<double>(step - start_);
  const double rate = elapsed > 0.0 ? done * particles_ / elapsed : 0.0;
  // steps per second over the last interval, averaged with a weight that halves every ~2 minutes
  const double span = std::chrono::duration<double>(now - last_rate_time_).count();
  if (span > 0.0 && step > last_rate_step_) {
    const double r = static_cast<double>(step - last_rate_step_) / span;
    const double w = recent_steps_per_s_ > 0.0 ? std::min(1.0, span / 180.0) : 1.0;
    recent_steps_per_s_ += w * (r - recent_steps_per_s_);
    last_rate_time_ = now;
    last_rate_step_ = step;
  }
  const double left = recent_steps_per_s_ > 0.0 ? static_cast<double>(end_ - step) / recent_steps_per_s_ : 0.0;
  const std::string l = line(step, start_, end_, time, t_star_, ke, rate, elapsed, left);
  if (tty_) std::cerr << "\r" << l << "\x1b[K" << std::flush;
  else std::cerr << l << "\n";
}

void Progress::finish(std::int64_t step, double time, double ke) {
  print(step, time, ke);
  if (tty_) std::cerr << "\n";
}

}  // namespace slagdem
