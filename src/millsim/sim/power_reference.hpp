// The classical mill power models (analysis/power_models.hpp) for a scenario: their input from
// what the scenario builds, and their figures for `millsim info` and summary.json.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "millsim/analysis/power_models.hpp"
#include "millsim/sim/scenario.hpp"

namespace millsim::sim {

struct BuildInfo;

// The models' input: the drum's inner diameter and length, the realised filling and the bed
// porosity, the ball density, the speed as a fraction of the critical speed on the mill
// diameter (Morrell's φ, whatever drive.critical_speed_basis the scenario uses), the mean ball
// diameter and, in the wet mill, the pulp's density and the fraction of the bed voids it fills
// (at most 1; the excess is not modelled as a toe pool, docs/theory.md sec. 16). Empty without a
// charge or at rest.
std::optional<analysis::MillPowerInput> mill_power_input(const Scenario& s, const BuildInfo& info);

// The models' predictions for one input. A model whose input is out of its range has no figure
// and says why in `notes`, so that a run never fails for its reference.
struct PowerReference {
  std::optional<analysis::MorrellResult> morrell;
  std::optional<analysis::HoggFuerstenauResult> hogg_fuerstenau;
  std::optional<analysis::BondRowlandResult> bond_rowland;
  std::vector<std::string> notes;
};

// A mill power model by name: its label in notes and `millsim info`, its figures from an input
// (InputError when the input is out of its range) and its summary keys, which all start with
// power_model_<name> (its net power is power_model_<name>_W).
struct PowerModelSpec {
  const char* name;
  const char* label;
  void (*compute)(const analysis::MillPowerInput& in, PowerReference& ref);
  void (*put)(nlohmann::json& summary, const PowerReference& ref, const std::string& prefix);
};

// The registered models: morrell, hogg_fuerstenau, bond_rowland.
const std::vector<PowerModelSpec>& power_models();

PowerReference power_reference(const analysis::MillPowerInput& in);

// Writes every registered model's keys into a summary: power_model_morrell_W (k·P_t, the net
// power Morrell's C-model predicts), power_model_morrell_charge_motion_W (P_t),
// power_model_morrell_toe_deg / _shoulder_deg, power_model_hogg_fuerstenau_W and
// power_model_bond_rowland_W; null where a model has no figure.
void put_power_reference(nlohmann::json& summary, const PowerReference& ref);

}  // namespace millsim::sim
