// Scenario parsing: every kind of bad input is an InputError that names the key and the value.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "millsim/config/config.hpp"
#include "millsim/core/error.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/sim/scenario.hpp"

using millsim::InputError;
using millsim::config::parse_config;

namespace {

// Expects an InputError whose message contains every fragment.
void expect_input_error(const std::string& toml, const std::vector<std::string>& fragments,
                        const std::vector<std::string>& overrides = {}) {
  try {
    const auto cfg = parse_config(toml, "case.toml", overrides);
    millsim::sim::build_scenario(cfg);
    FAIL() << "no error for:\n" << toml;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const auto& f : fragments)
      EXPECT_NE(msg.find(f), std::string::npos) << msg << " lacks " << f;
  }
}

}  // namespace

TEST(Config, DefaultsFillEveryKeyWithADefault) {
  const auto cfg = parse_config("", "case.toml", {});
  EXPECT_DOUBLE_EQ(cfg.real("mill.inner_diameter_m"), 0.3);
  EXPECT_EQ(cfg.integer("mill.lifters.count"), 4);
  EXPECT_EQ(cfg.string("contact.normal_law"), "hertz");
  EXPECT_FALSE(cfg.is_set("mill.inner_diameter_m"));
  EXPECT_FALSE(cfg.has_value("drive.speed_rpm"));
}

TEST(Config, IntegerAcceptedForReal) {
  const auto cfg = parse_config("[mill]\nlength_m = 1\n", "case.toml", {});
  EXPECT_DOUBLE_EQ(cfg.real("mill.length_m"), 1.0);
  EXPECT_TRUE(cfg.is_set("mill.length_m"));
}

TEST(Config, UnknownKeyNamesKeyAndSuggests) {
  expect_input_error("[mill]\ninner_diametre_m = 0.3\n",
                     {"mill.inner_diametre_m", "0.3", "did you mean mill.inner_diameter_m"});
}

TEST(Config, UnknownSection) {
  expect_input_error("[mil]\nlength_m = 0.3\n", {"mil", "known section"});
}

TEST(Config, WrongType) {
  expect_input_error("[mill]\nlength_m = \"long\"\n", {"mill.length_m", "\"long\"", "a number"});
  expect_input_error("[mill.lifters]\ncount = 4.5\n", {"mill.lifters.count", "4.5", "an integer"});
  expect_input_error("[mill]\nend_walls = 1\n", {"mill.end_walls", "true or false"});
}

TEST(Config, OutOfRangeGivesRangeAndUnit) {
  expect_input_error("[mill]\ninner_diameter_m = -1\n", {"mill.inner_diameter_m", "-1", "m"});
  expect_input_error("[balls]\ndensity_kg_m3 = 0\n", {"balls.density_kg_m3", "[1,"});
  expect_input_error("[contact.ball_ball]\nrestitution = 1.5\n", {"restitution", "1.5"});
}

TEST(Config, BadChoice) {
  expect_input_error("[contact]\nnormal_law = \"hooke\"\n",
                     {"contact.normal_law", "hooke", "\"hertz\""});
}

TEST(Config, SyntaxErrorNamesLine) {
  expect_input_error("[mill]\nlength_m = = 3\n", {"case.toml:2"});
}

TEST(Config, LineNumberOfBadKey) {
  expect_input_error("[mill]\n\nlength_m = -3\n", {"mill.length_m"});
  expect_input_error("[mill]\n\nlenth_m = 3\n", {"case.toml:3"});
}

TEST(Config, OverridesApplyAndAreValidated) {
  const auto cfg =
      parse_config("", "case.toml", {"drive.speed_rpm=60", "mill.lifters.profile=trapezoidal"});
  EXPECT_DOUBLE_EQ(cfg.real("drive.speed_rpm"), 60.0);
  EXPECT_EQ(cfg.string("mill.lifters.profile"), "trapezoidal");
  expect_input_error("", {"drive.sped_rpm", "did you mean drive.speed_rpm"}, {"drive.sped_rpm=60"});
  expect_input_error("", {"drive.speed_rpm", "-5"}, {"drive.speed_rpm=-5"});
  expect_input_error("", {"--set", "key=value"}, {"drive.speed_rpm"});
}

