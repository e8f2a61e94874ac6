#include "millsim/sim/charge_layers.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "millsim/core/error.hpp"
#include "millsim/sim/charge_sizes.hpp"

namespace millsim::sim {

namespace {

// One horizontal layer: its centre height, the spacing of its triangular lattice and whether it
// sits on the hollows of the layer below (hexagonal close packing, ABAB).
struct Layer {
  double y_m = 0.0, spacing_m = 0.0;
  bool shifted = false;
};

// The sites of a layer inside the free circle of radius r_free_m and between z_lo_m and z_hi_m,
// nearest the mill's vertical mid-plane first (a partial top layer is then centred).
std::vector<Vec3> layer_sites(const Layer& l, double r_free_m, double z_lo_m, double z_hi_m) {
  std::vector<Vec3> sites;
  const double chord = std::sqrt(std::max(0.0, r_free_m * r_free_m - l.y_m * l.y_m));
  const double s = l.spacing_m, row = s * std::sqrt(3.0) / 2.0;
  // The shifted layer lies over the centroids of the triangles below: (s/2, s/(2√3)).
  const double z0 = z_lo_m + (l.shifted ? s / (2.0 * std::sqrt(3.0)) : 0.0);
  for (long k = 0; z0 + static_cast<double>(k) * row <= z_hi_m; ++k) {
    const double x0 = (k % 2 == 1 ? 0.5 * s : 0.0) + (l.shifted ? 0.5 * s : 0.0);
    const double z = z0 + static_cast<double>(k) * row;
    for (long i = static_cast<long>(std::ceil((-chord - x0) / s));
         x0 + static_cast<double>(i) * s <= chord; ++i)
      sites.emplace_back(x0 + static_cast<double>(i) * s, l.y_m, z);
  }
  std::stable_sort(sites.begin(), sites.end(),
                   [](const Vec3& a, const Vec3& b) { return std::abs(a.x()) < std::abs(b.x()); });
  return sites;
}

}  // namespace

dem::Balls place_in_layers(const Scenario& s, const std::vector<double>& diameters_m) {
  std::vector<std::size_t> order(diameters_m.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return diameters_m[a] > diameters_m[b]; });
  const double g = s.charge.placement_gap;
  const double lifter = s.drum.lifters.count > 0 ? s.drum.lifters.height_m : 0.0;

  std::vector<Vec3> position(diameters_m.size());
  std::size_t next = 0;
  Layer layer;
  bool first = true;
  while (next < order.size()) {
    const double d = diameters_m[order[next]];  // the largest ball left sets the layer
    const double spacing = d * (1.0 + g);
    const double r_free = s.mill_radius_m() - lifter - 0.5 * spacing;
    if (first) {
      layer = {-r_free, spacing, false};
      first = false;
    } else if (spacing == layer.spacing_m) {
      // On the hollows of the layer below: centres one spacing apart, √(2/3) s higher.
      layer = {layer.y_m + spacing * std::sqrt(2.0 / 3.0), spacing, !layer.shifted};
    } else {
      layer = {layer.y_m + 0.5 * (layer.spacing_m + spacing), spacing, false};
    }
    if (layer.y_m > r_free)
      throw InputError(
          count_key(s.charge), count_value(s.charge),
          fmt::format("a charge that fits the mill: close-packed layers of the balls, sorted by "
                      "size, hold {} of the {} balls inside the free radius {:.4g} m (the shell "
                      "less the lifters); lower the filling, charge.bed_porosity or "
                      "charge.placement_gap",
                      next, diameters_m.size(), s.mill_radius_m() - lifter));
    for (const Vec3& p :
         layer_sites(layer, r_free, 0.5 * spacing, s.drum.length_m - 0.5 * spacing)) {
      if (next == order.size()) break;
      position[order[next++]] = p;
    }
  }

  // Jitter breaks the symmetry: each ball moves less than 0.49 gap of its own diameter, less than
  // half of its layer's gap, so none overlap and none touches a wall.
  std::mt19937_64 rng(s.seed + 7919u);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  dem::Balls balls;
  for (std::size_t i = 0; i < diameters_m.size(); ++i) {
    const double jitter = 0.49 * g * diameters_m[i] / std::sqrt(3.0);
    const double jx = u(rng), jy = u(rng), jz = u(rng);  // in this order on every compiler
    const Vec3 p = position[i] + jitter * Vec3(jx, jy, jz);
    balls.add(p, 0.5 * diameters_m[i], s.ball_material.density_kg_m3);
  }
  return balls;
}

}  // namespace millsim::sim
