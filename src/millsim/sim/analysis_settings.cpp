#include "millsim/sim/analysis_settings.hpp"

#include <fmt/format.h>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"

namespace millsim::sim {

namespace {

std::string num(double v) {
  return fmt::format("{:g}", v);
}

}  // namespace

AnalysisSettings analysis_settings(const config::Config& c) {
  AnalysisSettings a;
  a.torque.sample_rate_hz = c.real("analysis.sample_rate_hz");
  a.torque.angle_bins = static_cast<int>(c.integer("analysis.angle_bins"));
  a.sampling = c.string("analysis.sampling");
  a.torque.mode = a.sampling == "instantaneous" ? analysis::SamplingMode::instantaneous
                                                : analysis::SamplingMode::interval_mean;
  a.charge_shape_interval_s = c.real("analysis.charge_shape_interval_s");

  const double drive_full = c.real("drive.start_time_s") + c.real("drive.ramp_time_s");
  a.torque.transient_search_from_s = drive_full;
  // Batches of one lifter passage, the torque's dominant period (one revolution without lifters).
  const long long lifters = c.integer("mill.lifters.count");
  a.torque.batch_angle_rad = lifters > 0 ? 2.0 * kPi / static_cast<double>(lifters) : 0.0;
  const double end_time_s = c.real("run.end_time_s");
  // "auto": the torque window opens where the torque is stationary, every other one at full speed.
  a.torque.settling_auto = c.word("analysis.settling_time_s") == "auto";
  a.torque.settling_time_s =
      a.torque.settling_auto ? drive_full : c.real("analysis.settling_time_s");
  if (a.torque.settling_auto && drive_full >= end_time_s)
    throw InputError("analysis.settling_time_s", "\"auto\"",
                     fmt::format("a run that ends after full speed: run.end_time_s = {} s is not "
                                 "after drive.start_time_s + drive.ramp_time_s = {} s",
                                 num(end_time_s), num(drive_full)));
  // Far below any time step: the sum's round-off (0.4 + 0.2 > 0.6) is not a shortfall.
  constexpr double kTimeTolerance_s = 1e-9;
  if (a.torque.settling_time_s < drive_full - kTimeTolerance_s)
    throw InputError("analysis.settling_time_s", num(a.torque.settling_time_s),
                     fmt::format("at least drive.start_time_s + drive.ramp_time_s = {} s (the "
                                 "mill must be at full speed before averaging starts)",
                                 num(drive_full)));
  if (a.torque.settling_time_s >= end_time_s)
    throw InputError("analysis.settling_time_s", num(a.torque.settling_time_s),
                     fmt::format("less than run.end_time_s = {} s", num(end_time_s)));
  return a;
}

}  // namespace millsim::sim
