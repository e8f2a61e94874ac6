// Parametric ball-mill drum: a faceted cylindrical shell, lifter bars and end walls as triangle
// meshes, plus the critical speed of the drum.
#pragma once

#include "millsim/geometry/surface.hpp"

namespace millsim::geometry {

// Frame: the mill axis is +z, the drum spans z in [0, length_m], the origin is on the axis, gravity
// is -y and the drum turns about +z. Every triangle's (b - a) x (c - a) points into the mill
// interior (towards the balls).

enum class LifterProfile { rectangular, trapezoidal };

// Identical lifter bars spaced evenly round the shell, each over the full drum length.
// Cross-section: a flat base of width_m tangent to the shell circle at the lifter's centre line
// (its corners are bedded ~width^2 / (8 R) into the shell, so no gap opens between bar and shell),
// two side faces and a flat top face at distance R - height_m from the axis.
struct LifterSpec {
  int count = 0;  // 0: no lifters
  LifterProfile profile = LifterProfile::rectangular;
  double height_m = 0.0;        // from the shell to the top face
  double width_m = 0.0;         // at the base, on the shell
  double face_angle_deg = 0.0;  // trapezoidal only: side face from the radial direction, 0 = square
  double first_angle_deg = 0.0;  // centre of lifter 0, from +x about +z
  // > 0: the bars' faces in triangles at most this wide across the section and ten times as long
  // along the drum (a wear profile needs them); 0: each face one quad.
  double facet_size_m = 0.0;
};

struct DrumSpec {
  double inner_diameter_m = 0.0;  // inside the liner, i.e. where the balls touch
  double length_m = 0.0;
  bool end_walls = true;
  // A periodic slice along the axis: no end walls, and the lifter bars open at z = 0 and z = L
  // (a ball across the seam meets the bar's faces, not a cap).
  bool periodic = false;
  double max_facet_angle_deg = 1.0;  // largest angle subtended by one shell facet
  LifterSpec lifters;
};

struct MillMeshes {
  TriangleMesh shell;    // faceted cylinder, radius inner_diameter_m / 2 at its nodes
  TriangleMesh lifters;  // all lifter bars (each one welded, the bars not joined to each other)
  TriangleMesh
      end_walls;  // discs at z = 0 and z = length_m; empty when DrumSpec::end_walls is false
};

// Builds the drum meshes. Throws millsim::InputError (a millsim::Error) naming the DrumSpec field
// when the spec is impossible: non-positive sizes, facets too coarse or too fine, lifters taller
// than the radius, overlapping one another, with a top width <= 0, or with a top face wider than
// the chord of the shell at the lifter's height (corners outside the drum).
MillMeshes build_drum(const DrumSpec& spec);

// Width of the lifter's top face: width_m - 2 height_m tan(face_angle) for a trapezoid, width_m
// for a rectangle (face_angle_deg is ignored).
double lifter_top_width_m(const LifterSpec& lifter);

// Number of shell facets round the circumference: the fewest with a facet angle <=
// max_facet_angle_deg.
int shell_facet_count(double max_facet_angle_deg);

// Critical speed: the drum speed at which a ball of diameter ball_diameter_m at the wall just
// centrifuges, omega_c^2 (D - d) / 2 = g, i.e. n_c = 60 / (2 pi) sqrt(2 g / (D - d)) rpm
// (~42.3 / sqrt(D - d) with D, d in metres; Wills & Napier-Munn 2006, "Mineral Processing
// Technology", ch. 7). Throws millsim::InputError unless 0 <= d < D.
double critical_speed_rpm(double mill_diameter_m, double ball_diameter_m);

}  // namespace millsim::geometry
