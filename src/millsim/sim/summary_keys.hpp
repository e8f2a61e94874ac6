// The summary.json keys of the torque analysis, written by a run and rewritten by `millsim post`.
#pragma once

#include <nlohmann/json.hpp>

#include "millsim/analysis/torque_meter.hpp"

namespace millsim::sim {

inline void put_torque_result(nlohmann::json& summary, const analysis::TorqueResult& r) {
  summary["torque_mean_Nm"] = r.mean_torque_Nm;
  summary["torque_std_Nm"] = r.torque_std_Nm;
  summary["power_net_W"] = r.power_W;
  summary["torque_valid"] = r.valid;
  summary["revolutions_averaged"] = r.revolutions;
  summary["averaging_window_s"] = {r.window_start_s, r.window_end_s};
  summary["torque_samples"] = r.sample_count;
}

}  // namespace millsim::sim
