// Wall surfaces and set-up shared by the SPH verification tests: closed boxes (tanks) and
// cylinders as triangle Surfaces, and a system built on the SPH lattice inside them.
#pragma once

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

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
  geometry::Surface s;
  s.name = name;
  for (int k = 0; k < 8; ++k)
    s.nodes_m.emplace_back((k & 1) ? hi[0] : lo[0], (k & 2) ? hi[1] : lo[1],
                           (k & 4) ? hi[2] : lo[2]);
  // Quads given counter-clockwise seen from inside the box.
  const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& q : quads) {
    s.triangles.push_back({q[0], q[1], q[2]});
    s.triangles.push_back({q[0], q[2], q[3]});
  }
  // Orient each triangle so its normal points to the box centre.
  const Vec3 centre = 0.5 * (lo + hi);
  for (auto& t : s.triangles) {
    const Vec3 &a = s.nodes_m[t[0]], &b = s.nodes_m[t[1]], &c = s.nodes_m[t[2]];
    if ((b - a).cross(c - a).dot(centre - a) < 0.0) std::swap(t[1], t[2]);
  }
  s.velocities_m_s.assign(s.nodes_m.size(), Vec3::Zero());
  s.clear_forces();
  return s;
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
  geometry::Surface s;
  s.name = m.name;
  s.nodes_m = m.nodes_m;
  s.triangles = m.triangles;
  s.velocities_m_s.assign(s.nodes_m.size(), Vec3::Zero());
  s.clear_forces();
  return s;
}

}  // namespace millsim::test
