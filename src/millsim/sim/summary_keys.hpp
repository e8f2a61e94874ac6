// The summary.json keys of the torque analysis, written by a run and rewritten by `millsim post`.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "millsim/analysis/torque_meter.hpp"

namespace millsim::sim {

// length_m: the mill's (or the periodic slice's) length, for the figures per metre of mill.
inline void put_torque_result(nlohmann::json& summary, const analysis::TorqueResult& r,
                              double length_m) {
  summary["torque_mean_Nm"] = r.mean_torque_Nm;
  summary["torque_per_length_Nm_per_m"] = r.mean_torque_Nm / length_m;
  summary["power_net_per_length_W_per_m"] = r.power_W / length_m;
  summary["torque_std_Nm"] = r.torque_std_Nm;
  summary["power_net_W"] = r.power_W;
  summary["torque_valid"] = r.valid;
  summary["revolutions_averaged"] = r.revolutions;
  summary["averaging_window_s"] = {r.window_start_s, r.window_end_s};
  summary["torque_samples"] = r.sample_count;
  // Not known: null (a NaN in the JSON would not equal itself when summaries are compared).
  const auto or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; };
  summary["torque_mean_se_Nm"] = or_null(r.mean_torque_se_Nm);
  summary["power_net_se_W"] = or_null(r.mean_torque_se_Nm * r.mean_omega_rad_s);
  summary["steady_state_from_s"] = or_null(r.steady_state_from_s);
  // What the mean torque should be quoted with: a window that holds a transient, or too little.
  nlohmann::json warnings = nlohmann::json::array();
  if (r.steady_state_from_s > r.window_start_s)
    warnings.push_back("the averaging window opens before the torque is stationary (MSER-5: from " +
                       std::to_string(r.steady_state_from_s) +
                       " s): raise analysis.settling_time_s, set it to \"auto\", or run longer");
  if (r.revolutions < 2)
    warnings.push_back("fewer than 2 revolutions averaged: the mean torque is uncertain");
  summary["analysis_warnings"] = warnings;
}

}  // namespace millsim::sim
