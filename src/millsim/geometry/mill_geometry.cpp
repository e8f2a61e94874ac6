// Meshing of the parametric drum: shell facets, lifter prisms and ring-triangulated end walls.
#include "millsim/geometry/mill_geometry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"

namespace millsim::geometry {

namespace {

// Facet angles outside this range give a shell coarser than a hexagon or finer than 36 000
// facets, neither of which is a mill.
constexpr double kMinFacetAngle_deg = 0.01;
constexpr double kMaxFacetAngle_deg = 60.0;
// 360 / angle is rounded up, but not when it is an integer spoiled by round-off (360 / 1.2).
constexpr double kFacetCountRoundOff = 1e-9;

// End walls are triangulated in concentric rings of evenly spaced nodes. The rim ring matches the
// shell; inwards the node spacing grows by kRingGrading per ring up to R / kEndWallRingsAcross
// (never below the rim spacing), and each ring sits one spacing inside the previous one, so the
// triangles stay close to equilateral while a finely faceted rim does not fill the disc with
// millions of them. The innermost ring is fanned to the centre.
constexpr double kRingGrading = 1.5;
constexpr double kEndWallRingsAcross = 16.0;
constexpr int kMinRingNodes = 6;

std::string str(double value) {
  return fmt::format("{}", value);
}

// Appends nodes and triangles to a mesh, orienting each triangle so that its normal has a
// positive component along a hint direction (the side the balls are on).
class MeshBuilder {
 public:
  explicit MeshBuilder(TriangleMesh& mesh) : mesh_(mesh) {}

  Index add_node(const Vec3& p_m) {
    mesh_.nodes_m.push_back(p_m);
    return static_cast<Index>(mesh_.nodes_m.size() - 1);
  }

  void add_triangle(Index a, Index b, Index c, const Vec3& towards_balls) {
    const Vec3& pa = mesh_.nodes_m[a];
    const Vec3 normal = (mesh_.nodes_m[b] - pa).cross(mesh_.nodes_m[c] - pa);
    if (normal.dot(towards_balls) >= 0.0) {
      mesh_.triangles.push_back({a, b, c});
    } else {
      mesh_.triangles.push_back({a, c, b});
    }
  }

  // a, b, c, d in order round a planar quad.
  void add_quad(Index a, Index b, Index c, Index d, const Vec3& towards_balls) {
    add_triangle(a, b, c, towards_balls);
    add_triangle(a, c, d, towards_balls);
  }

