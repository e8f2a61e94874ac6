// The command line's error handling: an exception becomes one line on stderr and an exit code
// (millsim/core/error.hpp: input error, instability, any other error).
#pragma once

#include <functional>

namespace millsim::app {

// Runs `command` and returns its exit code, or the code of the exception it threw, after printing
// "millsim: input error: ...", "millsim: the run became unstable: ..." or "millsim: error: ...".
int exit_code_of(const std::function<int()>& command);

}  // namespace millsim::app
