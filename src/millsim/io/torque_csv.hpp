// The torque files of a run folder (README.md, the run folder): torque.csv, the 100 Hz samples, and
// torque_by_angle.csv, the mean torque in each angle bin, both laid out like the SALA lab's files.
#pragma once

#include <array>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "millsim/analysis/torque_meter.hpp"

namespace millsim::io {

// The columns of torque.csv and torque_full.csv, and one row: the mill angle in degrees wrapped to
// [0, 360) for either sense of rotation. Every writer of those files uses these two.
const std::vector<std::string>& torque_csv_columns();
std::array<double, 3> torque_csv_row(double time_s, double angle_rad, double torque_Nm);

// torque.csv from samples (millsim post).
void write_torque_samples(const std::filesystem::path& path,
                          std::span<const analysis::TorqueSample> samples);

// Columns angle_deg,torque_Nm,samples: one row per bin (180 by default), angle_deg = bin centre,
// torque_Nm = nan where no sample fell in the bin.
void write_torque_by_angle(const std::filesystem::path& path, const analysis::TorqueResult& result);

}  // namespace millsim::io
