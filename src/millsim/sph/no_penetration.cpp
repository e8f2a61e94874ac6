// SphSystem's no-penetration condition (system.hpp): a fluid particle found behind a wall is put
// back on it, its velocity into the wall removed, and the wall takes the momentum it lost.
#include <array>
#include <cmath>

#include "millsim/core/parallel.hpp"
#include "millsim/spatial/closest_point.hpp"
#include "millsim/sph/loop_blocks.hpp"
#include "millsim/sph/system.hpp"

namespace millsim::sph {

namespace {

// No-penetration condition: the triangles a fluid particle may be behind are those of the
// boundary particles within this many spacings (a point just behind a face has boundary
// particles of its triangle within √3/2 dp, the half diagonal of a lattice cell).
constexpr double kGuardReachFraction = 1.0;
constexpr int kGuardMaxTriangles = 32;
// Distances equal within this fraction of dp are ties between triangles sharing an edge or vertex.
constexpr double kTieFractionOfSpacing = 1e-9;

}  // namespace

// No penetration. The boundary particles' pressure keeps the fluid off a wall only as far as
// the fluid presses on it: where the pressure is near zero (the contact line of a free surface
// on a wall, the wake of a lifter) a particle pressed by gravity or its own inertia can drift
// into the wall. After each drift, every fluid particle with boundary particles within a spacing
// is tested against their triangles by its signed distance to each surface (closest point, sign
// from the most squarely seen triangle, as the lattice classifies its points); one found behind a
// surface is put back on it and its velocity into the wall, relative to the wall, is removed (a
// perfectly inelastic impact with the wall). The wall takes the momentum the particle lost as a
// force over the step at the contact point, so fluid and walls still exchange momentum exactly;
// the kinetic energy lost appears in the energy ledger as dissipation. The count of corrections is
// kept (wall_corrections()) as a measure of how often the pressure alone did not hold the wall.
void SphSystem::keep_fluid_in_front_of_walls(double dt_s) {
  const std::size_t nf = fluid_.size();
  if (walls_.size() == 0 || nf == 0 || settings_.penetration_limit < 0.0) {
    guard_.clear();
    return;
  }
  const double dp = settings_.dp_m;
  const double reach2 = kGuardReachFraction * kGuardReachFraction * dp * dp;
  const double tie = kTieFractionOfSpacing * dp;
  const bool planar = settings_.dimension == 2;
  Fluid& f = fluid_;
  const WallParticles& wp = walls_;
  guarded_.assign(nf, 0);
  guard_scratch_.resize(nf);
  parallel_for_balanced(nf, kFluidBlock, [&](std::size_t a) {
    if (!is_owned(a)) return;  // a ghost: its owner corrects it
    Vec3& x = f.position_m[a];
    // The triangles of the boundary particles within reach, each with the image of x next to it
    // (periodic domains).
    struct Candidate {
      Index surface, triangle;
      Vec3 image;
    };
    std::array<Candidate, kGuardMaxTriangles> cand;
    int nc = 0;
    for (Index k = fw_start_[a]; k < fw_start_[a + 1] && nc < kGuardMaxTriangles; ++k) {
      const Index w = fw_[k];
      const Vec3 r = bins_.separation(x, wp.position_m[w]);
      if (r.squaredNorm() > reach2) continue;
      const Index s = wp.surface[w], t = wp.triangle[w];
      bool seen = false;
      for (int c = 0; c < nc && !seen; ++c) seen = cand[c].surface == s && cand[c].triangle == t;
      if (!seen) cand[nc++] = Candidate{s, t, Vec3(wp.position_m[w] + r)};
    }
    if (nc == 0) return;
    // The deepest signed distance over the surfaces met.
    spatial::SignedDistance deepest, nearest_outer;
    Index deepest_surface = -1, outer_surface = -1;
    Vec3 deepest_image = x;
    for (int c = 0; c < nc; ++c) {
      bool done = false;  // this surface was measured already
      for (int e = 0; e < c && !done; ++e) done = cand[e].surface == cand[c].surface;
      if (done) continue;
      const auto& surf = *surfaces_[cand[c].surface];
      spatial::SignedDistance sd;
      const Sphere& sph = spheres_[static_cast<std::size_t>(cand[c].surface)];
      if (sph.radius_m > 0.0) {
        // A sphere: its exact distance (the few triangles of its boundary particles near x are
        // not the whole of the sphere near x, and their planes misjudge it).
        const Vec3 r = cand[c].image - sph.centre_m;
        const double rn = r.norm();
        sd.normal = rn > 0.0 ? Vec3(r / rn) : Vec3(0.0, 1.0, 0.0);
        sd.distance = std::abs(rn - sph.radius_m);
        sd.cosine = rn > sph.radius_m ? 1.0 : -1.0;
        sd.point = sph.centre_m + sph.radius_m * sd.normal;
        sd.triangle = cand[c].triangle;
      } else {
        for (int e = c; e < nc; ++e) {
          if (cand[e].surface != cand[c].surface) continue;
          const auto& tri = surf.triangles[cand[e].triangle];
          sd.add(cand[e].image, cand[e].triangle, surf.nodes_m[tri[0]], surf.nodes_m[tri[1]],
                 surf.nodes_m[tri[2]], tie);
        }
      }
      if (deepest_surface < 0 || sd.value() < deepest.value()) {
        deepest = sd;
        deepest_surface = cand[c].surface;
        deepest_image = cand[c].image;
      }
      if (cand[c].surface < outer_surfaces_ && sph.radius_m == 0.0 &&
          (outer_surface < 0 || sd.distance < nearest_outer.distance)) {
        nearest_outer = sd;
        outer_surface = cand[c].surface;
      }
    }
    const auto& per_triangle =
        triangle_penetration_limit_[static_cast<std::size_t>(deepest_surface)];
    const double depth_limit =
        (per_triangle.empty() ? penetration_limit_[static_cast<std::size_t>(deepest_surface)]
                              : per_triangle[static_cast<std::size_t>(deepest.triangle)]) *
        dp;
    // The correction: the surface and triangle that take it, the contact point, the normal.
    Index surface = deepest_surface;
    Index triangle = deepest.triangle;
    Vec3 point = deepest.point;
    Vec3 n = deepest.normal;
    bool outer = false;
    if (depth_limit >= 0.0 && deepest.value() < -depth_limit) {
      if (planar) {
        n[2] = 0.0;
        n.normalize();
      }
      // Back to the limit depth along the normal.
      x += (-depth_limit - deepest.value()) * n;
      if (planar) x[2] = deepest_image[2];
      bins_.wrap(x);
    } else {
      // In front of every triangle's limit: the outer radial bound.
      const double rxy = std::hypot(x[0], x[1]);
      const double bound = outer_radius_m_ + outer_limit_ * dp;
      if (outer_surface < 0 || outer_limit_ < 0.0 || !(rxy > bound)) return;
      n = Vec3(-x[0] / rxy, -x[1] / rxy, 0.0);
      point = Vec3(-outer_radius_m_ * n[0], -outer_radius_m_ * n[1], x[2]);
      x[0] = -bound * n[0];
      x[1] = -bound * n[1];
      surface = outer_surface;
      triangle = nearest_outer.triangle;
      outer = true;
    }
    const auto& surf = *surfaces_[surface];
    const auto& tri = surf.triangles[triangle];
    const Vec3 &n0 = surf.nodes_m[tri[0]], &n1 = surf.nodes_m[tri[1]], &n2 = surf.nodes_m[tri[2]];
    // The wall's velocity at the contact point, from the barycentric coordinates of the point
    // (of its closest point on the triangle, for the outer bound).
    const Vec3 on_triangle =
        outer ? spatial::closest_point_on_triangle(point, n0, n1, n2).point : point;
    const Vec3 e1 = n1 - n0, e2 = n2 - n0, rq = on_triangle - n0;
    const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2);
    const double r1 = rq.dot(e1), r2 = rq.dot(e2), det = d11 * d22 - d12 * d12;
    const double l1 = (d22 * r1 - d12 * r2) / det, l2 = (d11 * r2 - d12 * r1) / det;
    const Vec3 lambda(1.0 - l1 - l2, l1, l2);
    const Sphere& sph = spheres_[static_cast<std::size_t>(surface)];
    Vec3 v_wall = sph.radius_m > 0.0
                      ? Vec3(sph.velocity_m_s + sph.omega_rad_s.cross(point - sph.centre_m))
                      : Vec3(lambda[0] * surf.velocities_m_s[tri[0]] +
                             lambda[1] * surf.velocities_m_s[tri[1]] +
                             lambda[2] * surf.velocities_m_s[tri[2]]);
    // The bound is a cylinder that moves along itself only (a rotating shell): the triangle's
    // velocity, a spacing or so away, less its radial part (ω × r turned by that angle).
    if (outer) v_wall -= v_wall.dot(n) * n;
    const double vn = (f.velocity_m_s[a] - v_wall).dot(n);
    Vec3 dv = Vec3::Zero();
    if (vn < 0.0) dv = -vn * n;
    f.velocity_m_s[a] += dv;
    guarded_[a] = 1;
    guard_scratch_[a] =
        WallGuardLoad{surface, triangle, lambda, point, v_wall, Vec3(-f.mass_kg[a] * dv / dt_s)};
  });
  guard_.clear();
  for (std::size_t a = 0; a < nf; ++a)
    if (guarded_[a]) guard_.push_back(guard_scratch_[a]);
  wall_corrections_ += static_cast<long long>(guard_.size());
}

}  // namespace millsim::sph
