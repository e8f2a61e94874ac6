#include "progress.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <vector>

namespace millsim::app {

namespace {

constexpr int kBarWidth = 30;           // characters of the bar between the brackets
constexpr double kMinElapsed_s = 1e-9;  // guards the rate against a zero elapsed time
constexpr long kSecondsPerMinute = 60;
constexpr long kSecondsPerHour = 3600;

}  // namespace

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  if (s >= kSecondsPerHour)
    return fmt::format("{}h{:02}m", s / kSecondsPerHour, (s % kSecondsPerHour) / kSecondsPerMinute);
  if (s >= kSecondsPerMinute)
    return fmt::format("{}m{:02}s", s / kSecondsPerMinute, s % kSecondsPerMinute);
  return fmt::format("{}s", s);
}

std::string progress_line(long long step, long long first_step, long long total_steps, double t_s,
                          double end_time_s, double elapsed_s, bool tty) {
  const double rate = static_cast<double>(step - first_step) / std::max(elapsed_s, kMinElapsed_s);
  const double frac = static_cast<double>(step) / static_cast<double>(total_steps);
  const int bar = static_cast<int>(frac * kBarWidth);
  const std::string done(static_cast<std::size_t>(bar), '#');
  const std::string left(static_cast<std::size_t>(kBarWidth - bar), '.');
  const std::string eta = duration_text(static_cast<double>(total_steps - step) / rate);
  // printf formatting, as the line has always been written.
  const char* format = "%s[%s%s] t = %.3f / %.3f s  %5.1f%%  %.3g steps/s  ETA %s%s";
  const char* head = tty ? "\r" : "";
  const char* tail = tty ? "   " : "\n";
  const int n = std::snprintf(nullptr, 0, format, head, done.c_str(), left.c_str(), t_s, end_time_s,
                              100.0 * frac, rate, eta.c_str(), tail);
  std::vector<char> text(static_cast<std::size_t>(std::max(n, 0)) + 1);
  std::snprintf(text.data(), text.size(), format, head, done.c_str(), left.c_str(), t_s, end_time_s,
                100.0 * frac, rate, eta.c_str(), tail);
  return std::string(text.data());
}

ProgressReporter::ProgressReporter(long long first_step, long long total_steps, double end_time_s,
                                   double interval_s, Clock::time_point start, std::FILE* out)
    : ProgressReporter(first_step, total_steps, end_time_s, interval_s, start, out,
                       isatty(fileno(out)) != 0) {}

ProgressReporter::ProgressReporter(long long first_step, long long total_steps, double end_time_s,
                                   double interval_s, Clock::time_point start, std::FILE* out,
                                   bool tty)
    : first_step_(first_step),
      total_steps_(total_steps),
      end_time_s_(end_time_s),
      interval_s_(interval_s),
      start_(start),
      last_(start),
      out_(out),
      tty_(tty) {}

void ProgressReporter::update(long long step, double t_s, Clock::time_point now) {
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < interval_s_ && step != total_steps_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::fputs(
      progress_line(step, first_step_, total_steps_, t_s, end_time_s_, elapsed, tty_).c_str(),
      out_);
  std::fflush(out_);
}

void ProgressReporter::finish() {
  if (tty_) std::fputs("\n", out_);
}

void RunDisplay::operator()(const sim::Progress& p) {
  using Stage = sim::Progress::Stage;
  const auto now = ProgressReporter::Clock::now();
  if (p.stage == Stage::settling) {
    if (!settling_started_) {
      settling_started_ = true;
      settle_last_ = now;
    }
    if (std::chrono::duration<double>(now - settle_last_).count() < interval_s_ &&
        p.step != p.total_steps)
      return;
    settle_last_ = now;
    std::fprintf(stderr, "settling the charge before the pulp is filled in: %.3f / %.3f s\n", p.t_s,
                 p.end_time_s);
    return;
  }
  if (!bar_) bar_.emplace(p.first_step, p.total_steps, p.end_time_s, interval_s_, now);
  if (p.stage == Stage::done)
    bar_->finish();
  else
    bar_->update(p.step, p.t_s, now);
}

}  // namespace millsim::app
