// Closest point of a triangle to a point, and which feature (face, edge, vertex) it lies on.
// Used by every sphere-against-surface contact (rigid walls now, FE surfaces later).
#pragma once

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

}  // namespace millsim::spatial
