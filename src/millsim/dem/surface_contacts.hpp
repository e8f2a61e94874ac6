// One ball's contacts with a set of triangles, for the rigid walls (DemSystem) and the deforming FE
// surface (coupling/dem_fem) alike: the triangles the grid offers, reduced to physical contacts,
// each matched with the last evaluation's contacts by contact point and evaluated by the caller;
// contacts that ended book their spring energy as dissipated.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "millsim/core/types.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/exact_surfaces.hpp"
#include "millsim/dem/state.hpp"
#include "millsim/dem/wall_contact.hpp"
#include "millsim/geometry/surface.hpp"
#include "millsim/spatial/triangle_grid.hpp"

namespace millsim::dem {

// What one grid entry is to a ball: beyond its triangle's plane (rejected cheaply), near the
// plane but apart from the triangle, or touching it.
enum class TriangleTest { beyond_plane, apart, touching };

// Rigid meshes in their body frame, binned in a grid that stores each entry's plane, and the
// surfaces met exactly (not in the grid).
class MeshTriangles {
 public:
  // free_radius_m: no triangle comes nearer the axis than this.
  MeshTriangles(const spatial::TriangleGrid& grid,
                const std::vector<geometry::TriangleMesh>& meshes,
                const std::vector<ExactSurface>& exact, double free_radius_m)
      : grid_(grid), meshes_(meshes), exact_(exact), free_radius_m_(free_radius_m) {}

  // Adds the exact surfaces' contacts to cand; returns how many were tested.
  int exact_candidates(const Vec3& x, double radius, WallCandidate* cand, int& count) const {
    for (const ExactSurface& s : exact_)
      if (count < kMaxWallCandidates && sphere_exact_candidate(s, x, radius, cand[count])) ++count;
    return static_cast<int>(exact_.size());
  }

  std::pair<std::size_t, std::size_t> range(const Vec3& x, double radius) const {
    // A sphere within the triangle-free core round the axis touches no triangle.
    if (x.x() * x.x() + x.y() * x.y() < (free_radius_m_ - radius) * (free_radius_m_ - radius) &&
        radius < free_radius_m_)
      return {0, 0};
    return grid_.candidate_range(x);
  }
  TriangleTest test(std::size_t k, const Vec3& x, double radius, WallCandidate& out) const {
    // A ball farther than its radius from the triangle's plane cannot touch it.
    const Eigen::Vector4d& plane = grid_.plane(k);
    if (std::abs(plane.x() * x.x() + plane.y() * x.y() + plane.z() * x.z() - plane.w()) >= radius)
      return TriangleTest::beyond_plane;
    const spatial::TriangleRef& ref = grid_.ref(k);
    const auto& mesh = meshes_[ref.surface];
    const auto& tri = mesh.triangles[ref.triangle];
    return sphere_triangle_candidate(x, radius, mesh.nodes_m[tri[0]], mesh.nodes_m[tri[1]],
                                     mesh.nodes_m[tri[2]], plane.head<3>(), tri, ref.surface,
                                     ref.triangle, out)
               ? TriangleTest::touching
               : TriangleTest::apart;
  }
  const geometry::Triangle& triangle(Index surface, Index triangle) const {
    return meshes_[surface].triangles[triangle];
  }

 private:
  const spatial::TriangleGrid& grid_;
  const std::vector<geometry::TriangleMesh>& meshes_;
  const std::vector<ExactSurface>& exact_;
  double free_radius_m_;
};

// One triangle set (surface 0) over nodes that move in the frame its grid is fixed to, with the
// triangles' current unit normals.
class NodeTriangles {
 public:
  NodeTriangles(const spatial::TriangleGrid& grid, const std::vector<geometry::Triangle>& triangles,
                const std::vector<Vec3>& nodes_m, const std::vector<Vec3>& normals)
      : grid_(grid), triangles_(triangles), nodes_(nodes_m), normals_(normals) {}

