#include "millsim/sim/charge.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/sim/charge_layers.hpp"
#include "millsim/sim/charge_sizes.hpp"

namespace millsim::sim {

namespace {

// Rows of the initial lattice across the mill, or layers along it, beyond which it is not built.
constexpr double kMaxLatticeRows = 1e6;

// The initial lattice: cubic, spacing (1 + gap) d_max, inside the free radius and between the end
// walls, each site one ball diameter plus half a gap clear of every wall.
struct Lattice {
  double spacing_m = 0.0, r_free_m = 0.0, z_lo_m = 0.0;
  long long nr = 0, nz = 0;  // rows |i| <= nr across, nz layers along the axis
  bool too_fine = false;     // more than kMaxLatticeRows rows or layers: nr and nz are not set
};

Lattice lattice_of(const Scenario& s, double d_max_m) {
  Lattice l;
  const double gap = s.charge.placement_gap * d_max_m;
  l.spacing_m = d_max_m + gap;
  const double lifter = s.drum.lifters.count > 0 ? s.drum.lifters.height_m : 0.0;
  l.r_free_m = s.mill_radius_m() - lifter - 0.5 * d_max_m - 0.5 * gap;
  l.z_lo_m = 0.5 * d_max_m + 0.5 * gap;
  const double z_hi = s.drum.length_m - 0.5 * d_max_m - 0.5 * gap;
  const double nr = std::floor(l.r_free_m / l.spacing_m);
  const double nz = std::floor((z_hi - l.z_lo_m) / l.spacing_m) + 1.0;
  // Balls this small are refused by check_run_size (grid cells) first; stay within integers.
  if (!(nr < kMaxLatticeRows && nz < kMaxLatticeRows)) {
    l.too_fine = true;
    return l;
  }
  l.nr = static_cast<long long>(nr);  // negative: no room at all, no rows
  l.nz = std::max(0LL, static_cast<long long>(nz));
  return l;
}

// Largest |ix| of the sites in row iy inside the free radius (x² + y² <= r²), or -1 for none.
long long row_half_width(const Lattice& l, long long iy) {
  const double y = static_cast<double>(iy) * l.spacing_m;
  const double r2 = l.r_free_m * l.r_free_m;
  if (y * y > r2) return -1;
  const auto inside = [&](long long ix) {
    const double x = static_cast<double>(ix) * l.spacing_m;
    return x * x + y * y <= r2;
  };
  // Start from the analytic bound and correct it by the exact test used for the sites.
  long long ix = std::min(l.nr, static_cast<long long>(std::sqrt(r2 - y * y) / l.spacing_m));
  while (ix < l.nr && inside(ix + 1)) ++ix;
  while (ix >= 0 && !inside(ix)) --ix;
  return ix;
}

}  // namespace

double lattice_site_count(const Scenario& s, double d_max_m) {
  const Lattice l = lattice_of(s, d_max_m);
  if (l.too_fine) return std::numeric_limits<double>::infinity();
  double sites = 0.0;
  for (long long iy = -l.nr; iy <= l.nr; ++iy)
    sites += static_cast<double>(2 * row_half_width(l, iy) + 1) * static_cast<double>(l.nz);
  return sites;
}

namespace {

dem::Balls place_on_lattice(const Scenario& s, const std::vector<double>& diameters_m) {
  const double d_max = *std::max_element(diameters_m.begin(), diameters_m.end());
  const double gap = s.charge.placement_gap * d_max;
  const Lattice l = lattice_of(s, d_max);
  if (l.too_fine)
    throw InputError("charge.diameter_m", fmt::format("{:g}", d_max),
                     "balls large enough for an initial lattice of at most 10^6 rows across the "
                     "mill");
  const double sites_total = lattice_site_count(s, d_max);
  if (sites_total < static_cast<double>(diameters_m.size()))
    throw InputError(
        count_key(s.charge), count_value(s.charge),
        fmt::format("a charge that fits the initial lattice ({:.0f} sites for {} balls); "
                    "lower the filling or charge.placement_gap, or place the balls in "
                    "close-packed layers (charge.placement = \"layers\" or \"auto\")",
                    sites_total, diameters_m.size()));
  // Lowest sites first (by y, then x, then z): the order in which the rows are walked. Only as
  // many sites as there are balls are made, however large the mill.
  std::vector<Vec3> sites;
  sites.reserve(diameters_m.size());
  for (long long iy = -l.nr; iy <= l.nr && sites.size() < diameters_m.size(); ++iy) {
    const long long half = row_half_width(l, iy);
    const double y = static_cast<double>(iy) * l.spacing_m;
    for (long long ix = -half; ix <= half && sites.size() < diameters_m.size(); ++ix)
      for (long long iz = 0; iz < l.nz && sites.size() < diameters_m.size(); ++iz)
        sites.emplace_back(static_cast<double>(ix) * l.spacing_m, y,
                           l.z_lo_m + static_cast<double>(iz) * l.spacing_m);
  }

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

}  // namespace

Placement placement_for(const Scenario& s, const std::vector<double>& diameters_m) {
  if (s.charge.placement != Placement::automatic) return s.charge.placement;
  const double d_max = *std::max_element(diameters_m.begin(), diameters_m.end());
  return lattice_site_count(s, d_max) >= static_cast<double>(diameters_m.size())
             ? Placement::lattice
             : Placement::layers;
}

dem::Balls place_charge(const Scenario& s, const std::vector<double>& diameters_m) {
  return placement_for(s, diameters_m) == Placement::layers ? place_in_layers(s, diameters_m)
                                                            : place_on_lattice(s, diameters_m);
}

}  // namespace millsim::sim
