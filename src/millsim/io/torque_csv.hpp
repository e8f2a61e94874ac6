// The torque files of a run folder (DESIGN.md §6): torque.csv, the 100 Hz samples, and
// torque_by_angle.csv, the mean torque in each angle bin, both laid out like the SALA lab's files.
#pragma once

#include <filesystem>
#include <span>

#include "millsim/analysis/torque_meter.hpp"

namespace millsim::io {

// Columns time_s,angle_deg,torque_Nm; angle_deg is the mill angle wrapped to [0, 360).
void write_torque_samples(const std::filesystem::path& path,
                          std::span<const analysis::TorqueSample> samples);

// Columns angle_deg,torque_Nm,samples: one row per bin (180 by default), angle_deg = bin centre,
// torque_Nm = nan where no sample fell in the bin.
void write_torque_by_angle(const std::filesystem::path& path, const analysis::TorqueResult& result);

}  // namespace millsim::io