  std::pair<std::size_t, std::size_t> range(const Vec3& x, double) const {
    return grid_.candidate_range(x);
  }
  TriangleTest test(std::size_t k, const Vec3& x, double radius, WallCandidate& out) const {
    const Index t = grid_.ref(k).triangle;
    const auto& tri = triangles_[t];
    // A ball farther than its radius from the triangle's plane cannot touch it.
    if (std::abs(normals_[t].dot(x - nodes_[tri[0]])) >= radius) return TriangleTest::beyond_plane;
    return sphere_triangle_candidate(x, radius, nodes_[tri[0]], nodes_[tri[1]], nodes_[tri[2]],
                                     normals_[t], tri, 0, t, out)
               ? TriangleTest::touching
               : TriangleTest::apart;
  }
  const geometry::Triangle& triangle(Index, Index triangle) const { return triangles_[triangle]; }
  int exact_candidates(const Vec3&, double, WallCandidate*, int&) const { return 0; }

 private:
  const spatial::TriangleGrid& grid_;
  const std::vector<geometry::Triangle>& triangles_;
  const std::vector<Vec3>& nodes_;
  const std::vector<Vec3>& normals_;
};

// What one ball's search cost and found (the thread split weighs balls by it).
struct SurfaceScan {
  std::size_t scanned = 0;  // grid entries looked at
  int tested = 0;           // of them near enough to their plane for the closest-point test
  int contacts = 0;         // slots written
};

// The contacts of the ball at x (in the triangles' frame) of the given radius. old_slots holds
// the last evaluation's old_count contacts, new_slots receives this one's; wall_of(slot) gives a
// slot's WallSlot. For each contact, after its WallSlot has its surface, point and history (from
// the old contact nearest its point, or fresh), evaluate(candidate, slot, inherited) computes the
// contact into the slot. Old contacts no new one inherited add their spring energies to the two
// dissipation ledgers. merge_cos: see select_physical_contacts.
// Inlined into its callers: each calls it once per ball with its own evaluate, and a call through
// the lambdas costs the DEM step a few per cent.
template <class Triangles, class Slot, std::size_t kSlots, class WallOf, class Evaluate>
[[gnu::always_inline]] inline SurfaceScan surface_contacts(
    const Triangles& triangles, const Vec3& x, double radius, double merge_cos,
    const std::array<Slot, kSlots>& old_slots, int old_count, std::array<Slot, kSlots>& new_slots,
    WallOf&& wall_of, Evaluate&& evaluate, double& dissipated_tangential_J,
    double& dissipated_rolling_J) {
  SurfaceScan scan;
  const auto [first, last] = triangles.range(x, radius);
  scan.scanned = last - first;
  std::array<WallCandidate, kMaxWallCandidates> cand;
  int nc = 0;
  scan.tested = triangles.exact_candidates(x, radius, cand.data(), nc);
  for (std::size_t k = first; k != last; ++k) {
    WallCandidate c;
    const TriangleTest test = triangles.test(k, x, radius, c);
    if (test == TriangleTest::beyond_plane) continue;
    ++scan.tested;
    if (test == TriangleTest::touching && nc < kMaxWallCandidates) cand[nc++] = c;
  }
  std::array<bool, kMaxWallCandidates> keep{};
  if (nc > 0)
    select_physical_contacts(
        cand.data(), nc, merge_cos,
        [&](Index s, Index t) -> const geometry::Triangle& { return triangles.triangle(s, t); },
        keep.data());

  std::array<bool, kSlots> used{};
  int new_count = 0;
  for (int i = 0; i < nc && new_count < static_cast<int>(kSlots); ++i) {
    if (!keep[i]) continue;
    const WallCandidate& c = cand[i];
    Slot& slot = new_slots[static_cast<std::size_t>(new_count++)];
    WallSlot& wall = wall_of(slot);
    wall.surface = c.surface;
    wall.point_body = c.point;
    const int best = match_history(
        c.point, radius, old_count,
        [&](int o) -> const Vec3& {
          return wall_of(old_slots[static_cast<std::size_t>(o)]).point_body;
        },
        used.data());
    wall.history =
        best >= 0 ? wall_of(old_slots[static_cast<std::size_t>(best)]).history : ContactHistory{};
    evaluate(c, slot, best >= 0);
  }
  scan.contacts = new_count;
  // Contacts that ended take their spring energy with them: book it as dissipated.
  for (int o = 0; o < old_count; ++o) {
    if (used[static_cast<std::size_t>(o)]) continue;
    const WallSlot& wall = wall_of(old_slots[static_cast<std::size_t>(o)]);
    dissipated_tangential_J += wall.history.tangential_energy_J;
    dissipated_rolling_J += wall.history.rolling_energy_J;
  }
  return scan;
}

}  // namespace millsim::dem
