// Prescribed rotation of the mill: at rest until the start time, a linear speed ramp, then
// constant.
#pragma once

#include <algorithm>

namespace millsim::sim {

struct DriveProfile {
  double omega_rad_s = 0.0;  // set speed
  double start_time_s = 0.0;
  double ramp_time_s = 0.0;

  double omega_at(double t_s) const {
    const double t = t_s - start_time_s;
    if (t <= 0.0) return 0.0;
    if (t >= ramp_time_s) return omega_rad_s;
    return omega_rad_s * t / ramp_time_s;
  }
  // Exact integral of omega_at from 0 to t (unwrapped angle).
  double angle_at(double t_s) const {
    const double t = t_s - start_time_s;
    if (t <= 0.0) return 0.0;
    if (t <= ramp_time_s) return 0.5 * omega_rad_s * t * t / ramp_time_s;
    return omega_rad_s * (t - 0.5 * ramp_time_s);
  }
};

}  // namespace millsim::sim
