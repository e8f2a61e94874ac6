// A closed rectangular box as a triangle mesh with its normals pointing inside: the tank of the
// SPH verification cases and benchmarks.
#pragma once

#include <string>

#include "millsim/geometry/surface.hpp"

namespace millsim::geometry {

// The six faces of [lower, upper], two triangles each, every normal pointing into the box.
TriangleMesh closed_box(const Vec3& lower_m, const Vec3& upper_m, const std::string& name);

// A flat rectangle: the plane through `origin` spanned by the edges u and v, two triangles whose
// normal u x v points to the particles' side.
TriangleMesh rectangle(const Vec3& origin_m, const Vec3& u_m, const Vec3& v_m,
                       const std::string& name);

// A Surface at rest over a body-frame mesh (zero velocities and forces).
Surface surface_at_rest(const TriangleMesh& mesh);

}  // namespace millsim::geometry
