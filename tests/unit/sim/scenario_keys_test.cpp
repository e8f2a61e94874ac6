// The module parameters named in error messages ({dem.dt_fraction}, core/parameter_refs.hpp):
// how they are found and resolved, and that each one the modules name has a scenario key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "millsim/config/schema.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/parameter_refs.hpp"
#include "millsim/sim/scenario_keys.hpp"

namespace {

using millsim::ParameterRef;

std::string no_key(const ParameterRef&) {
  return {};
}

TEST(ParameterRefs, AreFoundOnlyForTheModulesSystems) {
  const auto refs = millsim::parameter_refs(
      "reduce {dem.dt_fraction} or {sph.speed_of_sound_m_s}; not {x.y}, {dem.}, {dem dt}, {:.4g}, "
      "{{fem.dt_fraction}} and {dem.linear_stiffness_N_m}");
  ASSERT_EQ(refs.size(), 4u);
  EXPECT_EQ(refs[0].system, "dem");
  EXPECT_EQ(refs[0].name, "dt_fraction");
  EXPECT_EQ(refs[1].name, "speed_of_sound_m_s");
  EXPECT_EQ(refs[2].system, "fem");  // as the sources write it in a format string
  EXPECT_EQ(refs[3].name, "linear_stiffness_N_m");
}

TEST(ParameterRefs, ResolveToKeysOrToTheModulesTerms) {
  const auto key = [](const ParameterRef& p) {
    return p.name == "courant" ? std::string("case.courant") : std::string();
  };
  EXPECT_EQ(millsim::resolve_parameters("lower {sph.courant} or refine {sph.dp_m}.", key),
            "lower case.courant or refine the SPH dp_m.");
  EXPECT_EQ(millsim::resolve_parameters("{fem.dt_fraction}", no_key), "the FE dt_fraction");
  EXPECT_EQ(millsim::resolve_parameters("none {here}", no_key), "none {here}");
}

// Throws error, rethrows it with scenario keys and says what came out: its kind and message.
template <class E>
std::string through_the_scenario(const E& error) {
  try {
    try {
      throw error;
    } catch (const millsim::Error& e) {
      millsim::sim::rethrow_with_scenario_keys(e);
    }
  } catch (const millsim::InputError& e) {
    return "input error on " + e.key() + ": " + e.what();
  } catch (const millsim::InstabilityError& e) {
    return std::string("instability: ") + e.what();
  } catch (const millsim::Error& e) {
    return std::string("error: ") + e.what();
  }
  return "(nothing thrown)";
}

TEST(ScenarioKeys, TheRethrownErrorKeepsItsKind) {
  using millsim::InstabilityError;
  EXPECT_EQ(through_the_scenario(InstabilityError("at t = 1 s: reduce {dem.dt_fraction} (or "
                                                  "{dem.dt_s})")),
            "instability: at t = 1 s: reduce contact.dt_fraction (or contact.dt_s)");
  EXPECT_EQ(through_the_scenario(InstabilityError("nothing to resolve")),
            "instability: nothing to resolve");
  EXPECT_EQ(through_the_scenario(millsim::Error("lower {fem.dt_fraction}")),
            "error: lower structure.dt_fraction");
  EXPECT_EQ(through_the_scenario(millsim::InputError("spacing", "1", "less than {sph.dp_m}")),
            "input error on spacing: spacing = 1: expected less than pulp.dp_m");
}

// Every parameter that a message of dem/, sph/, fem/ or coupling/ names maps to a key of the
// scenario schema.
TEST(ScenarioKeys, EveryParameterTheModulesNameIsAScenarioKey) {
  const std::filesystem::path src = std::filesystem::path(MILLSIM_SOURCE_DIR) / "src/millsim";
  int named = 0;
  for (const char* module : {"dem", "sph", "fem", "coupling"}) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(src / module)) {
      if (!entry.is_regular_file()) continue;
      std::ifstream in(entry.path());
      const std::string text{std::istreambuf_iterator<char>(in), {}};
      for (const ParameterRef& p : millsim::parameter_refs(text)) {
        ++named;
        const std::string key = millsim::sim::scenario_key_of(p);
        if (key.empty())
          ADD_FAILURE() << entry.path() << " names {" << p.system << "." << p.name
                        << "}, which has no scenario key";
        else
          EXPECT_NE(millsim::config::scenario_schema().find(key), nullptr)
              << "{" << p.system << "." << p.name << "} maps to " << key
              << ", not a key of the scenario schema";
      }
    }
  }
  EXPECT_GT(named, 10);  // the scan found the messages
}

}  // namespace
