// Wall surfaces and set-up shared by the SPH verification tests: closed boxes (tanks) and
// cylinders as triangle Surfaces, and a system built on the SPH lattice inside them.
#pragma once

#include <memory>
#include <vector>

#include "millsim/geometry/box.hpp"
#include "millsim/geometry/mill_geometry.hpp"
#include "millsim/geometry/surface.hpp"
#include "millsim/sph/lattice.hpp"
#include "millsim/sph/system.hpp"

namespace millsim::test {

// A closed box [lower, upper], every normal pointing into the box.
inline geometry::Surface box_surface(const Vec3& lo, const Vec3& hi, const std::string& name) {
  return geometry::surface_at_rest(geometry::closed_box(lo, hi, name));
}

// A surface from a body-frame mesh, at rest.
inline geometry::Surface surface_of(const geometry::TriangleMesh& m) {
  return geometry::surface_at_rest(m);
}

}  // namespace millsim::test