TEST(Scenario, InconsistentCombinationsAreErrors) {
  expect_input_error("[drive]\nspeed_rpm = 50\nfraction_of_critical = 0.7\n",
                     {"drive.fraction_of_critical", "speed_rpm"});
  expect_input_error("[mill.lifters]\nheight_m = 0.2\n", {"mill.lifters.height_m", "0.2"});
  expect_input_error("[analysis]\nsettling_time_s = 0.1\n", {"analysis.settling_time_s", "ramp"});
  expect_input_error("[run]\nend_time_s = 1.0\n", {"analysis.settling_time_s", "run.end_time_s"});
  expect_input_error("[charge]\nsize_distribution = \"uniform\"\n", {"charge.diameter_min_m"});
  expect_input_error(
      "[charge]\nsize_distribution = \"list\"\nsizes_m = [0.02, 0.03]\ncounts = [10]\n",
      {"charge.counts", "one value per size"});
  expect_input_error("[contact]\nlinear_stiffness_N_m = 1e6\n", {"contact.linear_stiffness_N_m"});
  expect_input_error("[charge]\ndiameter_m = 0.5\n", {"charge.diameter_m", "0.5"});
}

TEST(Scenario, SettlingAtTheEndOfTheRampIsAccepted) {
  // 0.4 + 0.2 is 0.6000000000000001 in binary: the round-off of the sum is no shortfall.
  EXPECT_NO_THROW(millsim::sim::build_scenario(parse_config(
      "[drive]\nstart_time_s = 0.4\nramp_time_s = 0.2\n[analysis]\nsettling_time_s = 0.6\n",
      "case.toml", {})));
  expect_input_error(
      "[drive]\nstart_time_s = 0.4\nramp_time_s = 0.2\n[analysis]\nsettling_time_s = 0.5999\n",
      {"analysis.settling_time_s", "ramp"});
}

TEST(Config, ANumberKeyTakesItsWords) {
  // analysis.settling_time_s is a time or "auto", in the file or by --set.
  const auto file = parse_config("[analysis]\nsettling_time_s = \"auto\"\n", "case.toml", {});
  EXPECT_EQ(file.word("analysis.settling_time_s"), "auto");
  const auto set = parse_config("", "case.toml", {"analysis.settling_time_s=auto"});
  EXPECT_EQ(set.word("analysis.settling_time_s"), "auto");
  const auto number = parse_config("", "case.toml", {"analysis.settling_time_s=2"});
  EXPECT_EQ(number.word("analysis.settling_time_s"), "");
  EXPECT_DOUBLE_EQ(number.real("analysis.settling_time_s"), 2.0);
  expect_input_error(
      "[analysis]\nsettling_time_s = \"soon\"\n",
      {"analysis.settling_time_s", "\"soon\"", "a number in [0, 1e+06] s or \"auto\""});
  expect_input_error("[analysis]\nsettling_time_s = true\n",
                     {"analysis.settling_time_s", "or \"auto\""});
  // "auto" opens the window at full speed at the earliest: the run must go on past it.
  expect_input_error("[analysis]\nsettling_time_s = \"auto\"\n[run]\nend_time_s = 0.5\n",
                     {"analysis.settling_time_s", "run.end_time_s = 0.5 s"});
  const auto s = millsim::sim::build_scenario(file);
  EXPECT_TRUE(s.torque.settling_auto);
  EXPECT_DOUBLE_EQ(s.torque.settling_time_s, 0.6);  // full speed: the other averages start here
}

TEST(Scenario, SpeedFromFractionOfCritical) {
  const auto s = millsim::sim::build_scenario(parse_config("", "case.toml", {}));
  // Reference experiment: N_c = 42.3/sqrt(D) = 77.2 rpm for D = 0.3 m; 75 % by default.
  EXPECT_NEAR(s.drive.critical_speed_rpm, 42.3 / std::sqrt(0.3), 0.05);
  EXPECT_NEAR(s.drive.speed_rpm, 0.75 * s.drive.critical_speed_rpm, 1e-12);
}

TEST(Docs, InputReferenceIsUpToDate) {
  std::ifstream in(std::string(MILLSIM_SOURCE_DIR) + "/docs/input-reference.md");
  ASSERT_TRUE(in)
      << "docs/input-reference.md missing: run `millsim keys > docs/input-reference.md`";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), millsim::config::scenario_schema().markdown())
      << "docs/input-reference.md is stale: regenerate it with `millsim keys > "
         "docs/input-reference.md`";
}

TEST(Config, RestitutionRangeIsWhatTheDampingSolveAccepts) {
  const auto& schema = millsim::config::scenario_schema();
  for (const char* key : {"contact.ball_ball.restitution", "contact.ball_liner.restitution"}) {
    const auto* spec = schema.find(key);
    ASSERT_NE(spec, nullptr) << key;
    EXPECT_EQ(spec->min, millsim::dem::kMinRestitution) << key;
    EXPECT_FALSE(spec->min_exclusive) << key;
  }
}
