// Lifter bars from build_drum and their wear against the cross-section drawn by hand: heights,
// side face angles and top widths before and after uniform and one-sided wear, and worn-through
// bars removed.
#include "millsim/geometry/lifter_shape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/geometry/mill_geometry.hpp"
#include "millsim/geometry/worn_surface.hpp"

namespace millsim::geometry {
namespace {

// Round-off allowance for positions of order 1 m after a few dozen operations and a 3 x 3
// symmetric eigen-decomposition, and for angles derived from them.
constexpr double kRoundOff_m = 1e-12;
constexpr double kRoundOff_deg = 1e-9;

constexpr double kRadius_m = 1.0;
constexpr double kHeight_m = 0.1;

DrumSpec drum(LifterProfile profile, double width_m, double face_angle_deg) {
  DrumSpec spec;
  spec.inner_diameter_m = 2.0 * kRadius_m;
  spec.length_m = 1.5;
  spec.end_walls = false;
  spec.max_facet_angle_deg = 5.0;
  spec.lifters = {.count = 4,
                  .profile = profile,
                  .height_m = kHeight_m,
                  .width_m = width_m,
                  .face_angle_deg = face_angle_deg,
                  .first_angle_deg = 15.0};
  return spec;
}

DrumSpec square_bars() {
  return drum(LifterProfile::rectangular, 0.12, 0.0);
}

struct BarFrame {
  double centre_deg;
  Vec3 e_r;  // radial at the centre line
  Vec3 e_t;  // counter-clockwise, towards the leading face
};

BarFrame frame(const LifterSpec& lifters, int bar) {
  const double centre_deg = lifters.first_angle_deg + 360.0 * bar / lifters.count;
  const double c = centre_deg * kRadPerDeg;
  return {std::remainder(centre_deg, 360.0),
          {std::cos(c), std::sin(c), 0.0},
          {-std::sin(c), std::cos(c), 0.0}};
}

// Bar whose centre line is nearest the point's angle.
int bar_of(const LifterSpec& lifters, const Vec3& p) {
  const double pitch_deg = 360.0 / lifters.count;
  const double offset_deg = std::atan2(p.y(), p.x()) * kDegPerRad - lifters.first_angle_deg;
  const int bar = static_cast<int>(std::lround(offset_deg / pitch_deg));
  return ((bar % lifters.count) + lifters.count) % lifters.count;
}

RecedeOptions bar_options(double min_height_m = 0.0) {
  return {
      .kind = WornMeshKind::lifter_bars, .shell_radius_m = kRadius_m, .min_height_m = min_height_m};
}

void expect_profile(const LifterShape& shape, double height_m, double leading_deg,
                    double trailing_deg, double top_width_m) {
  EXPECT_NEAR(shape.height_m, height_m, kRoundOff_m);
  EXPECT_NEAR(shape.leading_face_angle_deg, leading_deg, kRoundOff_deg);
  EXPECT_NEAR(shape.trailing_face_angle_deg, trailing_deg, kRoundOff_deg);
  EXPECT_NEAR(shape.top_width_m, top_width_m, kRoundOff_m);
}

TEST(LifterShape, SquareBarsFromBuildDrum) {
  const DrumSpec spec = square_bars();
  const std::vector<LifterShape> shapes = lifter_shapes(build_drum(spec).lifters, kRadius_m);
  ASSERT_EQ(shapes.size(), 4U);
  for (int k = 0; k < 4; ++k) {
    SCOPED_TRACE("bar " + std::to_string(k));
    EXPECT_EQ(shapes[k].component, static_cast<std::size_t>(k));
    EXPECT_NEAR(shapes[k].centre_angle_deg, frame(spec.lifters, k).centre_deg, kRoundOff_deg);
    expect_profile(shapes[k], kHeight_m, 0.0, 0.0, 0.12);
  }
}

TEST(LifterShape, TrapezoidFromBuildDrumHasItsFaceAngleOnBothSides) {
  const DrumSpec spec = drum(LifterProfile::trapezoidal, 0.2, 20.0);
  const double top_width_m = 0.2 - 2.0 * kHeight_m * std::tan(20.0 * kRadPerDeg);
  for (const LifterShape& shape : lifter_shapes(build_drum(spec).lifters, kRadius_m)) {
    SCOPED_TRACE("bar " + std::to_string(shape.component));
    expect_profile(shape, kHeight_m, 20.0, 20.0, top_width_m);
  }
}

TEST(LifterWear, UniformDepthLowersTheTopByTheDepth) {
  // Every face plane moves in by d: the top to R - h + d along r, the sides to |t| = w/2 - d, the
  // end caps to z = d and L - d; the base (open, behind the shell) stays on the tangent line.
  const DrumSpec spec = square_bars();
  const TriangleMesh lifters = build_drum(spec).lifters;
  const double d = 0.02;
  const WornSurface worn =
      recede(lifters, std::vector<double>(lifters.nodes_m.size(), d), bar_options());
  ASSERT_TRUE(worn.removed.empty());
  EXPECT_EQ(worn.triangles_checked, lifters.triangles.size());
  EXPECT_NEAR(worn.max_node_move_m, d * std::sqrt(3.0), kRoundOff_m);  // top corners
  for (const Vec3& p : worn.mesh.nodes_m) {
    const BarFrame f = frame(spec.lifters, bar_of(spec.lifters, p));
    const double r_m = p.dot(f.e_r);
    EXPECT_TRUE(std::abs(r_m - kRadius_m) < kRoundOff_m ||
                std::abs(r_m - (kRadius_m - kHeight_m + d)) < kRoundOff_m)
        << r_m;
    EXPECT_NEAR(std::abs(p.dot(f.e_t)), 0.06 - d, kRoundOff_m);
    EXPECT_NEAR(std::min(p.z(), spec.length_m - p.z()), d, kRoundOff_m);
  }
  for (const LifterShape& shape : lifter_shapes(worn.mesh, kRadius_m)) {
    SCOPED_TRACE("bar " + std::to_string(shape.component));
    expect_profile(shape, kHeight_m - d, 0.0, 0.0, 0.12 - 2.0 * d);
  }
}

TEST(LifterWear, UniformDepthKeepsTheTrapezoidFaceAngle) {
  // Section (t, v = inward from the shell): the leading face u cos(phi) + v sin(phi) = (w/2)
  // cos(phi) moves in by d, the top v = h down by d; they meet at u = w/2 - (d + (h - d) sin(phi))
  // / cos(phi).
  const double phi = 20.0 * kRadPerDeg;
  const double d = 0.02;
  const TriangleMesh lifters = build_drum(drum(LifterProfile::trapezoidal, 0.2, 20.0)).lifters;
  const WornSurface worn =
      recede(lifters, std::vector<double>(lifters.nodes_m.size(), d), bar_options());
  const double top_width_m = 2.0 * (0.1 - (d + (kHeight_m - d) * std::sin(phi)) / std::cos(phi));
  for (const LifterShape& shape : lifter_shapes(worn.mesh, kRadius_m)) {
    SCOPED_TRACE("bar " + std::to_string(shape.component));
    expect_profile(shape, kHeight_m - d, 20.0, 20.0, top_width_m);
  }
}

TEST(LifterWear, LeadingEdgeWornMoreTiltsTheLeadingFace) {
  // Depth s at the leading top corners only, 0 elsewhere (the depth grows linearly with height on
  // the leading face). Those corners move by s down and s in, to (w/2 - s, h - s): the leading face
  // leans back by atan(s / (h - s)); the trailing corner keeps the height h and the top spans t
  // from -w/2 to w/2 - s.
  const DrumSpec spec = square_bars();
  const TriangleMesh lifters = build_drum(spec).lifters;
  const double s = 0.03;
  std::vector<double> depths(lifters.nodes_m.size(), 0.0);
  for (std::size_t n = 0; n < depths.size(); ++n) {
    const Vec3& p = lifters.nodes_m[n];
    const BarFrame f = frame(spec.lifters, bar_of(spec.lifters, p));
    if (p.dot(f.e_t) > 0.0 && p.dot(f.e_r) < kRadius_m - 0.5 * kHeight_m) depths[n] = s;
  }
  const WornSurface worn = recede(lifters, depths, bar_options());
  ASSERT_TRUE(worn.removed.empty());
  const double tilt_deg = std::atan2(s, kHeight_m - s) * kDegPerRad;
  for (const LifterShape& shape : lifter_shapes(worn.mesh, kRadius_m)) {
    SCOPED_TRACE("bar " + std::to_string(shape.component));
    EXPECT_NEAR(shape.centre_angle_deg,
                frame(spec.lifters, static_cast<int>(shape.component)).centre_deg, kRoundOff_deg);
    expect_profile(shape, kHeight_m, tilt_deg, 0.0, 0.12 - s);
  }
}

TEST(LifterWear, DepthBeyondTheHeightRemovesTheBar) {
  const DrumSpec spec = square_bars();
  const TriangleMesh lifters = build_drum(spec).lifters;
  std::vector<double> depths(lifters.nodes_m.size(), 0.0);
  for (std::size_t n = 0; n < depths.size(); ++n) {
    if (bar_of(spec.lifters, lifters.nodes_m[n]) == 2) depths[n] = 1.2 * kHeight_m;
  }
  const WornSurface worn = recede(lifters, depths, bar_options());
  ASSERT_EQ(worn.removed.size(), 1U);
  EXPECT_EQ(worn.removed[0].component, 2U);
  EXPECT_NE(worn.removed[0].reason.find("triangle"), std::string::npos) << worn.removed[0].reason;
  EXPECT_EQ(worn.mesh.triangles.size(), 3U * 10U);
  EXPECT_EQ(worn.mesh.nodes_m.size(), 3U * 8U);
  ASSERT_EQ(worn.source_node.size(), worn.mesh.nodes_m.size());
  for (std::size_t n = 0; n < worn.source_node.size(); ++n) {
    EXPECT_EQ(worn.mesh.nodes_m[n], lifters.nodes_m[worn.source_node[n]]);  // the others unmoved
    EXPECT_NE(bar_of(spec.lifters, worn.mesh.nodes_m[n]), 2);
  }
}

TEST(LifterWear, BarBelowTheMinimumHeightIsRemoved) {
  // Wide bars, so that a depth close to the height leaves the top face and the sides standing.
  const TriangleMesh lifters = build_drum(drum(LifterProfile::rectangular, 0.3, 0.0)).lifters;
  const auto uniform = [&](double d) { return std::vector<double>(lifters.nodes_m.size(), d); };
  EXPECT_TRUE(recede(lifters, uniform(0.08), bar_options(0.01)).removed.empty());  // 20 mm left
  const WornSurface worn = recede(lifters, uniform(0.095), bar_options(0.01));     // 5 mm left
  ASSERT_EQ(worn.removed.size(), 4U);
  EXPECT_NE(worn.removed[3].reason.find("min_height_m"), std::string::npos)
      << worn.removed[3].reason;
  EXPECT_TRUE(worn.mesh.triangles.empty());
  EXPECT_TRUE(worn.mesh.nodes_m.empty());
}

TEST(LifterShapeInput, NamesTheParameter) {
  const TriangleMesh lifters = build_drum(square_bars()).lifters;
  const auto key_of = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const InputError& e) {
      return e.key();
    }
    return "nothing thrown";
  };
  EXPECT_EQ(key_of([&] { lifter_shape(lifters, kRadius_m); }), "bar");  // four bars
  EXPECT_EQ(key_of([&] { lifter_shape(TriangleMesh{}, kRadius_m); }), "bar");
  EXPECT_EQ(key_of([&] { lifter_shapes(lifters, 0.0); }), "shell_radius_m");
}

}  // namespace
}  // namespace millsim::geometry
