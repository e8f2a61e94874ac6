// Module parameters named in error messages: a module writes {dem.dt_fraction} where it suggests
// a change, in its own terms; the layer that built the system names the key its user sets.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "millsim/core/error.hpp"

namespace millsim {

// A parameter as a message names it, {system.name}: system one of dem, sph, fem; name the
// module's own name for it. In fmt format strings the braces are doubled: "{{dem.dt_fraction}}".
struct ParameterRef {
  std::string_view system;  // "dem", "sph" or "fem"
  std::string_view name;    // e.g. "dt_fraction"
};

// The key that sets a parameter where the system was built (a scenario key); empty where there
// is none: the message then names the parameter in the module's terms (module_parameter_text).
using ParameterNamer = std::function<std::string(const ParameterRef&)>;

// "the DEM dt_fraction": the parameter in the module's terms.
std::string module_parameter_text(const ParameterRef& p);

// The parameters text names, in order (views into text).
std::vector<ParameterRef> parameter_refs(std::string_view text);

// text with each {system.name} replaced by name_of(it), or by module_parameter_text(it) where
// name_of has no key for it.
std::string resolve_parameters(std::string_view text, const ParameterNamer& name_of);

// Call in the handler of e: throws e again, its message resolved, as the same kind of error
// (InputError, InstabilityError or Error); e itself where it names no parameter.
[[noreturn]] void rethrow_resolved(const Error& e, const ParameterNamer& name_of);

}  // namespace millsim
