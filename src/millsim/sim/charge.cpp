#include "millsim/sim/charge.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <random>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"

namespace millsim::sim {

namespace {

double drum_volume_m3(const Scenario& s) {
  const double r = s.mill_radius_m();
  return kPi * r * r * s.drum.length_m;
}

// E[d³] of the size distribution (number-weighted).
double mean_cubed_diameter(const ChargeSpec& c) {
  if (c.distribution == SizeDistribution::uniform && c.diameter_max_m > c.diameter_min_m) {
    const double a = c.diameter_min_m, b = c.diameter_max_m;
    return (std::pow(b, 4) - std::pow(a, 4)) / (4.0 * (b - a));
  }
  if (c.distribution == SizeDistribution::uniform) return std::pow(c.diameter_min_m, 3);
  return std::pow(c.diameter_m, 3);
}

}  // namespace

long long ball_count_for_filling(const Scenario& s) {
  const auto& c = s.charge;
  if (c.distribution == SizeDistribution::list) {
    long long n = 0;
    for (long long k : c.counts) n += k;
    return n;
  }
  const double v_ball = kPi / 6.0 * mean_cubed_diameter(c);
  const double n = c.filling_fraction * (1.0 - c.bed_porosity) * drum_volume_m3(s) / v_ball;
  return static_cast<long long>(std::llround(n));
}

std::vector<double> ball_diameters(const Scenario& s) {
  const auto& c = s.charge;
  const long long n = ball_count_for_filling(s);
  if (n < 1)
    throw InputError("charge.filling_fraction", fmt::format("{:g}", c.filling_fraction),
                     "a filling that holds at least one ball");
  if (n > c.max_balls)
    throw InputError("charge.filling_fraction", fmt::format("{:g}", c.filling_fraction),
                     fmt::format("a charge of at most charge.max_balls = {} balls ({} requested)",
                                 c.max_balls, n));
  std::vector<double> d;
  d.reserve(static_cast<std::size_t>(n));
  if (c.distribution == SizeDistribution::list) {
    for (std::size_t i = 0; i < c.sizes_m.size(); ++i)
      d.insert(d.end(), static_cast<std::size_t>(c.counts[i]), c.sizes_m[i]);
  } else if (c.distribution == SizeDistribution::uniform) {
    std::mt19937_64 rng(s.seed);
    std::uniform_real_distribution<double> u(c.diameter_min_m, c.diameter_max_m);
    for (long long i = 0; i < n; ++i) d.push_back(u(rng));
  } else {
    d.assign(static_cast<std::size_t>(n), c.diameter_m);
  }
  return d;
}

dem::Balls place_charge(const Scenario& s, const std::vector<double>& diameters_m) {
  const double d_max = *std::max_element(diameters_m.begin(), diameters_m.end());
  const double gap = s.charge.placement_gap * d_max;
  const double spacing = d_max + gap;
  const double lifter = s.drum.lifters.count > 0 ? s.drum.lifters.height_m : 0.0;
  const double r_free = s.mill_radius_m() - lifter - 0.5 * d_max - 0.5 * gap;
  const double z_lo = 0.5 * d_max + 0.5 * gap, z_hi = s.drum.length_m - 0.5 * d_max - 0.5 * gap;

  std::vector<Vec3> sites;
  const int nr = static_cast<int>(std::floor(r_free / spacing));
  const int nz = static_cast<int>(std::floor((z_hi - z_lo) / spacing)) + 1;
  for (int iy = -nr; iy <= nr; ++iy)
    for (int ix = -nr; ix <= nr; ++ix) {
      const double x = ix * spacing, y = iy * spacing;
      if (x * x + y * y > r_free * r_free) continue;
      for (int iz = 0; iz < nz; ++iz) sites.emplace_back(x, y, z_lo + iz * spacing);
    }
  if (sites.size() < diameters_m.size())
    throw InputError("charge.filling_fraction", fmt::format("{:g}", s.charge.filling_fraction),
                     fmt::format("a charge that fits the initial lattice ({} sites for {} balls); "
                                 "lower the filling or charge.placement_gap",
                                 sites.size(), diameters_m.size()));
  std::stable_sort(sites.begin(), sites.end(), [](const Vec3& a, const Vec3& b) {
    if (a.y() != b.y()) return a.y() < b.y();
    if (a.x() != b.x()) return a.x() < b.x();
    return a.z() < b.z();
  });

  // Jitter breaks the lattice symmetry; each ball moves less than gap/2, so none overlap.
  std::mt19937_64 rng(s.seed + 7919u);
  const double jitter = 0.49 * gap / std::sqrt(3.0);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  dem::Balls balls;
  for (std::size_t i = 0; i < diameters_m.size(); ++i) {
    const Vec3 p = sites[i] + Vec3(u(rng), u(rng), u(rng));
    balls.add(p, 0.5 * diameters_m[i], s.ball_material.density_kg_m3);
  }
  return balls;
}

}  // namespace millsim::sim
