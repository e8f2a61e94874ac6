// Profiles of lifter bars: centre line from the footprint, height, side faces and top face.
#include "millsim/geometry/lifter_shape.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <utility>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/geometry/mesh_ops.hpp"
#include "millsim/geometry/worn_surface.hpp"

namespace millsim::geometry {

namespace {

// A triangle is a side face of a lifter when its normal is within 60 degrees of +-t, a top face
// when within 60 degrees of -r: cos 60 = 1/2.
constexpr double kFaceFraction = 0.5;
// Footprint of a bar: its nodes within this fraction of its radial extent of the shell, or behind.
constexpr double kFootprintFraction = 1e-3;

void check_shell_radius(double shell_radius_m) {
  if (!std::isfinite(shell_radius_m) || shell_radius_m <= 0.0) {
    throw InputError("shell_radius_m", fmt::format("{}", shell_radius_m), "a finite radius > 0");
  }
}

// Angle of the middle of the angular span of a bar's footprint (all its nodes if none lies at the
// shell), measured from the direction of its node centroid so the span never wraps round.
double centre_angle_rad(const TriangleMesh& bar, double shell_radius_m) {
  Vec3 sum = Vec3::Zero();
  double min_radius_m = std::numeric_limits<double>::infinity();
  for (const Vec3& p : bar.nodes_m) {
    sum += p;
    min_radius_m = std::min(min_radius_m, std::hypot(p.x(), p.y()));
  }
  const double reference_rad = std::atan2(sum.y(), sum.x());
  const double tolerance_m = kFootprintFraction * std::max(shell_radius_m - min_radius_m, 0.0);
  const auto span = [&](bool footprint_only) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const Vec3& p : bar.nodes_m) {
      if (footprint_only && std::hypot(p.x(), p.y()) < shell_radius_m - tolerance_m) continue;
      const double offset = std::remainder(std::atan2(p.y(), p.x()) - reference_rad, 2.0 * kPi);
      lo = std::min(lo, offset);
      hi = std::max(hi, offset);
    }
    return std::pair{lo, hi};
  };
  auto [lo, hi] = span(true);
  if (lo > hi) std::tie(lo, hi) = span(false);
  return std::remainder(reference_rad + 0.5 * (lo + hi), 2.0 * kPi);
}

// Face angle from the radial direction of a side face's summed area vector, signed as LifterShape.
double face_angle_deg(const Vec3& area, const Vec3& e_r, const Vec3& e_t) {
  if (area.squaredNorm() == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return std::atan2(-area.dot(e_r), std::abs(area.dot(e_t))) * kDegPerRad;
}

// lifter_shape without the checks of its input.
LifterShape shape_of(const TriangleMesh& bar, double shell_radius_m) {
  LifterShape shape;
  const double centre_rad = centre_angle_rad(bar, shell_radius_m);
  shape.centre_angle_deg = centre_rad * kDegPerRad;
  const Vec3 e_r(std::cos(centre_rad), std::sin(centre_rad), 0.0);
  const Vec3 e_t = Vec3::UnitZ().cross(e_r);
  double inner_m = std::numeric_limits<double>::infinity();
  for (const Vec3& p : bar.nodes_m) inner_m = std::min(inner_m, p.dot(e_r));
  shape.height_m = shell_radius_m - inner_m;

  Vec3 leading = Vec3::Zero();
  Vec3 trailing = Vec3::Zero();
  double top_lo_m = std::numeric_limits<double>::infinity();
  double top_hi_m = -top_lo_m;
  for (const Triangle& t : bar.triangles) {
    const Vec3 area = area_vector_m2(bar, t);
    const double threshold = kFaceFraction * area.norm();
    if (area.dot(e_t) > threshold) {
      leading += area;
    } else if (area.dot(e_t) < -threshold) {
      trailing += area;
    } else if (-area.dot(e_r) > threshold) {
      for (const Index node : t) {
        top_lo_m = std::min(top_lo_m, bar.nodes_m[node].dot(e_t));
        top_hi_m = std::max(top_hi_m, bar.nodes_m[node].dot(e_t));
      }
    }
  }
  shape.leading_face_angle_deg = face_angle_deg(leading, e_r, e_t);
  shape.trailing_face_angle_deg = face_angle_deg(trailing, e_r, e_t);
  shape.top_width_m = top_hi_m > top_lo_m ? top_hi_m - top_lo_m : 0.0;
  return shape;
}

}  // namespace

LifterShape lifter_shape(const TriangleMesh& bar, double shell_radius_m) {
  check_shell_radius(shell_radius_m);
  const std::vector<std::vector<Index>> components = triangle_components(bar);
  if (components.size() != 1) {
    throw InputError(
        "bar", fmt::format("mesh '{}' of {} connected components", bar.name, components.size()),
        "one lifter bar (use lifter_shapes for a mesh of several)");
  }
  return shape_of(submesh(bar, components[0]), shell_radius_m);
}

std::vector<LifterShape> lifter_shapes(const TriangleMesh& lifters, double shell_radius_m) {
  check_shell_radius(shell_radius_m);
  std::vector<LifterShape> shapes;
  const std::vector<std::vector<Index>> components = triangle_components(lifters);
  for (std::size_t c = 0; c < components.size(); ++c) {
    shapes.push_back(shape_of(submesh(lifters, components[c]), shell_radius_m));
    shapes.back().component = c;
  }
  return shapes;
}

}  // namespace millsim::geometry
