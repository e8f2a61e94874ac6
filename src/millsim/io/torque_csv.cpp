// torque.csv and torque_by_angle.csv from the TorqueMeter's samples and result.
#include "millsim/io/torque_csv.hpp"

#include <vector>

#include "millsim/io/csv.hpp"

namespace millsim::io {

void write_torque_samples(const std::filesystem::path& path,
                          std::span<const analysis::TorqueSample> samples) {
  std::vector<std::vector<double>> rows;
  rows.reserve(samples.size());
  for (const auto& s : samples) {
    rows.push_back({s.time_s, analysis::wrap_angle_deg(s.angle_rad), s.torque_Nm});
  }
  write_csv_atomic(path, {"time_s", "angle_deg", "torque_Nm"}, rows);
}

void write_torque_by_angle(const std::filesystem::path& path,
                           const analysis::TorqueResult& result) {
  std::vector<std::vector<double>> rows;
  rows.reserve(result.bin_torque_Nm.size());
  for (std::size_t b = 0; b < result.bin_torque_Nm.size(); ++b) {
    rows.push_back({result.bin_centre_deg(b), result.bin_torque_Nm[b],
                    static_cast<double>(result.bin_samples[b])});
  }
  write_csv_atomic(path, {"angle_deg", "torque_Nm", "samples"}, rows);
}

}  // namespace millsim::io
