#include "millsim/analysis/bed_packing.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "millsim/core/constants.hpp"

namespace millsim::analysis {

namespace {

// Grid points per smallest diameter, and the core's clearance from walls and surface in largest
// diameters.
constexpr double kSamplesPerDiameter = 4.0;
constexpr double kCoreClearance = 1.5;
// At most this many grid points in the core, and in the profile: a coarser grid in a large mill of
// small balls (an irregular packing is sampled without bias by any grid finer than a ball).
constexpr double kMaxSamples = 2e6;

// Area of the circle of radius r below the chord at height y (the circular segment).
double segment_area(double r, double y) {
  const double h = std::clamp(y / r, -1.0, 1.0);
  return r * r * (std::acos(-h) + h * std::sqrt(1.0 - h * h));
}

// Whether a point lies in a ball: the balls in cells of one largest diameter.
class BallCover {
 public:
  BallCover(std::span<const Vec3> p, std::span<const double> r, double cell)
      : p_(p), r_(r), cell_(cell) {
    for (std::size_t i = 0; i < p.size(); ++i)
      cells_[key(of(p[i].x()), of(p[i].y()), of(p[i].z()))].push_back(i);
  }
  bool covers(const Vec3& q) const {
    const long long ci = of(q.x()), cj = of(q.y()), ck = of(q.z());
    for (long long di = -1; di <= 1; ++di)
      for (long long dj = -1; dj <= 1; ++dj)
        for (long long dk = -1; dk <= 1; ++dk) {
          const auto it = cells_.find(key(ci + di, cj + dj, ck + dk));
          if (it == cells_.end()) continue;
          for (std::size_t b : it->second)
            if ((p_[b] - q).squaredNorm() <= r_[b] * r_[b]) return true;
        }
    return false;
  }

 private:
  long long of(double v) const { return static_cast<long long>(std::floor(v / cell_)); }
  static long long key(long long i, long long j, long long k) {
    return (i * 4099 + j) * 4099 + k;  // keys that collide only add candidates to a cell
  }
  std::span<const Vec3> p_;
  std::span<const double> r_;
  double cell_;
  std::unordered_map<long long, std::vector<std::size_t>> cells_;
};

// Solid fraction of the horizontal slice at height y: grid points of spacing h with |x| <
// half_width, inside radius r_max and z in [z_lo, z_hi]; -1 where the slice has no point.
double slice_fraction(const BallCover& cover, double y, double h, double half_width, double r_max,
                      double z_lo, double z_hi) {
  std::size_t points = 0, covered = 0;
  const double chord = std::min(half_width, std::sqrt(std::max(0.0, r_max * r_max - y * y)));
  for (double x = -chord + 0.5 * h; x < chord; x += h)
    for (double z = z_lo + 0.5 * h; z < z_hi; z += h) {
      ++points;
      covered += cover.covers(Vec3(x, y, z)) ? 1 : 0;
    }
  return points > 0 ? static_cast<double>(covered) / static_cast<double>(points) : -1.0;
}

}  // namespace

BedPacking measure_bed(std::span<const Vec3> positions_m, std::span<const double> radii_m,
                       const BedGeometry& g) {
  BedPacking bed;
  if (positions_m.empty()) return bed;
  const double d_max = 2.0 * *std::max_element(radii_m.begin(), radii_m.end());
  const double d_min = 2.0 * *std::min_element(radii_m.begin(), radii_m.end());
  const BallCover cover(positions_m, radii_m, d_max);
  const double clear = kCoreClearance * d_max;
  const double z_lo = g.end_walls ? clear : 0.0;
  const double z_hi = g.end_walls ? g.length_m - clear : g.length_m;
  if (!(z_hi > z_lo)) return bed;

  // The solid-fraction profile across the middle half of the mill, bottom to top.
  const double half_width = 0.5 * g.free_radius_m;
  const double profile_m3 = 2.0 * half_width * 2.0 * g.free_radius_m * (z_hi - z_lo);
  const double h_profile =
      std::max(d_min / kSamplesPerDiameter, std::cbrt(profile_m3 / kMaxSamples));
  std::vector<double> ys, solid;
  for (double y = -g.free_radius_m + 0.5 * h_profile; y < g.free_radius_m; y += h_profile) {
    const double f = slice_fraction(cover, y, h_profile, half_width, g.free_radius_m, z_lo, z_hi);
    if (f < 0.0) continue;
    ys.push_back(y);
    solid.push_back(f);
  }
  // The bed's solid fraction: the median of the slices that hold any ball, below the highest.
  std::vector<double> occupied;
  for (double f : solid)
    if (f > 0.0) occupied.push_back(f);
  if (occupied.empty()) return bed;
  std::nth_element(occupied.begin(), occupied.begin() + occupied.size() / 2, occupied.end());
  const double half_level = 0.5 * occupied[occupied.size() / 2];
  // The surface: where the profile, from the top down, first rises through half the bed's.
  std::size_t k = solid.size();
  while (k-- > 0 && solid[k] < half_level) {
  }
  if (k + 1 >= solid.size()) {
    bed.surface_height_m = ys.back();
  } else {
    const double f = (half_level - solid[k + 1]) / (solid[k] - solid[k + 1]);
    bed.surface_height_m = ys[k + 1] - f * (ys[k + 1] - ys[k]);
  }
  bed.filling_fraction = segment_area(g.mill_radius_m, bed.surface_height_m) /
                         (kPi * g.mill_radius_m * g.mill_radius_m);
  double balls_m3 = 0.0;
  for (double r : radii_m) balls_m3 += 4.0 / 3.0 * kPi * r * r * r;
  bed.porosity =
      1.0 - balls_m3 / (segment_area(g.mill_radius_m, bed.surface_height_m) * g.length_m);
  bed.valid = true;

  // The core, sampled on a grid.
  const double r_core = g.free_radius_m - clear;
  const double y_top = bed.surface_height_m - clear;
  if (!(r_core > 0.0) || !(y_top > -r_core)) return bed;
  const double core_m3 = segment_area(r_core, y_top) * (z_hi - z_lo);
  const double h = std::max(d_min / kSamplesPerDiameter, std::cbrt(core_m3 / kMaxSamples));
  std::size_t covered = 0;
  for (double y = -r_core + 0.5 * h; y < y_top; y += h) {
    const double chord = std::sqrt(std::max(0.0, r_core * r_core - y * y));
    for (double x = -chord + 0.5 * h; x < chord; x += h)
      for (double z = z_lo + 0.5 * h; z < z_hi; z += h) {
        ++bed.samples;
        covered += cover.covers(Vec3(x, y, z)) ? 1 : 0;
      }
  }
  if (bed.samples == 0) return bed;
  bed.core_valid = true;
  bed.core_porosity = 1.0 - static_cast<double>(covered) / static_cast<double>(bed.samples);
  return bed;
}

}  // namespace millsim::analysis
