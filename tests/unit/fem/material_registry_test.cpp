// Unit tests of the FE material registry: every registered model round-trips its name, has a
// finite wave speed with its parameters, and unknown names are refused naming the key, the value
// and the registered models; the scenario's choices are the registry's names.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "millsim/config/schema.hpp"
#include "millsim/core/error.hpp"
#include "millsim/fem/material.hpp"

namespace {

using namespace millsim::fem;

TEST(FeMaterialRegistry, EveryModelRoundTripsItsNameAndHasAWaveSpeed) {
  ASSERT_EQ(material_models().size(), model_names().size());
  for (const MaterialModelSpec& s : material_models()) {
    EXPECT_EQ(model_from_name(s.name, "structure.lining.model"), s.id);
    EXPECT_EQ(model_name(s.id), s.name);
    Material m;
    m.model = s.id;
    m.shear_modulus_Pa = 1e6;
    m.c10_Pa = 0.4e6;
    m.c01_Pa = 0.1e6;
    m.bulk_modulus_Pa = 50e6;
    EXPECT_NO_THROW(check_material(m, "structure.lining")) << s.name;
    EXPECT_TRUE(std::isfinite(m.wave_speed_m_s()) && m.wave_speed_m_s() > 0.0) << s.name;
  }
}

TEST(FeMaterialRegistry, UnknownModelNamesTheKeyTheValueAndTheModels) {
  try {
    model_from_name("hooke", "structure.lifters.model");
    FAIL() << "no error for an unknown model";
  } catch (const millsim::InputError& e) {
    EXPECT_EQ(e.key(), "structure.lifters.model");
    EXPECT_EQ(e.value(), "hooke");
    for (const std::string& n : model_names())
      EXPECT_NE(e.expected().find("\"" + n + "\""), std::string::npos) << e.what();
  }
}

TEST(FeMaterialRegistry, SchemaChoicesAreTheRegisteredModels) {
  for (const char* key : {"structure.lining.model", "structure.lifters.model"})
    EXPECT_EQ(millsim::config::scenario_schema().find(key)->choices, model_names()) << key;
}

TEST(FeMaterialRegistry, MooneyRivlinChecksItsParameters) {
  Material m;
  m.model = MaterialModel::mooney_rivlin;
  m.bulk_modulus_Pa = 50e6;
  EXPECT_THROW(check_material(m, "structure.lining"), millsim::InputError);
}

}  // namespace
