// The analysis.* keys, read once for `millsim run` (build_scenario) and `millsim post`: how the
// torque is sampled and averaged like the laboratory experiment, with their cross-key checks.
#pragma once

#include <string>

#include "millsim/analysis/torque_meter.hpp"
#include "millsim/config/config.hpp"

namespace millsim::sim {

struct AnalysisSettings {
  analysis::TorqueMeterSettings torque;  // sampling rate, angle bins, settling time, sampling mode
  std::string sampling;                  // analysis.sampling as given ("interval_mean", ...)
  double charge_shape_interval_s = 0.02;
};

// Reads the analysis keys of cfg. Throws InputError when analysis.settling_time_s is shorter than
// drive.start_time_s + drive.ramp_time_s (averaging must start at full speed) or not shorter than
// run.end_time_s (nothing would be averaged).
AnalysisSettings analysis_settings(const config::Config& cfg);

}  // namespace millsim::sim
