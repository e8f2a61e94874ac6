// Set-up shared by the SPH tests: the resolution factor of the verification runs and closed boxes
// (tanks) as triangle Surfaces.
#pragma once

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "millsim/geometry/box.hpp"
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

}  // namespace millsim::test
