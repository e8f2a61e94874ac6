#include "millsim/sim/scenario_keys.hpp"

#include <array>

namespace millsim::sim {

namespace {

struct KeyOf {
  std::string_view system, name, key;
};

// One line per parameter a module's message may name (tests/unit/sim/scenario_keys_test.cpp
// checks that every one the sources name is here, with a key of the scenario schema).
constexpr std::array<KeyOf, 11> kKeys{{
    {"dem", "dt_fraction", "contact.dt_fraction"},
    {"dem", "dt_s", "contact.dt_s"},
    {"dem", "reference_speed_m_s", "contact.reference_speed_m_s"},
    {"dem", "max_overlap_fraction", "contact.max_overlap_fraction"},
    {"dem", "linear_stiffness_N_m", "contact.linear_stiffness_N_m"},
    {"dem", "walls", "mill.liner_stl"},  // the walls the balls are held in: the mill's liner
    {"sph", "courant", "pulp.courant"},
    {"sph", "speed_of_sound_m_s", "pulp.speed_of_sound_m_s"},
    {"sph", "dp_m", "pulp.dp_m"},
    {"fem", "dt_fraction", "structure.dt_fraction"},
    {"fem", "element_size_m", "structure.element_size_m"},
}};

}  // namespace

std::string scenario_key_of(const ParameterRef& p) {
  for (const KeyOf& k : kKeys)
    if (k.system == p.system && k.name == p.name) return std::string(k.key);
  return {};
}

void rethrow_with_scenario_keys(const Error& e) {
  rethrow_resolved(e, scenario_key_of);
}

}  // namespace millsim::sim
