// The summary's keys of what a scenario built: the run's identity, the charge, the drive, the
// classical power models, and the sizes and steps of the structure and the pulp. The parts of
// the run add their results (sim/part.hpp).
#include <fmt/format.h>

#include "millsim/core/parallel.hpp"
#include "millsim/sim/power_reference.hpp"
#include "millsim/sim/simulation.hpp"

namespace millsim::sim {

namespace {
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}
}  // namespace

void Simulation::summarise_build(nlohmann::json& j) const {
  const Scenario& s = scenario_;
  j["millsim_version"] = MILLSIM_VERSION;
  j["scenario"] = s.source.string();
  j["scenario_hash"] = fmt::format("{:016x}", fnv1a(s.canonical_text));
  j["contact_time_s"] = info_.contact_time_s;
  j["threads"] = thread_count();
  j["ranks"] = comm_->size();
  j["balls"] = info_.balls;
  j["ball_mass_kg"] = info_.ball_mass_kg;
  j["filling_fraction"] = info_.filling_fraction;
  if (!info_.placement.empty()) {
    j["charge_placement"] = info_.placement;
    j["charge_placement_wall_s"] = info_.placement_wall_s;
  }
  j["speed_rpm"] = s.drive.speed_rpm;
  j["critical_speed_rpm"] = s.drive.critical_speed_rpm;
  j["fraction_of_critical"] = s.drive.speed_rpm / s.drive.critical_speed_rpm;
  // The classical power models beside the simulated net power (docs/theory.md sec. 16).
  if (const auto in = mill_power_input(s, info_)) put_power_reference(j, power_reference(*in));
  j["neighbour_rebuilds"] = 0;
  if (fe_) {
    j["fe_elements"] = info_.fe_elements;
    j["fe_nodes"] = info_.fe_nodes;
    j["fe_dt_s"] = info_.fe_dt_s;
    j["fe_substeps"] = fe_substeps_;
    j["coupling_stepping"] = info_.lockstep ? "lockstep" : "multirate";
    j["fe_mass_kg"] = info_.fe_mass_kg;
  }
  if (pulp_) {
    j["pulp_particles"] = info_.pulp_particles;
    j["pulp_wall_particles"] = info_.pulp_wall_particles;
    j["pulp_volume_l"] = 1e3 * info_.pulp_volume_m3;
    j["pulp_dp_m"] = info_.pulp_dp_m;
    j["pulp_dt_s"] = info_.pulp_dt_s;
    j["pulp_speed_of_sound_m_s"] = info_.pulp_c0_m_s;
    if (dem_) {
      j["pulp_ball_resolution"] = info_.pulp_ball_resolution;
      j["pulp_dem_steps"] = pulp_dem_steps_;
    }
  }
}

}  // namespace millsim::sim
