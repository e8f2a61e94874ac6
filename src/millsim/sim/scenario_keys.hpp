// The scenario keys of the module parameters that error messages name ({dem.dt_fraction},
// core/parameter_refs.hpp): what turns a module's advice into the key a scenario's author sets.
#pragma once

#include <string>

#include "millsim/core/parameter_refs.hpp"

namespace millsim::sim {

// The scenario key that sets p ("contact.dt_fraction" for dem dt_fraction), or "" for none.
std::string scenario_key_of(const ParameterRef& p);

// Call in the handler of an exception from building or running a scenario: throws e again with
// the parameters its message names written as scenario keys (rethrow_resolved).
[[noreturn]] void rethrow_with_scenario_keys(const Error& e);

}  // namespace millsim::sim
