// Validity checks of a finite-element mesh before a solver sees it: indices in range, finite
// coordinates, no collapsed, flat or inverted element, consistent region data and face sets.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "millsim/core/types.hpp"
#include "millsim/fem/mesh.hpp"

namespace millsim::fem {

// An element is refused when its Jacobian determinant (hexahedron, at the corners and the centre)
// or its signed volume (tetrahedron) is at most this times the cube of its longest edge. For a
// cube of side h the determinant is h^3 / 8 everywhere, so 1e-8 refuses only elements that are
// inverted, flat or folded, not merely distorted ones.
inline constexpr double kMinJacobianRatio = 1e-8;

using geometry::SourceTags;  // the file tags quoted in messages

// Smallest Jacobian determinant of the trilinear map of a hexahedron (Gmsh/VTK node order, see
// mesh.hpp) over its 8 corners and its centre, divided by the cube of its longest edge: 1/8 for a
// cube, negative for an inverted element, ~0 for a flat or collapsed one. `where` (optional) gets
// the point: 0-7 a corner, 8 the centre.
double hex_min_jacobian_ratio(const std::array<Vec3, 8>& corners_m, int* where = nullptr);

// Signed volume of a tetrahedron, (x1-x0) . ((x2-x0) x (x3-x0)) / 6, divided by the cube of its
// longest edge: sqrt(2)/12 = 0.118 for a regular tetrahedron, negative for an inverted one.
double tet_volume_ratio(const std::array<Vec3, 4>& corners_m);

// Throws millsim::Error with a one-line message ("mesh '<source>': <element> ...: <what is wrong>:
// <what to do>") when the mesh has no nodes or no elements; a node coordinate is not finite; a
// region or lifter vector does not have one entry per element, or a lifter number disagrees with
// its region (-1 for the lining, >= 0 for a lifter); an element refers to a node that does not
// exist or uses a node twice; a hexahedron is inverted or degenerate (hex_min_jacobian_ratio <=
// kMinJacobianRatio) or a tetrahedron is (tet_volume_ratio <= kMinJacobianRatio); a face set has
// a node index out of range or repeated. Elements and nodes are named by their 0-based index and,
// where `tags` has them, by their tag in the source file.
void check_mesh(const Mesh& mesh, const std::string& source, const SourceTags& tags = {});

}  // namespace millsim::fem
