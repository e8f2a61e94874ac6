// Closest point of a triangle to a point, and which feature (face, edge, vertex) it lies on.
// Used by every sphere-against-surface contact (rigid walls and FE surfaces) and the SPH walls.
#pragma once

#include <limits>

#include "millsim/core/types.hpp"

namespace millsim::spatial {

enum class Feature : std::uint8_t { face, edge, vertex };

struct ClosestPoint {
  Vec3 point;
  Feature feature;
  // For an edge: local vertex indices (first, second) of the edge, first < second.
  // For a vertex: its local index in first. Unused for a face.
  std::uint8_t first = 0;
  std::uint8_t second = 0;
};

// Region test on the barycentric coordinates (Ericson 2005, Real-Time Collision Detection, §5.1.5).
ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Signed distance of a point p to one oriented surface, from its candidate triangles offered one
// at a time: the closest point decides the distance; among triangles at the same distance
// (within `tie`: those sharing the closest edge or vertex) the one seen most squarely from p
// decides the sign, which is then right at the edges and vertices of a closed, oriented mesh.
// Positive in front of the faces (on the side their normals point to).
struct SignedDistance {
  double distance = std::numeric_limits<double>::infinity();
  double cosine = 0.0;         // (p − q)·n / |p − q| of the deciding triangle
  Index triangle = -1;         // the deciding triangle
  Vec3 point = Vec3::Zero();   // its closest point q
  Vec3 normal = Vec3::Zero();  // its unit normal

  void add(const Vec3& p, Index t, const Vec3& a, const Vec3& b, const Vec3& c, double tie);
  double value() const { return cosine > 0.0 ? distance : -distance; }
};

}  // namespace millsim::spatial
