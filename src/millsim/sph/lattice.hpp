// Particle generation on a lattice of spacing dp: which lattice points lie in the fluid region a
// set of wall Surfaces encloses, and the boundary particles behind those surfaces, attached to
// their triangles. Works for any closed set of oriented Surfaces (the mill's walls, an FE lining).
#pragma once

#include <array>
#include <vector>

#include "millsim/core/types.hpp"
#include "millsim/geometry/surface.hpp"
#include "millsim/sph/eos.hpp"
#include "millsim/sph/particles.hpp"

namespace millsim::sph {

struct LatticeSpec {
  double dp_m = 0.0;
  int dimension = 3;           // 2: points in the plane z = seed_m.z only
  double wall_depth_m = 0.0;   // boundary particles within this depth behind the surfaces
  Vec3 seed_m = Vec3::Zero();  // a point inside the fluid region
  // Lattice box (points at lower + (i + ½) dp); on periodic axes its length must be a multiple
  // of dp and the lattice fills it exactly. An axis with lower > upper takes the surfaces'
  // bounding box plus the wall depth.
  Vec3 lower_m = Vec3::Constant(1.0), upper_m = Vec3::Constant(-1.0);
  std::array<bool, 3> periodic{false, false, false};
};

struct Lattice {
  // Points of the fluid region (connected to the seed, in front of every surface),
  // in lattice order.
  std::vector<Vec3> fluid_points_m;
  WallParticles walls;
  double cell_volume = 0.0;  // dp³ (dp² in 2-D)
};

// Classifies the lattice points by their signed distance to each surface (closest point on the
// surface, positive on the side its triangles face) and floods the fluid region from the seed.
// A point is in the fluid region when it lies in front of every surface; a point behind one is
// solid, and becomes a boundary particle of the surface it lies deepest behind when within the
// wall depth. Throws millsim::Error when the seed is not in the fluid region or the region is
// not closed (the flood reaches the edge of the lattice box on a non-periodic axis).
Lattice build_lattice(const std::vector<const geometry::Surface*>& surfaces,
                      const LatticeSpec& spec);

// The points below a level, chosen lowest first along gravity, that fill the given volume
// (count = round(volume / cell volume)), the last, partly filled level evenly spread; throws
// millsim::Error when the region is too small.
std::vector<Vec3> fill_to_volume(const std::vector<Vec3>& points_m, double cell_volume,
                                 double volume, const Vec3& gravity_m_s2);

// The points inside the box [lower, upper].
std::vector<Vec3> points_in_box(const std::vector<Vec3>& points_m, const Vec3& lower_m,
                                const Vec3& upper_m);

}  // namespace millsim::sph

namespace millsim::sph {

// Fluid particles at rest on the given points, in hydrostatic equilibrium under gravity below a
// free surface half a spacing above the highest point: p = ρ₀ |g| (z_s − z), ρ from the equation
// of state, and mass ρ V so that each particle fills its lattice cell.
// Fluid particles of density ρ₀ at rest on the given points, each of mass ρ₀ V: the start of a
// flow without a hydrostatic pressure field (body-force driven, periodic, or without gravity).
Fluid fluid_uniform(const std::vector<Vec3>& points_m, double cell_volume, double rho0_kg_m3);

Fluid fluid_at_rest(const std::vector<Vec3>& points_m, double cell_volume, const Tait& eos,
                    const Vec3& gravity_m_s2, double dp_m);

}  // namespace millsim::sph
