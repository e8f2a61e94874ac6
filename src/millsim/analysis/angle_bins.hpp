// Equal-width bins over one turn of the mill, [0, 360°): the angular-position averaging of the SALA
// torque measurement (the SALA reference case, docs/validation.md: 180 bins of 2°) and any other per-angle statistic.
#pragma once

#include <cmath>
#include <cstddef>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"

namespace millsim::analysis {

inline constexpr double kRadPerTurn = 2.0 * kPi;
inline constexpr double kDegPerTurn = 360.0;

// An unwrapped angle (any sign, any number of turns) mapped to [0, 2π).
inline double wrap_angle_rad(double angle_rad) {
  double wrapped = std::fmod(angle_rad, kRadPerTurn);
  if (wrapped < 0.0) wrapped += kRadPerTurn;
  // fmod of a value a hair below a whole turn can round up to exactly 2π after the shift.
  if (wrapped >= kRadPerTurn) wrapped = 0.0;
  return wrapped;
}

// An unwrapped angle as degrees in [0, 360).
inline double wrap_angle_deg(double angle_rad) {
  const double wrapped_deg = wrap_angle_rad(angle_rad) * kDegPerRad;
  return wrapped_deg < kDegPerTurn ? wrapped_deg : 0.0;  // 2π less an ulp can round to 360°
}

class AngleBins {
 public:
  explicit AngleBins(int count) : count_(count) {
    if (count < 1) throw Error("AngleBins: the number of angle bins must be at least 1");
  }

  std::size_t count() const { return static_cast<std::size_t>(count_); }
  double width_deg() const { return kDegPerTurn / count_; }
  double width_rad() const { return kRadPerTurn / count_; }
  // Bin i covers [i·w, (i+1)·w); its centre is reported as the bin's angle.
  double centre_deg(std::size_t i) const { return (static_cast<double>(i) + 0.5) * width_deg(); }

  // The bin that holds an unwrapped angle, after wrapping to [0, 2π).
  std::size_t index(double angle_rad) const {
    const auto i = static_cast<std::size_t>(wrap_angle_rad(angle_rad) / width_rad());
    return i < count() ? i : count() - 1;  // guards round-off at the top of the last bin
  }

 private:
  int count_;
};

}  // namespace millsim::analysis
