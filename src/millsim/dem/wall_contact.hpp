// Sphere-against-triangle contacts, shared by the rigid walls (DemSystem) and the deforming FE
// surfaces (coupling/dem_fem): the candidate contact with one triangle, the reduction of the
// candidates to physical contacts (each counted once), and the hand-over of contact history from
// one step to the next by contact point, which carries friction across triangle boundaries.
#pragma once

#include <array>
#include <cmath>

#include "millsim/core/types.hpp"
#include "millsim/geometry/surface.hpp"
#include "millsim/spatial/closest_point.hpp"

namespace millsim::dem {

// Most triangles one ball can touch at once (a ball in a tight corner of a fine mesh touches a
// few dozen); candidates beyond it are dropped.
inline constexpr int kMaxWallCandidates = 32;
// A new wall contact inherits the history of an old one whose contact point (in the wall's own
// frame) lies within this fraction of the radius.
inline constexpr double kHistoryMatchFraction = 0.5;

// Plain data without initialisers: arrays of candidates are scratch on every ball's stack.
struct WallCandidate {
  Index surface;
  Index triangle;
  spatial::Feature feature;
  Index node_a, node_b;  // node ids of the feature (edge: both; vertex: node_a)
  Vec3 point;            // closest point on the triangle
  Vec3 normal;           // unit, from the wall towards the ball centre
  double overlap_m;
};

// The contact of a sphere (centre x, radius r) with triangle (a, b, c) whose unit normal n points
// to the side balls are on; false when they do not touch, or when the centre lies behind a face
// it touches (the wall's back side). All points in one frame.
inline bool sphere_triangle_candidate(const Vec3& x, double radius, const Vec3& a, const Vec3& b,
                                      const Vec3& c, const Vec3& n, const geometry::Triangle& tri,
                                      Index surface, Index triangle, WallCandidate& out) {
  const spatial::ClosestPoint cp = spatial::closest_point_on_triangle(x, a, b, c);
  const Vec3 d = x - cp.point;
  const double dist2 = d.squaredNorm();
  if (dist2 >= radius * radius) return false;
  if (cp.feature == spatial::Feature::face && d.dot(n) <= 0.0) return false;
  const double dist = std::sqrt(dist2);
  out.surface = surface;
  out.triangle = triangle;
  out.feature = cp.feature;
  out.point = cp.point;
  out.normal = dist > 0.0 ? Vec3(d / dist) : n;
  out.overlap_m = radius - dist;
  out.node_a = out.node_b = -1;
  if (cp.feature == spatial::Feature::edge) {
    out.node_a = std::min(tri[cp.first], tri[cp.second]);
    out.node_b = std::max(tri[cp.first], tri[cp.second]);
  } else if (cp.feature == spatial::Feature::vertex) {
    out.node_a = tri[cp.first];
  }
  return true;
}

// Barycentric coordinates of a point of triangle (a, b, c) (Ericson 2005, §3.4), clamped to the
// triangle so that they are non-negative and sum to one for any closest point.
std::array<double, 3> barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Marks keep[i] for the candidates that are distinct physical contacts. An edge or vertex contact
// is the same contact as a face contact of a triangle that shares that edge or vertex, and
// coincident edge or vertex contacts of neighbouring triangles are one; then, on a faceted smooth
// wall, contacts whose normals differ by less than the merge angle (cos given) are one, the
// deepest. triangle_of(surface, triangle) returns the node ids of a candidate's triangle.
template <class TriangleOf>
void select_physical_contacts(const WallCandidate* cand, int count, double merge_cos,
                              TriangleOf&& triangle_of, bool* keep) {
  auto has_node = [](const geometry::Triangle& t, Index node) {
    return t[0] == node || t[1] == node || t[2] == node;
  };
  for (int i = 0; i < count; ++i) {
    const WallCandidate& c = cand[i];
    keep[i] = true;
    if (c.feature == spatial::Feature::face) continue;
    for (int j = 0; j < count && keep[i]; ++j) {
      if (j == i || cand[j].surface != c.surface) continue;
      const WallCandidate& o = cand[j];
      const geometry::Triangle& tri_o = triangle_of(o.surface, o.triangle);
      if (c.feature == spatial::Feature::edge) {
        if (o.feature == spatial::Feature::face && has_node(tri_o, c.node_a) &&
            has_node(tri_o, c.node_b))
          keep[i] = false;
        else if (o.feature == spatial::Feature::edge && o.node_a == c.node_a &&
                 o.node_b == c.node_b && j < i)
          keep[i] = false;
      } else {  // vertex
        if (o.feature == spatial::Feature::face && has_node(tri_o, c.node_a))
          keep[i] = false;
        else if (o.feature == spatial::Feature::edge &&
                 (o.node_a == c.node_a || o.node_b == c.node_a))
          keep[i] = false;
        else if (o.feature == spatial::Feature::vertex && o.node_a == c.node_a && j < i)
          keep[i] = false;
      }
    }
  }
  for (int i = 0; i < count; ++i) {
    if (!keep[i]) continue;
    for (int j = 0; j < count; ++j) {
      if (j == i || !keep[j]) continue;
      if (cand[i].normal.dot(cand[j].normal) > merge_cos &&
          (cand[j].overlap_m > cand[i].overlap_m ||
           (cand[j].overlap_m == cand[i].overlap_m && j < i))) {
        keep[i] = false;
        break;
      }
    }
  }
}

// The old contact (index into old_points, not yet used) whose point lies nearest to `point` and
// within kHistoryMatchFraction of the radius, or -1. Marks it used.
template <class OldPointOf>
int match_history(const Vec3& point, double radius, int old_count, OldPointOf&& old_point_of,
                  bool* used) {
  int best = -1;
  double best_d2 = std::pow(kHistoryMatchFraction * radius, 2);
  for (int o = 0; o < old_count; ++o) {
    const double d2 = (old_point_of(o) - point).squaredNorm();
    if (!used[o] && d2 < best_d2) {
      best = o;
      best_d2 = d2;
    }
  }
  if (best >= 0) used[best] = true;
  return best;
}

}  // namespace millsim::dem
