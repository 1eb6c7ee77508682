// SIGINT/SIGTERM handling for the CLI: blocked in every thread, received by one
// thread that requests a stop. A second signal ends the process at once.
#pragma once

#include "stop_control.hpp"

namespace canopy::cli {

// Call before creating any thread. `stop` must outlive the process's threads.
void handle_stop_signals(detail::StopControl& stop);
// The signal received (0 if none).
int received_signal();

}  // namespace canopy::cli
