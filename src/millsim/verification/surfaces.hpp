// Walls at rest for the verification tanks and channels: a closed box and a flat rectangle.
#pragma once

#include <string>

#include "millsim/core/types.hpp"
#include "millsim/geometry/surface.hpp"

namespace millsim::verification {

// The six walls of the box [lo, hi], facing inwards, at rest.
geometry::Surface box_surface(const Vec3& lo, const Vec3& hi, const std::string& name);

// A flat rectangular wall: the plane through `origin` spanned by edges `u` and `v`, two
// triangles whose normal u × v points to the fluid side, at rest.
geometry::Surface plate_surface(const Vec3& origin, const Vec3& u, const Vec3& v,
                                const std::string& name);

}  // namespace millsim::verification
