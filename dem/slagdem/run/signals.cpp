#include "slagdem/run/signals.hpp"

#include <csignal>

namespace slagdem {

namespace {
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }
}  // namespace

int stop_signal() { return static_cast<int>(g_stop_signal); }

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

}  // namespace slagdem
