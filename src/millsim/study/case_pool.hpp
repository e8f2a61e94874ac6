// The case processes of a sweep: each case a `millsim run` child, several at once, each case's
// status written as it ends, progress on stderr, and Ctrl-C passed on to the running cases.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "millsim/study/design.hpp"

namespace millsim::study {

// A case as validated: its scenario's canonical text and each varied key's value in it.
struct PreparedCase {
  Case c;
  std::string scenario;             // config::Config::canonical_text()
  std::vector<std::string> values;  // per factor
};

struct PoolSettings {
  std::filesystem::path cases_dir;   // one folder per case id
  std::filesystem::path executable;  // the millsim binary
  int jobs = 1;                      // cases at once
  int threads = 1;                   // per case
  std::size_t already_done = 0;      // cases complete before this sweep (for the progress lines)
};

class CasePool {
 public:
  using Clock = std::chrono::steady_clock;
  CasePool(const std::vector<PreparedCase>& cases, PoolSettings settings);
  // Runs the cases `todo` (indices into the cases; resume[i]: continue case i from its
  // checkpoint). Returns the signal (SIGINT, SIGTERM) that stopped the sweep, or 0. On a signal
  // the running cases get it (each writes a checkpoint) and no new case starts.
  int run(std::vector<std::size_t> todo, std::vector<bool> resume);
  std::size_t failed() const { return failed_; }

 private:
  struct Running {
    std::size_t index;  // into the cases
    pid_t pid;
    Clock::time_point start;
  };
  void launch(std::size_t i);
  void finished(const Running& r, int status);
  void progress(const std::string& what) const;

  const std::vector<PreparedCase>& cases_;
  PoolSettings settings_;
  std::vector<std::size_t> todo_;
  std::vector<bool> resume_;
  std::vector<Running> running_;
  std::vector<double> durations_;  // wall time of each completed case (s)
  std::size_t next_ = 0, done_ = 0, failed_ = 0;
  int stop_signal_ = 0;
};

}  // namespace millsim::study
