// Wall-clock timing of the parts of a step (the benchmarks' time split).
#pragma once

#include <chrono>

namespace millsim {

using WallClock = std::chrono::steady_clock;

// Seconds of wall-clock time since t0.
inline double seconds_since(WallClock::time_point t0) {
  return std::chrono::duration<double>(WallClock::now() - t0).count();
}

}  // namespace millsim
