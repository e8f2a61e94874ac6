// ChargeShape: shell-layer occupancy histogram and the search for the charge sector's ends.
#include "millsim/analysis/charge_shape.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"

namespace millsim::analysis {

namespace {

constexpr double kHalfTurnDeg = 180.0;
// The charge's bottom: the seed bin is the fullest one whose centre lies within this of 6 o'clock.
constexpr double kBottomHalfWidthDeg = 90.0;
// The threshold and the sector it selects settle in two or three passes; this is a safety stop.
constexpr int kMaxSectorPasses = 50;

struct Sector {
  long lo = 0;  // first and last bin
  long hi = -1;
  bool operator==(const Sector&) const = default;
};

}  // namespace

ChargeShape::ChargeShape(ChargeShapeSettings settings) : settings_(settings) {
  const auto& s = settings_;
  if (!(s.mill_radius_m > 0.0) || !std::isfinite(s.mill_radius_m)) {
    throw InputError("mill_radius_m", fmt::format("{}", s.mill_radius_m), "a positive radius in m");
  }
  if (s.rotation_sign != 1 && s.rotation_sign != -1) {
    throw InputError("rotation_sign", fmt::format("{}", s.rotation_sign), "+1 or -1");
  }
  const double bins = 2.0 * kHalfTurnDeg / s.bin_width_deg;
  if (!(s.bin_width_deg > 0.0) || !(s.bin_width_deg <= kBottomHalfWidthDeg) ||
      std::abs(bins - std::round(bins)) > 1e-9 * bins) {
    throw InputError("bin_width_deg", fmt::format("{}", s.bin_width_deg),
                     "a bin width in degrees that divides 360 and is at most 90");
  }
  if (!(s.layer_depth_diameters > 0.0) || !std::isfinite(s.layer_depth_diameters)) {
    throw InputError("layer_depth_diameters", fmt::format("{}", s.layer_depth_diameters),
                     "a positive number of ball diameters");
  }
  if (!(s.threshold_fraction > 0.0 && s.threshold_fraction < 1.0)) {
    throw InputError("threshold_fraction", fmt::format("{}", s.threshold_fraction),
                     "a fraction of the median occupancy in (0, 1)");
  }
  occupancy_.assign(static_cast<std::size_t>(std::lround(bins)), 0.0);
}

double ChargeShape::charge_angle_deg(double x_m, double y_m, int rotation_sign) {
  // From -y towards the direction the shell moves at the bottom: +x for ω > 0 about +z.
  return std::atan2(static_cast<double>(rotation_sign) * x_m, -y_m) * kDegPerRad;
}

double ChargeShape::bin_centre_deg(std::size_t i) const {
  return -kHalfTurnDeg + (static_cast<double>(i) + 0.5) * settings_.bin_width_deg;
}

void ChargeShape::add_snapshot(std::span<const Vec3> positions_m, std::span<const double> radii_m) {
  if (positions_m.size() != radii_m.size()) {
    throw Error(fmt::format("ChargeShape: {} ball positions but {} radii", positions_m.size(),
                            radii_m.size()));
  }
  ++snapshots_;
  if (radii_m.empty()) return;

  double radius_sum_m = 0.0;
  for (const double r : radii_m) radius_sum_m += r;
  const double mean_diameter_m = 2.0 * radius_sum_m / static_cast<double>(radii_m.size());
  const double inner_m =
      settings_.mill_radius_m - settings_.layer_depth_diameters * mean_diameter_m;

  const std::size_t bins = occupancy_.size();
  for (std::size_t i = 0; i < positions_m.size(); ++i) {
    const Vec3& p = positions_m[i];
    if (std::hypot(p.x(), p.y()) <= inner_m) continue;
    const double angle_deg = charge_angle_deg(p.x(), p.y(), settings_.rotation_sign);
    auto bin = static_cast<std::size_t>((angle_deg + kHalfTurnDeg) / settings_.bin_width_deg);
    bin = std::min(bin, bins - 1);  // atan2 returns +180° exactly for a ball on the top
    const double r = radii_m[i];
    occupancy_[bin] += r * r * r;  // ∝ mass at one density
  }
}

ChargeShapeResult ChargeShape::result() const {
  ChargeShapeResult out;
  out.snapshots = snapshots_;
  const long n = static_cast<long>(occupancy_.size());
  const auto occ = [&](long j) { return occupancy_[static_cast<std::size_t>(j)]; };
  const auto centre_deg = [&](long j) {
    return -kHalfTurnDeg + (static_cast<double>(j) + 0.5) * settings_.bin_width_deg;
  };

  long seed = -1;
  for (long j = 0; j < n; ++j) {
    if (std::abs(centre_deg(j)) < kBottomHalfWidthDeg && (seed < 0 || occ(j) > occ(seed))) seed = j;
  }
  if (seed < 0 || !(occ(seed) > 0.0)) return out;

  // The contiguous run of bins at or above the threshold that contains the seed. It does not cross
  // the top (bins 0 and n - 1 meet at ±180°): the toe lies on the falling side, the shoulder on the
  // rising side, and a layer that stays occupied over the top has no end there.
  const auto sector_at = [&](double threshold) {
    Sector s{seed, seed};
    while (s.hi + 1 < n && occ(s.hi + 1) >= threshold) ++s.hi;
    while (s.lo > 0 && occ(s.lo - 1) >= threshold) --s.lo;
    return s;
  };
  const auto median_of = [&](const Sector& s) {
    std::vector<double> values;
    for (long j = s.lo; j <= s.hi; ++j) values.push_back(occ(j));
    const auto mid = values.begin() + static_cast<long>(values.size() / 2);
    std::nth_element(values.begin(), mid, values.end());
    if (values.size() % 2 == 1) return *mid;
    return 0.5 * (*mid + *std::max_element(values.begin(), mid));
  };

  double threshold = settings_.threshold_fraction * occ(seed);
  Sector sector = sector_at(threshold);
  for (int pass = 0; pass < kMaxSectorPasses; ++pass) {
    threshold = settings_.threshold_fraction * median_of(sector);
    if (occ(seed) < threshold) return out;  // the bottom is not part of the dense sector
    const Sector next = sector_at(threshold);
    if (next == sector) break;
    sector = next;
  }
  // Linear interpolation of the occupancy between the centres of the last bin in and the first out.
  const auto crossing_deg = [&](long inside, long outside) {
    const double fraction = (occ(inside) - threshold) / (occ(inside) - occ(outside));
    return centre_deg(inside) + fraction * (centre_deg(outside) - centre_deg(inside));
  };
  // An end that reached the top is not an end: the layer there is carried over (centrifuging), and
  // that side is left NaN.
  if (sector.lo > 0) out.toe_deg = crossing_deg(sector.lo, sector.lo - 1);
  if (sector.hi + 1 < n) out.shoulder_deg = crossing_deg(sector.hi, sector.hi + 1);
  out.valid = sector.lo > 0 && sector.hi + 1 < n;
  return out;
}

}  // namespace millsim::analysis

namespace millsim::analysis {

void ChargeShape::restore(std::vector<double> occupancy, int snapshots) {
  if (occupancy.size() != occupancy_.size() || snapshots < 0)
    throw Error(
        fmt::format("charge-shape state with {} bins and {} snapshots does not fit a "
                    "histogram of {} bins",
                    occupancy.size(), snapshots, occupancy_.size()));
  occupancy_ = std::move(occupancy);
  snapshots_ = snapshots;
}

}  // namespace millsim::analysis
