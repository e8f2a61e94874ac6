#include "progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace millsim::app {

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  if (s >= 3600) return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
  if (s >= 60) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}

std::string progress_text(const sim::Progress& p, bool tty) {
  using Stage = sim::Progress::Stage;
  if (p.stage == Stage::settling)
    return fmt::format("settling the charge before the pulp is filled in: {:.3f} / {:.3f} s\n",
                       p.t_s, p.end_time_s);
  if (p.stage == Stage::done) return tty ? "\n" : "";
  const double frac = p.fraction;
  const int bar = std::clamp(static_cast<int>(frac * 30), 0, 30);
  return fmt::format("{}[{}{}] t = {:.3f} / {:.3f} s  {:5.1f}%  {:.3g} steps/s  ETA {}{}",
                     tty ? "\r" : "", std::string(static_cast<std::size_t>(bar), '#'),
                     std::string(static_cast<std::size_t>(30 - bar), '.'), p.t_s, p.end_time_s,
                     100.0 * frac, p.steps_per_s, duration_text(p.eta_s), tty ? "   " : "\n");
}

void print_progress(const sim::Progress& p) {
  static const bool tty = isatty(fileno(stderr));
  const std::string text = progress_text(p, tty);
  std::fputs(text.c_str(), stderr);
  std::fflush(stderr);
}

}  // namespace millsim::app
