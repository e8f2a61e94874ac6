// Profile of a lifter bar as it wears: height, side face angles and top width of each connected
// component of a lifter mesh, in the frame of the bar's centre line.
#pragma once

#include <cstddef>
#include <vector>

#include "millsim/geometry/surface.hpp"

namespace millsim::geometry {

// Cross-section of one lifter bar, in the frame of its centre line: r along the radial direction
// at the centre angle, t = z x r (counter-clockwise, the way the mill turns: the leading side).
struct LifterShape {
  std::size_t component = 0;      // index in triangle_components (0 for lifter_shape)
  double centre_angle_deg = 0.0;  // from +x about +z, in [-180, 180]
  double height_m = 0.0;          // R minus the smallest distance of a node along r
  // Side faces from the radial direction, as LifterSpec::face_angle_deg: 0 for a square bar,
  // positive when the face leans back towards the centre line (a trapezoid), negative when it is
  // undercut. NaN when the bar has no such face.
  double leading_face_angle_deg = 0.0;
  double trailing_face_angle_deg = 0.0;
  double top_width_m = 0.0;  // extent along t of the top face (0 when it has none)
};

// Profile of a bar made of one connected component. The centre angle is the middle of the angular
// span of the bar's footprint (its nodes at or behind the shell), which wear of the exposed faces
// does not move. A side triangle has |n . t| > |n| / 2 (leading for n . t > 0); the face angle is
// atan2(nbar . (-r), |nbar . t|) of the face's area-weighted mean normal nbar. The top face is
// the other triangles with n . (-r) > |n| / 2. Throws millsim::InputError for a shell radius that
// is not > 0, or a mesh that is empty or of several components.
LifterShape lifter_shape(const TriangleMesh& bar, double shell_radius_m);

// lifter_shape of each component of a mesh of bars, in component order.
std::vector<LifterShape> lifter_shapes(const TriangleMesh& lifters, double shell_radius_m);

}  // namespace millsim::geometry
