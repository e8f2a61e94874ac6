// SIGINT and SIGTERM as a request to stop a run cleanly (at the next step, with a checkpoint).
#pragma once

#include <atomic>

namespace millsim::app {

// Set by the handlers that install_stop_handlers() installs; read by the run loop.
const std::atomic<bool>& stop_requested();

// From here on SIGINT and SIGTERM set stop_requested() instead of ending the process.
void install_stop_handlers();

}  // namespace millsim::app
