// `millsim post`: recompute the torque analysis of a finished run from its full-rate torque
// (torque_full.csv), with the run's analysis settings or overridden ones, and refresh its files.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace millsim::sim {

// Rewrites torque.csv, torque_by_angle.csv and the torque keys of summary.json in run_dir.
// overrides: "analysis.key=value" strings. Returns the updated summary.
nlohmann::json postprocess_run(const std::filesystem::path& run_dir,
                               const std::vector<std::string>& overrides);

}  // namespace millsim::sim
