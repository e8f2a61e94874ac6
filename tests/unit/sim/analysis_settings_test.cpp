// The analysis keys are read by one function for `millsim run` (build_scenario) and `millsim post`
// (src/millsim/sim/analysis_settings.cpp), with the same cross-key checks for both.
#include "millsim/sim/analysis_settings.hpp"

#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "millsim/config/config.hpp"
#include "millsim/core/error.hpp"
#include "millsim/sim/scenario.hpp"

namespace {

using millsim::sim::analysis_settings;

millsim::config::Config config(const std::vector<std::string>& sets) {
  return millsim::config::parse_config("", "case.toml", sets);
}

// Expects an InputError naming analysis.settling_time_s whose message holds `fragment`.
void expect_settling_refused(const std::vector<std::string>& sets, const std::string& fragment) {
  try {
    (void)analysis_settings(config(sets));
    ADD_FAILURE() << "no error; expected one naming analysis.settling_time_s";
  } catch (const millsim::InputError& e) {
    EXPECT_EQ(e.key(), "analysis.settling_time_s") << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(AnalysisSettings, ReadsTheKeys) {
  const auto a = analysis_settings(
      config({"analysis.sample_rate_hz=200", "analysis.angle_bins=90",
              "analysis.sampling=instantaneous", "analysis.charge_shape_interval_s=0.05"}));
  EXPECT_DOUBLE_EQ(a.torque.sample_rate_hz, 200.0);
  EXPECT_EQ(a.torque.angle_bins, 90);
  EXPECT_EQ(a.torque.mode, millsim::analysis::SamplingMode::instantaneous);
  EXPECT_EQ(a.sampling, "instantaneous");
  EXPECT_DOUBLE_EQ(a.charge_shape_interval_s, 0.05);
}

TEST(AnalysisSettings, TheScenarioTakesTheSame) {
  const auto cfg = config({"analysis.settling_time_s=2", "analysis.angle_bins=36"});
  const auto a = analysis_settings(cfg);
  const auto s = millsim::sim::build_scenario(cfg);
  EXPECT_EQ(s.torque.sample_rate_hz, a.torque.sample_rate_hz);
  EXPECT_EQ(s.torque.angle_bins, a.torque.angle_bins);
  EXPECT_EQ(s.torque.settling_time_s, a.torque.settling_time_s);
  EXPECT_EQ(s.torque.mode, a.torque.mode);
  EXPECT_EQ(s.charge_shape_interval_s, a.charge_shape_interval_s);
}

TEST(AnalysisSettings, SettlingBeforeFullSpeedIsRefused) {
  expect_settling_refused(
      {"drive.start_time_s=0.5", "drive.ramp_time_s=0.5", "analysis.settling_time_s=0.9"},
      "drive.start_time_s + drive.ramp_time_s = 1 s");
  // 0.4 + 0.2 is 0.6000000000000001 in binary: the round-off of the sum is no shortfall.
  EXPECT_NO_THROW(analysis_settings(
      config({"drive.start_time_s=0.4", "drive.ramp_time_s=0.2", "analysis.settling_time_s=0.6"})));
}

TEST(AnalysisSettings, SettlingAtOrAfterTheEndIsRefused) {
  expect_settling_refused({"run.end_time_s=2", "analysis.settling_time_s=2"},
                          "less than run.end_time_s = 2 s");
}

}  // namespace
