// torque.csv and torque_by_angle.csv from the TorqueMeter's samples and result.
#include "millsim/io/torque_csv.hpp"

#include <cmath>
#include <vector>

#include "millsim/core/constants.hpp"

#include "millsim/io/csv.hpp"

namespace millsim::io {

const std::vector<std::string>& torque_csv_columns() {
  static const std::vector<std::string> columns = {"time_s", "angle_deg", "torque_Nm"};
  return columns;
}

std::array<double, 3> torque_csv_row(double time_s, double angle_rad, double torque_Nm) {
  double deg = std::fmod(angle_rad * kDegPerRad, 360.0);  // in (−360, 360), sign of the angle
  if (deg < 0.0) deg += 360.0;
  if (deg >= 360.0) deg = 0.0;  // −ε + 360 can round to 360
  return {time_s, deg, torque_Nm};
}

void write_torque_samples(const std::filesystem::path& path,
                          std::span<const analysis::TorqueSample> samples) {
  std::vector<std::vector<double>> rows;
  rows.reserve(samples.size());
  for (const auto& s : samples) {
    const auto row = torque_csv_row(s.time_s, s.angle_rad, s.torque_Nm);
    rows.emplace_back(row.begin(), row.end());
  }
  write_csv_atomic(path, torque_csv_columns(), rows);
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
