// Spheres as triangle meshes and as evenly spread points: the surfaces of the balls the pulp
// sees (coupling/sph_dem).
#pragma once

#include <string>
#include <vector>

#include "millsim/geometry/surface.hpp"

namespace millsim::geometry {

// The icosahedron of circumradius `radius_m` about the origin, each face split into four
// `subdivisions` times with the new nodes pushed out onto the sphere (20·4^k triangles,
// 10·4^k + 2 nodes); every normal points outwards.
TriangleMesh icosphere(double radius_m, int subdivisions, const std::string& name);

// n unit vectors spread evenly over the sphere (the Fibonacci lattice: equal-area bands in z,
// successive points turned by the golden angle; González 2010). n = 1 gives +z.
std::vector<Vec3> fibonacci_directions(int n);

}  // namespace millsim::geometry
