// Physical and mathematical constants (SI units).
#pragma once

#include <numbers>

namespace millsim {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kStandardGravity_m_s2 = 9.80665;
inline constexpr double kDegPerRad = 180.0 / kPi;
inline constexpr double kRadPerDeg = kPi / 180.0;
inline constexpr double kSecondsPerMinute = 60.0;

}  // namespace millsim
