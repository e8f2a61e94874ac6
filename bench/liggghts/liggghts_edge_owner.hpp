// Which triangle LIGGGHTS 3.8 books a contact on an edge or corner of a mesh on, so that a
// millsim wear map can be laid triangle by triangle over LIGGGHTS' (export_liggghts run
// --wear-edges-as-liggghts).
//
// LIGGGHTS (surface_mesh_I.h, SurfaceMesh::handleSharedEdge and handleCorner) makes a shared edge
// of two non-coplanar triangles active on the higher-numbered one only, and a corner active on the
// highest-numbered triangle that holds it: a contact there is that triangle's. millsim keeps the
// contact of the first candidate (dem/wall_contact.hpp, select_physical_contacts), in practice
// the lower-numbered triangle, so on a lifter's top edges the two codes book the same wear on
// different faces. Only faceted contacts move (an exact surface's have no triangle).
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "millsim/core/types.hpp"
#include "millsim/dem/state.hpp"
#include "millsim/geometry/surface.hpp"

namespace millsim::bench {

class LiggghtsEdgeOwner {
 public:
  // meshes: the walls in the frame of the contacts' points (DemSystem::walls_body_frame()), kept
  // by reference.
  explicit LiggghtsEdgeOwner(const std::vector<geometry::TriangleMesh>& meshes) {
    for (const geometry::TriangleMesh& m : meshes) surfaces_.push_back(topology(m));
  }

  // Moves each faceted contact whose point lies on an edge or corner of its triangle to the
  // triangle LIGGGHTS gives that feature; sums the volumes so moved and those found on a feature.
  void rebook(std::vector<dem::WallWear>& contacts) {
    for (dem::WallWear& w : contacts) {
      if (w.triangle < 0 || w.surface < 0 ||
          static_cast<std::size_t>(w.surface) >= surfaces_.size())
        continue;
      const Surface& s = surfaces_[static_cast<std::size_t>(w.surface)];
      const geometry::Triangle& tri = s.mesh->triangles[static_cast<std::size_t>(w.triangle)];
      Index owner = -1;
      bool corner = false;
      for (int k = 0; k < 3 && owner < 0; ++k)
        if ((s.mesh->nodes_m[tri[k]] - w.point_body).norm() < kOnFeature_m) {
          owner = s.corner_owner[tri[k]];
          corner = true;
        }
      for (int k = 0; k < 3 && owner < 0; ++k) {
        const Index a = tri[k], b = tri[(k + 1) % 3];
        if (distance_to_segment(w.point_body, s.mesh->nodes_m[a], s.mesh->nodes_m[b]) <
            kOnFeature_m) {
          const auto it = s.edge_owner.find(std::minmax(a, b));
          if (it != s.edge_owner.end()) owner = it->second;
        }
      }
      if (owner < 0) continue;
      (corner ? on_corners_m3_ : on_edges_m3_) += w.volume_m3;
      if (owner != w.triangle) {
        moved_m3_ += w.volume_m3;
        w.triangle = owner;
      }
    }
  }

  double on_edges_m3() const { return on_edges_m3_; }
  double on_corners_m3() const { return on_corners_m3_; }
  double moved_m3() const { return moved_m3_; }

 private:
  // A contact point this close to an edge or node lies on it: millsim's closest point on an edge
  // is exact to rounding, and a face contact this near an edge has no measurable weight.
  static constexpr double kOnFeature_m = 1e-9;
  // LIGGGHTS' default curvature: triangles whose normals are parallel to 1 − 1e-5 are coplanar.
  static constexpr double kCoplanarTolerance = 1e-5;

  struct Surface {
    const geometry::TriangleMesh* mesh = nullptr;
    std::map<std::pair<Index, Index>, Index> edge_owner;  // non-coplanar shared edges only
    std::vector<Index> corner_owner;                      // per node, -1 where no corner is active
  };

  static double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (p - (a + t * ab)).norm();
  }

  static Surface topology(const geometry::TriangleMesh& m) {
    Surface s;
    s.mesh = &m;
    std::vector<Vec3> normal;
    for (const auto& t : m.triangles)
      normal.push_back((m.nodes_m[t[1]] - m.nodes_m[t[0]])
                           .cross(m.nodes_m[t[2]] - m.nodes_m[t[0]])
                           .normalized());
    std::map<std::pair<Index, Index>, std::vector<Index>> edges;
    std::vector<std::vector<Index>> at_node(m.nodes_m.size());
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const Index a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
        edges[std::minmax(a, b)].push_back(static_cast<Index>(t));
        at_node[static_cast<std::size_t>(a)].push_back(static_cast<Index>(t));
      }
    std::vector<std::vector<std::pair<Index, bool>>> node_edges(
        m.nodes_m.size());  // far end, active
    for (const auto& [edge, tris] : edges) {
      // Active on one triangle unless coplanar; an unshared edge stays active.
      bool active = tris.size() != 2;
      if (tris.size() == 2 &&
          std::abs(normal[tris[0]].dot(normal[tris[1]])) < 1.0 - kCoplanarTolerance) {
        s.edge_owner[edge] = std::max(tris[0], tris[1]);
        active = true;
      }
      node_edges[static_cast<std::size_t>(edge.first)].emplace_back(edge.second, active);
      node_edges[static_cast<std::size_t>(edge.second)].emplace_back(edge.first, active);
    }
    // A corner is active, on the highest-numbered triangle at the node, unless two of the edges
    // meeting there are colinear (a node inside a straight edge) or none of them is active.
    s.corner_owner.assign(m.nodes_m.size(), -1);
    for (std::size_t n = 0; n < m.nodes_m.size(); ++n) {
      bool any_active = false, colinear = false;
      const auto& ne = node_edges[n];
      for (std::size_t i = 0; i < ne.size(); ++i) {
        any_active = any_active || ne[i].second;
        const Vec3 di = (m.nodes_m[ne[i].first] - m.nodes_m[n]).normalized();
        for (std::size_t j = i + 1; j < ne.size(); ++j) {
          const Vec3 dj = (m.nodes_m[ne[j].first] - m.nodes_m[n]).normalized();
          colinear = colinear || std::abs(di.dot(dj)) > 1.0 - kCoplanarTolerance;
        }
      }
      if (any_active && !colinear && !at_node[n].empty())
        s.corner_owner[n] = *std::max_element(at_node[n].begin(), at_node[n].end());
    }
    return s;
  }

  std::vector<Surface> surfaces_;
  double on_edges_m3_ = 0.0, on_corners_m3_ = 0.0, moved_m3_ = 0.0;
};

}  // namespace millsim::bench
