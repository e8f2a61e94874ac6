// The classical mill power models for a scenario (power_reference.hpp).
#include "millsim/sim/power_reference.hpp"

#include <algorithm>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/sim/simulation.hpp"

namespace millsim::sim {

std::optional<analysis::MillPowerInput> mill_power_input(const Scenario& s, const BuildInfo& info) {
  if (info.balls == 0 || info.speed_rpm <= 0.0) return std::nullopt;
  analysis::MillPowerInput in;
  in.mill_diameter_m = s.drum.inner_diameter_m;
  in.mill_length_m = s.drum.length_m;
  in.filling_fraction = info.filling_fraction;
  in.bed_porosity = s.charge.bed_porosity;
  in.ball_density_kg_m3 = s.ball_material.density_kg_m3;
  in.critical_speed_fraction =
      info.speed_rpm * 2.0 * kPi / 60.0 / analysis::critical_speed_rad_s(s.drum.inner_diameter_m);
  in.ball_diameter_m = info.diameter_mean_m;
  if (info.pulp_particles > 0) {
    const double bed_voids_m3 = info.filling_fraction * s.charge.bed_porosity * kPi *
                                s.mill_radius_m() * s.mill_radius_m() * s.drum.length_m;
    in.slurry_density_kg_m3 = s.pulp.settings.eos.rho0_kg_m3;
    in.interstitial_filling =
        bed_voids_m3 > 0.0 ? std::min(1.0, info.pulp_volume_m3 / bed_voids_m3) : 0.0;
  }
  return in;
}

namespace {

// A model's figure, or null where the model had none.
template <class Result, class Field>
nlohmann::json figure(const std::optional<Result>& r, Field field) {
  return r ? nlohmann::json((*r).*field) : nlohmann::json();
}

using analysis::BondRowlandResult;
using analysis::HoggFuerstenauResult;
using analysis::MorrellResult;

const PowerModelSpec kMorrell{
    "morrell",
    "Morrell C-model",
    [](const analysis::MillPowerInput& in, PowerReference& ref) {
      ref.morrell = analysis::morrell_c_model(in);
    },
    [](nlohmann::json& j, const PowerReference& ref, const std::string& prefix) {
      j[prefix + "_W"] = figure(ref.morrell, &MorrellResult::net_W);
      j[prefix + "_charge_motion_W"] = figure(ref.morrell, &MorrellResult::charge_motion_W);
      j[prefix + "_toe_deg"] = figure(ref.morrell, &MorrellResult::toe_deg);
      j[prefix + "_shoulder_deg"] = figure(ref.morrell, &MorrellResult::shoulder_deg);
    },
};

const PowerModelSpec kHoggFuerstenau{
    "hogg_fuerstenau",
    "Hogg & Fuerstenau",
    [](const analysis::MillPowerInput& in, PowerReference& ref) {
      ref.hogg_fuerstenau = analysis::hogg_fuerstenau(in);
    },
    [](nlohmann::json& j, const PowerReference& ref, const std::string& prefix) {
      j[prefix + "_W"] = figure(ref.hogg_fuerstenau, &HoggFuerstenauResult::net_W);
    },
};

const PowerModelSpec kBondRowland{
    "bond_rowland",
    "Bond/Rowland",
    [](const analysis::MillPowerInput& in, PowerReference& ref) {
      ref.bond_rowland = analysis::bond_rowland(in);
    },
    [](nlohmann::json& j, const PowerReference& ref, const std::string& prefix) {
      j[prefix + "_W"] = figure(ref.bond_rowland, &BondRowlandResult::net_W);
    },
};

}  // namespace

const std::vector<PowerModelSpec>& power_models() {
  static const std::vector<PowerModelSpec> all = {kMorrell, kHoggFuerstenau, kBondRowland};
  return all;
}

PowerReference power_reference(const analysis::MillPowerInput& in) {
  PowerReference ref;
  for (const PowerModelSpec& model : power_models()) {
    try {
      model.compute(in, ref);
    } catch (const InputError& e) {
      ref.notes.push_back(std::string(model.label) + ": " + e.what());
    }
  }
  return ref;
}

void put_power_reference(nlohmann::json& summary, const PowerReference& ref) {
  for (const PowerModelSpec& model : power_models())
    model.put(summary, ref, std::string("power_model_") + model.name);
}

}  // namespace millsim::sim
