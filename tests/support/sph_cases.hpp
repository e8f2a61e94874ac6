// Wall surfaces and set-up shared by the SPH verification tests: closed boxes (tanks) and
// cylinders as triangle Surfaces, and a system built on the SPH lattice inside them.
#pragma once

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "millsim/geometry/box.hpp"
#include "millsim/geometry/mill_geometry.hpp"
#include "millsim/geometry/surface.hpp"
#include "millsim/sph/lattice.hpp"
#include "millsim/sph/system.hpp"

namespace millsim::test {

// Resolution factor of the SPH verification cases: MILLSIM_SPH_REFINE = k (an integer >= 1)
// divides each case's particle spacing by k; unset, the coarse CI resolutions run.
// scripts/sph_verification_fine.sh runs the cases refined.
inline int sph_refinement() {
  const char* v = std::getenv("MILLSIM_SPH_REFINE");
  if (!v || !*v) return 1;
  const int k = std::atoi(v);
  return k >= 1 ? k : 1;
}

// A closed box [lower, upper], two triangles per face, every normal pointing into the box.
inline geometry::Surface box_surface(const Vec3& lo, const Vec3& hi, const std::string& name) {
  return geometry::surface_at_rest(geometry::closed_box(lo, hi, name));
}

// A flat rectangular wall: the plane through `origin` spanned by edges `u` and `v`, two
// triangles whose normal u × v points to the fluid side, at rest.
inline geometry::Surface plate_surface(const Vec3& origin, const Vec3& u, const Vec3& v,
                                       const std::string& name) {
  geometry::Surface s;
  s.name = name;
  s.nodes_m = {origin, origin + u, origin + u + v, origin + v};
  s.triangles = {{0, 1, 2}, {0, 2, 3}};
  s.velocities_m_s.assign(s.nodes_m.size(), Vec3::Zero());
  s.clear_forces();
  return s;
}

// Fluid particles of density ρ₀ (pressure p_b) at rest on the given points, each of mass ρ₀ V:
// the start of a flow without a hydrostatic pressure field (body-force driven, periodic).
inline sph::Fluid uniform_fluid(const std::vector<Vec3>& points_m, double cell_volume,
                                double rho0_kg_m3) {
  sph::Fluid f;
  for (const Vec3& p : points_m) f.add(p, Vec3::Zero(), rho0_kg_m3, rho0_kg_m3 * cell_volume);
  return f;
}

// A surface from a body-frame mesh, at rest.
inline geometry::Surface surface_of(const geometry::TriangleMesh& m) {
  return geometry::surface_at_rest(m);
}

}  // namespace millsim::test
