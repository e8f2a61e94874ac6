// Operations on a TriangleMesh that every mesh source needs: welding coincident nodes, dropping
// degenerate triangles, rigid placement and measurement (area, oriented area vectors).
#pragma once

#include <cstddef>

#include "millsim/core/types.hpp"
#include "millsim/geometry/surface.hpp"

namespace millsim::geometry {

// Oriented area vector (b - a) x (c - a) / 2 of one triangle: |v| is its area, v / |v| its normal
// (pointing into the region the particles occupy, by the Triangle convention).
Vec3 area_vector_m2(const TriangleMesh& mesh, const Triangle& triangle);

// Sum of the triangle areas.
double surface_area_m2(const TriangleMesh& mesh);

// Merges nodes closer than tolerance_m to one another (first occurrence wins, order preserved) and
// renumbers the triangles. Uses a hash grid of cells tolerance_m wide, so the cost is O(n).
// tolerance_m = 0 merges only bit-identical coordinates. Returns the number of nodes removed.
std::size_t weld_nodes(TriangleMesh& mesh, double tolerance_m);

// Removes triangles with a repeated node or (numerically) collinear corners, then unused nodes.
// Returns the number of triangles removed.
std::size_t remove_degenerate_triangles(TriangleMesh& mesh);

// Removes nodes that no triangle references and renumbers the triangles.
void remove_unused_nodes(TriangleMesh& mesh);

// x -> scale * x + offset_m for every node. scale must be finite and > 0 (a mirror would flip the
// orientation of every triangle).
void transform(TriangleMesh& mesh, double scale, const Vec3& offset_m);

// Appends the nodes and triangles of `from` to `into` without welding.
void append(TriangleMesh& into, const TriangleMesh& from);

// Throws millsim::Error if a triangle references a missing node or a node is not finite.
void validate(const TriangleMesh& mesh);

}  // namespace millsim::geometry
