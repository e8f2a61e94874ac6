// Worn liner surfaces: node normals and nodal wear depths on a TriangleMesh, and the surface
// receded by the wear with its validity checks (worn-through lifter bars removed).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "millsim/core/types.hpp"
#include "millsim/geometry/surface.hpp"

namespace millsim::geometry {

// Unit node normals into the mill: the mean of the adjacent triangles' unit normals weighted by
// each triangle's angle at the node (Thürmer & Wüthrich 1998, "Computing vertex normals from
// polygonal meshes"), which does not depend on how a flat face is split into triangles. Zero for
// a node no triangle of non-zero area uses.
std::vector<Vec3> node_normals(const TriangleMesh& mesh);

// Offset vector of each node: the m with n_f . m = 1 for the unit normal n_f of every adjacent
// triangle (angle-weighted least squares, minimum norm), so that moving the node by d m moves
// each adjacent face plane by d. It is the node normal on a flat region, n_1 + n_2 + n_3 at a box
// corner and -r / cos(alpha / 2) on a cylinder of facet angle alpha.
std::vector<Vec3> node_offset_vectors(const TriangleMesh& mesh);

// Nodal wear depth from per-triangle depths: the area-weighted mean over the adjacent triangles.
// Throws millsim::InputError naming triangle_depth_m for a wrong size or a negative or non-finite
// depth.
std::vector<double> node_depths(const TriangleMesh& mesh, std::span<const double> triangle_depth_m);

// Connected sets of triangles sharing nodes, each in increasing triangle order, the sets ordered by
// their first triangle (each lifter bar of build_drum's mesh is one, in bar order).
std::vector<std::vector<Index>> triangle_components(const TriangleMesh& mesh);

// The given triangles of a mesh and the nodes they use, renumbered in order of first use.
TriangleMesh submesh(const TriangleMesh& mesh, std::span<const Index> triangles);

// What a receded mesh is: one liner surface (an inverted triangle is an error), or a set of lifter
// bars, one per connected component (a worn-through bar is removed).
enum class WornMeshKind { liner, lifter_bars };

struct RecedeOptions {
  WornMeshKind kind = WornMeshKind::liner;
  double shell_radius_m = 0.0;  // lifter_bars: radius of the shell the bars stand on, > 0
  double min_height_m = 0.0;    // lifter_bars: a bar this high or lower is worn through
  // A triangle whose area falls below this fraction of its area before the step counts as
  // inverted: it has collapsed to an edge or a point.
  double min_area_fraction = 1e-3;
};

struct RemovedComponent {
  std::size_t component = 0;  // index in triangle_components of the input mesh
  std::string reason;
};

struct WornSurface {
  TriangleMesh mesh;                      // the receded mesh without the removed components
  std::vector<Index> source_node;         // input node of each output node
  std::vector<RemovedComponent> removed;  // worn-through lifter bars, in component order
  double max_node_move_m = 0.0;           // largest node displacement, removed bars included
  std::size_t triangles_checked = 0;      // triangles of non-zero area checked for inversion
};

// Moves each node by node_depth_m along minus its offset vector (wear removes material: the
// surface recedes into the liner, away from the balls), then checks each triangle: it is inverted
// when its new normal has a non-positive dot product with its old one, or its area falls below
// min_area_fraction of the old one. For lifter_bars a component with an inverted triangle or a
// height (lifter_shape.hpp) <= min_height_m is removed and listed. Throws millsim::InputError
// naming node_depth_m (wrong size, negative or non-finite depth) or the option, and millsim::Error
// naming the triangle when a liner triangle inverts (the wear step is too large for the mesh).
WornSurface recede(const TriangleMesh& mesh, std::span<const double> node_depth_m,
                   const RecedeOptions& options);

}  // namespace millsim::geometry
