// Test helpers for the geometry tests: edge incidence of triangle meshes, enclosed volume by the
// divergence theorem, and checks on exception messages.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <utility>

#include "millsim/core/error.hpp"
#include "millsim/geometry/mesh_ops.hpp"
#include "millsim/geometry/surface.hpp"

namespace millsim::geometry::testing {

using DirectedEdges = std::map<std::pair<Index, Index>, int>;

// How often each directed edge a -> b occurs over all triangles (a b c gives ab, bc, ca).
inline DirectedEdges directed_edges(const TriangleMesh& mesh) {
  DirectedEdges edges;
  for (const Triangle& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  }
  return edges;
}

struct EdgeSummary {
  int interior = 0;      // used once in each direction: shared by two consistently oriented faces
  int boundary = 0;      // used once, in one direction only
  int inconsistent = 0;  // used twice in the same direction, or more than twice
};

inline EdgeSummary summarise_edges(const TriangleMesh& mesh) {
  const DirectedEdges edges = directed_edges(mesh);
  EdgeSummary summary;
  for (const auto& [edge, count] : edges) {
    const auto reverse = edges.find({edge.second, edge.first});
    const int reverse_count = reverse == edges.end() ? 0 : reverse->second;
    if (count == 1 && reverse_count == 1) {
      if (edge.first < edge.second) ++summary.interior;
    } else if (count == 1 && reverse_count == 0) {
      ++summary.boundary;
    } else {
      ++summary.inconsistent;
    }
  }
  return summary;
}

// Volume enclosed by a closed mesh, V = (1/3) sum over faces of (c - origin) . n A (divergence
// theorem with F = x / 3), with the normals pointing OUT of the enclosed volume. Faces missing from
// the mesh that lie in a plane through `origin` contribute nothing, so an open mesh can be measured
// by putting the origin in the plane of its missing face.
inline double enclosed_volume_m3(const TriangleMesh& mesh, const Vec3& origin_m = Vec3::Zero()) {
  double volume_m3 = 0.0;
  for (const Triangle& t : mesh.triangles) {
    const Vec3 centroid_m =
        (mesh.nodes_m[t[0]] + mesh.nodes_m[t[1]] + mesh.nodes_m[t[2]]) / 3.0 - origin_m;
    volume_m3 += centroid_m.dot(area_vector_m2(mesh, t)) / 3.0;
  }
  return volume_m3;
}

// Runs f and checks it throws millsim::Error whose message contains every one of `parts`.
template <typename F, typename... Parts>
void expect_error(F&& f, const Parts&... parts) {
  try {
    f();
    ADD_FAILURE() << "expected millsim::Error, nothing was thrown";
  } catch (const Error& e) {
    const std::string message = e.what();
    for (const std::string& part : {std::string(parts)...}) {
      EXPECT_NE(message.find(part), std::string::npos)
          << "message '" << message << "' lacks '" << part << "'";
    }
  }
}

}  // namespace millsim::geometry::testing
