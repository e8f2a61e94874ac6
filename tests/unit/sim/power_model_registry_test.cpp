// Unit tests of the power-model registry: every registered model writes its net power as
// power_model_<name>_W into the summary, with the figure of its own result.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "millsim/sim/power_reference.hpp"

namespace {

millsim::analysis::MillPowerInput sala() {
  millsim::analysis::MillPowerInput in;
  in.mill_diameter_m = 0.3;
  in.mill_length_m = 0.45;
  in.filling_fraction = 0.3;
  in.critical_speed_fraction = 0.75;
  return in;
}

TEST(PowerModelRegistry, EveryModelWritesItsNetPowerUnderItsName) {
  const auto& models = millsim::sim::power_models();
  ASSERT_EQ(models.size(), 3u);
  const millsim::sim::PowerReference ref = millsim::sim::power_reference(sala());
  EXPECT_TRUE(ref.notes.empty());
  nlohmann::json j;
  millsim::sim::put_power_reference(j, ref);
  for (const auto& m : models) {
    const std::string key = std::string("power_model_") + m.name + "_W";
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(j.at(key).is_number()) << key;
  }
  EXPECT_DOUBLE_EQ(j.at("power_model_morrell_W").get<double>(), ref.morrell->net_W);
  EXPECT_DOUBLE_EQ(j.at("power_model_hogg_fuerstenau_W").get<double>(), ref.hogg_fuerstenau->net_W);
  EXPECT_DOUBLE_EQ(j.at("power_model_bond_rowland_W").get<double>(), ref.bond_rowland->net_W);
  EXPECT_EQ(j.size(), 6u);  // the four Morrell keys and one for each of the other two
}

}  // namespace
