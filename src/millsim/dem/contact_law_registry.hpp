// The DEM pair contact laws by name, one registry per slot (normal, tangential, rolling): what a
// scenario may name, what each law reads, its stable-step contribution and how it sets up a
// PairLaw. A law is one file in dem/laws/ plus its line in contact_law_registry.cpp;
// evaluate_contact switches on the cheap per-pair choices (NormalSpring, RollingLaw) the entries
// put into PairLaw.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "millsim/dem/material.hpp"

namespace millsim::dem {

struct PairLaw;

// A normal law: an elastic spring evaluated per contact and the damping coefficient α of
// F_d = α √(m* k_n) δ̇ (k_n = dF_e/dδ) it derives from the pair's restitution. Its contact time and
// stable step are those of its spring (contact_time_s, peak_omega_times_contact_time).
struct NormalLawSpec {
  NormalLaw id;
  const char* name;
  const char* description;  // one line, for the input reference
  const char* parameters;   // what it reads from the scenario
  NormalSpring spring;
  bool attractive_damping;                      // the total normal force is not clipped at zero
  double min_restitution;                       // lowest restitution its damping_alpha accepts
  double (*damping_alpha)(double restitution);  // for restitution in [min_restitution, 1)
  void (*check)(const PairLaw& law);            // InputError for a pair it cannot use (may be null)
};

// A tangential law. Its stable-step contribution is the largest stable Δt / t_c of its spring,
// given ω t_c of the normal spring, and its weight on k_t in the run-time stability check
// (StabilityWeights, contact_law.hpp).
struct TangentialLawSpec {
  TangentialLaw id;
  const char* name;
  const char* description;
  const char* parameters;
  double (*stable_dt_fraction)(const PairLaw& law, double peak_omega_times_contact_time);
  double (*stability_weight)(const PairLaw& law);
};

// A rolling law and its stable-step contribution (infinite for a law without a spring).
struct RollingLawSpec {
  RollingLaw id;
  const char* name;
  const char* description;
  const char* parameters;
  double (*stable_dt_fraction)(const PairLaw& law, double peak_omega_times_contact_time);
};

const std::vector<const NormalLawSpec*>& normal_laws();
const std::vector<const TangentialLawSpec*>& tangential_laws();
const std::vector<const RollingLawSpec*>& rolling_laws();

const NormalLawSpec& normal_law(NormalLaw id);
const TangentialLawSpec& tangential_law(TangentialLaw id);
const RollingLawSpec& rolling_law(RollingLaw id);

// Lookups by name: InputError naming the key, the value and the registered names.
const NormalLawSpec& normal_law(std::string_view name,
                                const std::string& key = "contact.normal_law");
const TangentialLawSpec& tangential_law(std::string_view name,
                                        const std::string& key = "contact.tangential_law");
const RollingLawSpec& rolling_law(std::string_view name,
                                  const std::string& key = "contact.rolling_law");

// The registered names in registration order (the scenario schema's choices).
std::vector<std::string> normal_law_names();
std::vector<std::string> tangential_law_names();
std::vector<std::string> rolling_law_names();

// "`a`: description; `b`: description" for the input reference.
std::string normal_law_docs();
std::string rolling_law_docs();

}  // namespace millsim::dem
