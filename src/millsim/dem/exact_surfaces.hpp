// Mill surfaces the balls meet exactly rather than through facets, in the walls' body frame (mill
// axis +z): the inside of the cylindrical shell, r = R, and a flat end wall, n·x = d, bounded by
// the shell's radius. The surface keeps its triangles for output and for the pulp; the ball
// contacts come from the shape, O(1) per ball, with the contact law, history and torque
// bookkeeping of the triangle contacts (a face contact of the same surface index).
#pragma once

#include <cmath>
#include <cstdint>

#include "millsim/core/types.hpp"
#include "millsim/dem/wall_contact.hpp"

namespace millsim::dem {

enum class ExactShape : std::uint8_t { cylinder_inside, plane };

// Relative margin of the quick rejection of centres far inside the shell.
inline constexpr double kClearlyInside = 1e-9;

struct ExactSurface {
  Index surface = -1;  // its index among the walls
  ExactShape shape = ExactShape::plane;
  double radius_m = 0.0;                // cylinder: R; plane: the disc's radius about the axis
  double z_min_m = 0.0, z_max_m = 0.0;  // cylinder: its extent along the axis
  Vec3 normal = Vec3::UnitZ();          // plane: unit normal, towards the balls
  double offset_m = 0.0;                // plane: n·x of its points
};

// The contact of a sphere (centre x, radius r) with an exact surface; false when they do not
// touch, or when the centre lies behind the surface (outside the shell, behind an end wall).
inline bool sphere_exact_candidate(const ExactSurface& s, const Vec3& x, double radius,
                                   WallCandidate& out) {
  out.triangle = -1;
  out.node_a = out.node_b = -1;
  out.feature = spatial::Feature::face;
  out.surface = s.surface;
  if (s.shape == ExactShape::cylinder_inside) {
    if (x.z() < s.z_min_m || x.z() > s.z_max_m) return false;
    // Most centres lie well inside R − r: no square root for them (the margin keeps the test
    // below from deciding differently by round-off).
    const double rho2 = x.x() * x.x() + x.y() * x.y();
    const double inner = s.radius_m - radius;
    if (inner > 0.0 && rho2 < (1.0 - kClearlyInside) * inner * inner) return false;
    const double rho = std::sqrt(rho2);
    const double gap = s.radius_m - rho;  // centre to the shell, along the radius
    if (gap >= radius || gap <= 0.0) return false;
    const Vec3 inward(-x.x() / rho, -x.y() / rho, 0.0);
    out.normal = inward;
    out.point = Vec3(x.x() - gap * inward.x(), x.y() - gap * inward.y(), x.z());
    out.overlap_m = radius - gap;
    return true;
  }
  const double d = s.normal.dot(x) - s.offset_m;
  if (d >= radius || d <= 0.0) return false;
  out.point = x - d * s.normal;
  if (out.point.x() * out.point.x() + out.point.y() * out.point.y() > s.radius_m * s.radius_m)
    return false;
  out.normal = s.normal;
  out.overlap_m = radius - d;
  return true;
}

}  // namespace millsim::dem
