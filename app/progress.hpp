// The run's progress line on stderr: a bar, the simulated time, the step rate and the remaining
// wall time, rewritten in place on a terminal and one line per report otherwise (a log file).
#pragma once

#include <chrono>
#include <cstdio>
#include <optional>
#include <string>

#include "millsim/sim/simulation.hpp"

namespace millsim::app {

// "45s", "3m07s", "2h05m"; "?" for a negative or non-finite time.
std::string duration_text(double seconds);

// One report, e.g. "[#########.....................] t = 0.300 / 1.000 s   30.0%  512 steps/s
// ETA 4s": `step` of `total_steps` at simulated time t_s, the rate over the steps done since
// `first_step` (the step a resumed run started from) in `elapsed_s` of wall time. On a terminal
// the line starts with "\r" and ends with spaces (to blank a longer previous one), otherwise it
// ends with "\n".
std::string progress_line(long long step, long long first_step, long long total_steps, double t_s,
                          double end_time_s, double elapsed_s, bool tty);

class ProgressReporter {
 public:
  using Clock = std::chrono::steady_clock;

  // Reports at most every interval_s of wall time from `start`, and at the last step; tty: rewrite
  // the line in place (default: whether `out` is a terminal).
  ProgressReporter(long long first_step, long long total_steps, double end_time_s,
                   double interval_s, Clock::time_point start, std::FILE* out = stderr);
  ProgressReporter(long long first_step, long long total_steps, double end_time_s,
                   double interval_s, Clock::time_point start, std::FILE* out, bool tty);

  // After a step: prints the line when interval_s has passed since the last report (or since
  // `start`), or when step is the last one.
  void update(long long step, double t_s, Clock::time_point now);
  // At the end of the loop: ends the line that a terminal kept rewriting.
  void finish();

 private:
  long long first_step_, total_steps_;
  double end_time_s_, interval_s_;
  Clock::time_point start_, last_;
  std::FILE* out_;
  bool tty_;
};

// What `millsim run` shows as a run goes (sim::RunOptions::report): the settling of the charge,
// then the progress line, each at most every interval_s of wall time.
class RunDisplay {
 public:
  explicit RunDisplay(double interval_s) : interval_s_(interval_s) {}
  void operator()(const sim::Progress& p);

 private:
  double interval_s_;
  ProgressReporter::Clock::time_point settle_last_{};
  bool settling_started_ = false;
  std::optional<ProgressReporter> bar_;
};

}  // namespace millsim::app
