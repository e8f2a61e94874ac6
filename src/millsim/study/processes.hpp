// Child processes for `millsim sweep`: starting one with its output in a log, its exit code,
// and the signals the sweep takes while its children run.
#pragma once

#include <signal.h>
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace millsim::study {

// Starts argv[0] with argv, stdout and stderr appended to `log` (or inherited if log is empty),
// in its own process group (so a Ctrl-C reaches it only through the sweep, which forwards it),
// and terminated if the sweep dies.
pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& log);

// The exit code of a child from its waitpid status (128 + the signal when killed by one).
int exit_code_of(int status);

// This program's own executable.
std::filesystem::path self_executable();

// Blocks SIGINT, SIGTERM and SIGCHLD for the sweep's lifetime (they are taken with sigtimedwait,
// so none is lost between a check and a wait); restores the mask on exit.
class SignalScope {
 public:
  SignalScope();
  ~SignalScope();
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;
  // The next of the three signals, or 0 after timeout_s.
  int wait(double timeout_s) const;

 private:
  sigset_t set_{};
  sigset_t old_{};
};

}  // namespace millsim::study
