// SIGINT and SIGTERM stop a run at the next poll of its time loop, with a checkpoint.
#pragma once

namespace slagdem {

// Installs the SIGINT/SIGTERM handlers that set stop_signal().
void install_stop_handlers();
// The signal that arrived since the handlers were installed; 0 if none.
int stop_signal();

}  // namespace slagdem