 private:
  TriangleMesh& mesh_;
};

Vec3 radial(double angle_rad) {
  return {std::cos(angle_rad), std::sin(angle_rad), 0.0};
}

void check_drum(const DrumSpec& spec) {
  if (!std::isfinite(spec.inner_diameter_m) || spec.inner_diameter_m <= 0.0) {
    throw InputError("inner_diameter_m", str(spec.inner_diameter_m), "a finite diameter > 0");
  }
  if (!std::isfinite(spec.length_m) || spec.length_m <= 0.0) {
    throw InputError("length_m", str(spec.length_m), "a finite length > 0");
  }
}

void check_lifters(const LifterSpec& lifter, double radius_m) {
  if (lifter.count < 0) {
    throw InputError("lifters.count", std::to_string(lifter.count), "0 (no lifters) or more");
  }
  if (lifter.count == 0) return;
  if (!std::isfinite(lifter.height_m) || lifter.height_m <= 0.0 || lifter.height_m >= radius_m) {
    throw InputError("lifters.height_m", str(lifter.height_m),
                     fmt::format("> 0 and less than the drum radius {} m", radius_m));
  }
  if (!std::isfinite(lifter.width_m) || lifter.width_m <= 0.0) {
    throw InputError("lifters.width_m", str(lifter.width_m), "a finite width > 0");
  }
  if (!std::isfinite(lifter.first_angle_deg)) {
    throw InputError("lifters.first_angle_deg", str(lifter.first_angle_deg), "a finite angle");
  }
  if (lifter.profile == LifterProfile::trapezoidal) {
    if (!std::isfinite(lifter.face_angle_deg) || lifter.face_angle_deg < 0.0 ||
        lifter.face_angle_deg >= 90.0) {
      throw InputError("lifters.face_angle_deg", str(lifter.face_angle_deg),
                       "an angle in [0, 90) degrees from the radial direction");
    }
    const double top_m = lifter_top_width_m(lifter);
    if (top_m <= 0.0) {
      throw InputError(
          "lifters.face_angle_deg", str(lifter.face_angle_deg),
          fmt::format("a smaller angle: the side faces of a lifter {} m wide and {} m high meet "
                      "below the top (top width {} m); the largest angle is {} degrees",
                      lifter.width_m, lifter.height_m, top_m,
                      std::atan(0.5 * lifter.width_m / lifter.height_m) * kDegPerRad));
    }
  }
  // The top face must lie inside the shell: corners beyond the chord of the shell circle at the
  // lifter's height would stand outside the drum, and the bar would be a flat cut of the shell.
  const double top_half_m = 0.5 * lifter_top_width_m(lifter);
  const double chord_half_m =
      std::sqrt(radius_m * radius_m - (radius_m - lifter.height_m) * (radius_m - lifter.height_m));
  if (top_half_m >= chord_half_m) {
    throw InputError(
        "lifters.width_m", str(lifter.width_m),
        fmt::format("a lifter whose top face lies inside the shell: the top is {:.4g} m wide, but "
                    "the chord of the {:.4g} m radius shell at the lifter height {:.4g} m is only "
                    "{:.4g} m",
                    2.0 * top_half_m, radius_m, lifter.height_m, 2.0 * chord_half_m));
  }
  // Angular half-span of a bar seen from the axis: the widest of its base corners (on the tangent
  // line at distance R) and its top corners (at distance R - h). Along a straight side face the
  // angle is monotonic, so the corners bound it.
  const double half_span_rad =
      std::max(std::atan2(0.5 * lifter.width_m, radius_m),
               std::atan2(0.5 * lifter_top_width_m(lifter), radius_m - lifter.height_m));
  const double pitch_rad = 2.0 * kPi / lifter.count;
  if (2.0 * half_span_rad >= pitch_rad) {
    throw InputError(
        "lifters.count", std::to_string(lifter.count),
        fmt::format("fewer lifters, or narrower or lower ones: each bar spans {:.3g} degrees of "
                    "the {} m radius drum but the bars are only {:.3g} degrees apart, so they "
                    "overlap",
                    2.0 * half_span_rad * kDegPerRad, radius_m, pitch_rad * kDegPerRad));
  }
}

void build_shell(TriangleMesh& shell, double radius_m, double length_m, int facet_count) {
  shell.name = "shell";
  MeshBuilder builder(shell);
  const double pitch_rad = 2.0 * kPi / facet_count;
  for (const double z_m : {0.0, length_m}) {
    for (int k = 0; k < facet_count; ++k) {
      const Vec3 rim = radius_m * radial(k * pitch_rad);
      builder.add_node({rim.x(), rim.y(), z_m});
    }
  }
  const Index n = facet_count;
  for (Index k = 0; k < n; ++k) {
    const Index next = (k + 1) % n;
    const Vec3 towards_axis = -radial((k + 0.5) * pitch_rad);
    builder.add_quad(k, next, n + next, n + k, towards_axis);
  }
}

// Triangulates the annulus between two closed rings of nodes, both starting at angle 0 and evenly
// spaced, by walking round them together and always advancing the ring whose next node comes
// first (a greedy contour stitch like Christiansen & Sederberg 1978, advancing by angle instead of
// by diagonal length). The rings are convex, nested and finely spaced, so no triangle folds over
// (the unit tests check the orientation of every one).
void zip_rings(MeshBuilder& builder, const std::vector<Index>& outer,
               const std::vector<Index>& inner, const Vec3& towards_balls) {
  const auto n_outer = static_cast<long long>(outer.size());
  const auto n_inner = static_cast<long long>(inner.size());
  long long i = 0;
  long long j = 0;
  while (i < n_outer || j < n_inner) {
    // Next outer angle (i + 1) / n_outer against next inner angle (j + 1) / n_inner, exactly.
    const bool advance_outer =
        j == n_inner || (i < n_outer && (i + 1) * n_inner <= (j + 1) * n_outer);
    if (advance_outer) {
      builder.add_triangle(outer[i % n_outer], outer[(i + 1) % n_outer], inner[j % n_inner],
                           towards_balls);
      ++i;
    } else {
      builder.add_triangle(outer[i % n_outer], inner[(j + 1) % n_inner], inner[j % n_inner],
                           towards_balls);
      ++j;
    }
  }
}

void build_end_wall(MeshBuilder& builder, double radius_m, double z_m, int facet_count,
                    const Vec3& towards_balls) {
  const auto add_ring = [&](double ring_radius_m, int node_count) {
    std::vector<Index> ring;
    ring.reserve(static_cast<std::size_t>(node_count));
    for (int k = 0; k < node_count; ++k) {
      const Vec3 p = ring_radius_m * radial(2.0 * kPi * k / node_count);
      ring.push_back(builder.add_node({p.x(), p.y(), z_m}));
    }
    return ring;
  };
  const double rim_spacing_m = 2.0 * kPi * radius_m / facet_count;
  const double max_spacing_m = std::max(rim_spacing_m, radius_m / kEndWallRingsAcross);
  std::vector<Index> outer = add_ring(radius_m, facet_count);
  double ring_radius_m = radius_m;
  double spacing_m = rim_spacing_m;
  for (;;) {
    spacing_m = std::min(spacing_m * kRingGrading, max_spacing_m);
    ring_radius_m -= spacing_m;
    // Within one spacing of the centre: fan the ring we have to the centre instead.
    if (ring_radius_m < spacing_m) break;
    const int node_count =
        std::clamp(static_cast<int>(std::lround(2.0 * kPi * ring_radius_m / spacing_m)),
                   kMinRingNodes, static_cast<int>(outer.size()));
    std::vector<Index> inner = add_ring(ring_radius_m, node_count);
    zip_rings(builder, outer, inner, towards_balls);
    outer = std::move(inner);
  }
  const Index centre = builder.add_node({0.0, 0.0, z_m});
  const std::size_t n = outer.size();
  for (std::size_t k = 0; k < n; ++k) {
    builder.add_triangle(outer[k], outer[(k + 1) % n], centre, towards_balls);
  }
}

// One lifter bar with its exposed faces divided into triangles no wider than facet_m across the
// section and ten times that along the drum: section corners c (tangential offset u, distance v
// in from the shell, round the section from base left to base right), end caps fanned from the
// section's centroid (none on a periodic slice).
void build_fine_bar(MeshBuilder& builder, const LifterSpec& lifter, double radius_m, bool caps,
                    double length_m, const Vec3& e_r, const Vec3& e_t, const double (&u)[4],
                    const double (&v)[4]) {
  const Vec3 e_z = Vec3::UnitZ();
  const auto divisions = [](double length, double size) {
    return std::max(1, static_cast<int>(std::ceil(length / size - 1e-9)));
  };
  // The section's points, corners included, and the outward normal of the face each one starts.
  std::vector<std::pair<double, double>> section;
  std::vector<Vec3> face_normal;
  const Vec3 face_out[3] = {-e_t, -e_r, e_t};  // trailing side, top, leading side
  for (int f = 0; f < 3; ++f) {
    const int n = divisions(std::hypot(u[f + 1] - u[f], v[f + 1] - v[f]), lifter.facet_size_m);
    for (int k = 0; k < n; ++k) {
      const double s = static_cast<double>(k) / n;
      section.emplace_back(u[f] + s * (u[f + 1] - u[f]), v[f] + s * (v[f + 1] - v[f]));
      face_normal.push_back(face_out[f]);
    }
  }
  section.emplace_back(u[3], v[3]);
  const int nz = divisions(length_m, 10.0 * lifter.facet_size_m);
  const auto point = [&](std::size_t i, double z_m) {
    return (radius_m - section[i].second) * e_r + section[i].first * e_t + z_m * e_z;
  };
  std::vector<std::vector<Index>> station(static_cast<std::size_t>(nz + 1));
  for (int j = 0; j <= nz; ++j)
    for (std::size_t i = 0; i < section.size(); ++i)
      station[j].push_back(builder.add_node(point(i, length_m * j / nz)));
  for (int j = 0; j < nz; ++j)
    for (std::size_t i = 0; i + 1 < section.size(); ++i)
      builder.add_quad(station[j][i], station[j][i + 1], station[j + 1][i + 1], station[j + 1][i],
                       face_normal[i]);
  // Caps: the section fanned from its centroid at z = 0 and z = L (the base edge closes it).
  double cu = 0.0, cv = 0.0;
  for (int c = 0; c < 4; ++c) {
    cu += 0.25 * u[c];
    cv += 0.25 * v[c];
  }
  for (int j : {0, nz}) {
    if (!caps) break;
    const double z_m = length_m * j / nz;
    const Index centre = builder.add_node((radius_m - cv) * e_r + cu * e_t + z_m * e_z);
    const std::size_t n = section.size();
    for (std::size_t i = 0; i < n; ++i)
      builder.add_triangle(centre, station[j][i], station[j][(i + 1) % n], j == 0 ? -e_z : e_z);
  }
}

void build_lifters(TriangleMesh& lifters, const LifterSpec& lifter, double radius_m,
                   double length_m, bool caps) {
  lifters.name = "lifters";
  if (lifter.count == 0) return;
  MeshBuilder builder(lifters);
  const double half_base_m = 0.5 * lifter.width_m;
  const double half_top_m = 0.5 * lifter_top_width_m(lifter);
  const Vec3 e_z = Vec3::UnitZ();
  for (int bar = 0; bar < lifter.count; ++bar) {
    const double centre_rad = lifter.first_angle_deg * kRadPerDeg + 2.0 * kPi * bar / lifter.count;
    const Vec3 e_r = radial(centre_rad);
    const Vec3 e_t = e_z.cross(e_r);  // direction of increasing angle
    // Cross-section corners (tangential offset u, distance v in from the shell), in order round
    // the section: base left, top left, top right, base right.
    const double u[4] = {-half_base_m, -half_top_m, half_top_m, half_base_m};
    const double v[4] = {0.0, lifter.height_m, lifter.height_m, 0.0};
    if (lifter.facet_size_m > 0.0) {
      build_fine_bar(builder, lifter, radius_m, caps, length_m, e_r, e_t, u, v);
      continue;
    }
    Index node[2][4];
    for (int end = 0; end < 2; ++end) {
      const double z_m = end == 0 ? 0.0 : length_m;
      for (int c = 0; c < 4; ++c) {
        node[end][c] = builder.add_node((radius_m - v[c]) * e_r + u[c] * e_t + z_m * e_z);
      }
    }
    // Faces point away from the bar. The base (on the tangent line, behind the shell) is left
    // open: no ball can reach it.
    builder.add_quad(node[0][0], node[0][1], node[1][1], node[1][0], -e_t);  // trailing side
    builder.add_quad(node[0][1], node[0][2], node[1][2], node[1][1], -e_r);  // top, facing the axis
    builder.add_quad(node[0][2], node[0][3], node[1][3], node[1][2], e_t);   // leading side
    if (!caps) continue;
    builder.add_quad(node[0][0], node[0][1], node[0][2], node[0][3], -e_z);  // cap at z = 0
    builder.add_quad(node[1][0], node[1][1], node[1][2], node[1][3], e_z);   // cap at z = L
  }
}

}  // namespace

double lifter_top_width_m(const LifterSpec& lifter) {
  if (lifter.profile == LifterProfile::rectangular) return lifter.width_m;
  return lifter.width_m - 2.0 * lifter.height_m * std::tan(lifter.face_angle_deg * kRadPerDeg);
}

int shell_facet_count(double max_facet_angle_deg) {
  if (!std::isfinite(max_facet_angle_deg) || max_facet_angle_deg < kMinFacetAngle_deg ||
      max_facet_angle_deg > kMaxFacetAngle_deg) {
    throw InputError(
        "max_facet_angle_deg", str(max_facet_angle_deg),
        fmt::format("an angle in [{}, {}] degrees", kMinFacetAngle_deg, kMaxFacetAngle_deg));
  }
  return static_cast<int>(std::ceil(360.0 / max_facet_angle_deg - kFacetCountRoundOff));
}

MillMeshes build_drum(const DrumSpec& spec) {
  check_drum(spec);
  const int facet_count = shell_facet_count(spec.max_facet_angle_deg);
  const double radius_m = 0.5 * spec.inner_diameter_m;
  check_lifters(spec.lifters, radius_m);

  MillMeshes meshes;
  build_shell(meshes.shell, radius_m, spec.length_m, facet_count);
  build_lifters(meshes.lifters, spec.lifters, radius_m, spec.length_m, !spec.periodic);
  meshes.end_walls.name = "end_walls";
  if (spec.end_walls && !spec.periodic) {
    MeshBuilder builder(meshes.end_walls);
    build_end_wall(builder, radius_m, 0.0, facet_count, Vec3::UnitZ());
    build_end_wall(builder, radius_m, spec.length_m, facet_count, -Vec3::UnitZ());
  }
  return meshes;
}

double critical_speed_rpm(double mill_diameter_m, double ball_diameter_m) {
  if (!std::isfinite(mill_diameter_m) || mill_diameter_m <= 0.0) {
    throw InputError("mill_diameter_m", str(mill_diameter_m), "a finite diameter > 0");
  }
  if (!std::isfinite(ball_diameter_m) || ball_diameter_m < 0.0 ||
      ball_diameter_m >= mill_diameter_m) {
    throw InputError("ball_diameter_m", str(ball_diameter_m),
                     fmt::format(">= 0 and smaller than the mill diameter {} m", mill_diameter_m));
  }
  // Centripetal acceleration of the ball centre, omega^2 (D - d) / 2, equal to g at the top.
  const double omega_rad_s =
      std::sqrt(2.0 * kStandardGravity_m_s2 / (mill_diameter_m - ball_diameter_m));
  return omega_rad_s * kSecondsPerMinute / (2.0 * kPi);
}

}  // namespace millsim::geometry
