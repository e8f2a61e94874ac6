// Drum meshing against geometry facts: facet distances, polygon areas and perimeters, lifter
// cross-sections by the divergence theorem, orientation, welding and watertightness.
#include "millsim/geometry/mill_geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "mesh_checks.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/geometry/mesh_ops.hpp"

namespace millsim::geometry {
namespace {

using testing::enclosed_volume_m3;
using testing::expect_error;
using testing::summarise_edges;

constexpr double kTight = 1e-12;  // relative round-off allowance for sums of a few 1e3 terms

DrumSpec lab_mill() {
  DrumSpec spec;
  spec.inner_diameter_m = 0.3;
  spec.length_m = 0.2;
  spec.end_walls = true;
  spec.max_facet_angle_deg = 1.0;
  spec.lifters = {.count = 8,
                  .profile = LifterProfile::rectangular,
                  .height_m = 0.02,
                  .width_m = 0.025,
                  .face_angle_deg = 0.0,
                  .first_angle_deg = 0.0};
  return spec;
}

Vec3 centroid(const TriangleMesh& mesh, const Triangle& t) {
  return (mesh.nodes_m[t[0]] + mesh.nodes_m[t[1]] + mesh.nodes_m[t[2]]) / 3.0;
}

Vec3 unit_normal(const TriangleMesh& mesh, const Triangle& t) {
  return area_vector_m2(mesh, t).normalized();
}

double regular_polygon_area_m2(int sides, double circumradius_m) {
  return 0.5 * sides * circumradius_m * circumradius_m * std::sin(2.0 * kPi / sides);
}

// ---------------------------------------------------------------------------------------------
// Critical speed

TEST(CriticalSpeed, LabMillMatchesTextbookRule) {
  // 42.3 / sqrt(D - d) rpm is the rounded textbook form of 60 / (2 pi) sqrt(2 g / (D - d)).
  const double rpm = critical_speed_rpm(0.3, 0.02);
  EXPECT_NEAR(rpm, 42.3 / std::sqrt(0.28), 1e-3 * rpm);
  EXPECT_NEAR(rpm, 79.92, 0.01);
}

TEST(CriticalSpeed, CentripetalAccelerationEqualsGravity) {
  for (const double d_m : {0.0, 0.01, 0.1, 1.0}) {
    const double mill_m = 5.0;
    const double omega_rad_s = critical_speed_rpm(mill_m, d_m) * 2.0 * kPi / kSecondsPerMinute;
    EXPECT_NEAR(omega_rad_s * omega_rad_s * 0.5 * (mill_m - d_m), kStandardGravity_m_s2, 1e-12);
  }
}

TEST(CriticalSpeed, RejectsBallsAsLargeAsTheMill) {
  expect_error([] { critical_speed_rpm(0.3, 0.3); }, "ball_diameter_m");
  expect_error([] { critical_speed_rpm(0.3, -0.01); }, "ball_diameter_m");
  expect_error([] { critical_speed_rpm(0.0, 0.0); }, "mill_diameter_m");
  expect_error([] { critical_speed_rpm(std::nan(""), 0.0); }, "mill_diameter_m");
}

// ---------------------------------------------------------------------------------------------
// Shell

TEST(Shell, FacetCountIsTheFewestWithinTheAngle) {
  EXPECT_EQ(shell_facet_count(1.0), 360);
  EXPECT_EQ(shell_facet_count(1.2), 300);  // 360 / 1.2 is 300 up to round-off
  EXPECT_EQ(shell_facet_count(0.7), 515);  // 514.3 rounded up
  EXPECT_EQ(shell_facet_count(60.0), 6);
  for (const double angle_deg : {0.3, 0.7, 1.0, 2.5, 7.0, 45.0}) {
    const int n = shell_facet_count(angle_deg);
    EXPECT_LE(360.0 / n, angle_deg * (1.0 + 1e-9));
    EXPECT_GT(360.0 / (n - 1), angle_deg);
  }
  expect_error([] { shell_facet_count(0.0); }, "max_facet_angle_deg");
  expect_error([] { shell_facet_count(90.0); }, "max_facet_angle_deg");
  expect_error([] { shell_facet_count(std::nan("")); }, "max_facet_angle_deg");
}

TEST(Shell, EveryFacetLiesAtTheInradiusAndFacesTheAxis) {
  const DrumSpec spec = lab_mill();
  const MillMeshes mill = build_drum(spec);
  const int n = shell_facet_count(spec.max_facet_angle_deg);
  const double radius_m = 0.5 * spec.inner_diameter_m;
  const double inradius_m = radius_m * std::cos(kPi / n);
  ASSERT_EQ(mill.shell.triangles.size(), static_cast<std::size_t>(2 * n));
  for (const Triangle& t : mill.shell.triangles) {
    const Vec3 normal = unit_normal(mill.shell, t);
    const Vec3& a = mill.shell.nodes_m[t[0]];
    EXPECT_NEAR(normal.z(), 0.0, kTight);
    // The plane through a with normal n is at distance -a . n from the axis when n faces it.
    EXPECT_NEAR(-a.dot(normal), inradius_m, kTight * radius_m);
  }
  for (const Vec3& p : mill.shell.nodes_m) {
    EXPECT_NEAR(std::hypot(p.x(), p.y()), radius_m, kTight * radius_m);
    EXPECT_TRUE(p.z() == 0.0 || p.z() == spec.length_m);
  }
}

TEST(Shell, AreaIsPolygonPerimeterTimesLength) {
  for (const double angle_deg : {10.0, 1.0, 0.25}) {
    DrumSpec spec = lab_mill();
    spec.max_facet_angle_deg = angle_deg;
    const MillMeshes mill = build_drum(spec);
    const int n = shell_facet_count(angle_deg);
    const double radius_m = 0.5 * spec.inner_diameter_m;
    const double perimeter_m = 2.0 * n * radius_m * std::sin(kPi / n);
    const double area_m2 = surface_area_m2(mill.shell);
    EXPECT_NEAR(area_m2, perimeter_m * spec.length_m, kTight * area_m2);
    // Within the faceting error of the cylinder, pi D L (1 - pi^2 / (6 n^2)).
    const double cylinder_m2 = kPi * spec.inner_diameter_m * spec.length_m;
    EXPECT_LT(area_m2, cylinder_m2);
    EXPECT_NEAR(area_m2 / cylinder_m2, 1.0 - kPi * kPi / (6.0 * n * n), 1e-3 / (n * n));
  }
}

TEST(Shell, IsWeldedIntoOneOrientedStrip) {
  const MillMeshes mill = build_drum(lab_mill());
  const int n = shell_facet_count(1.0);
  EXPECT_EQ(mill.shell.nodes_m.size(), static_cast<std::size_t>(2 * n));
  const auto edges = summarise_edges(mill.shell);
  EXPECT_EQ(edges.inconsistent, 0);
  EXPECT_EQ(edges.boundary, 2 * n);  // the two rims
  EXPECT_EQ(edges.interior, 2 * n);  // n axial edges and n quad diagonals
}

// ---------------------------------------------------------------------------------------------
// End walls

TEST(EndWalls, AreRimPolygonsFacingTheInterior) {
  for (const double angle_deg : {60.0, 45.0, 10.0, 3.0, 1.0, 0.5, 0.25, 0.05}) {
    DrumSpec spec = lab_mill();
    spec.max_facet_angle_deg = angle_deg;
    const MillMeshes mill = build_drum(spec);
    const int n = shell_facet_count(angle_deg);
    const double radius_m = 0.5 * spec.inner_diameter_m;
    double near_m2 = 0.0;
    double far_m2 = 0.0;
    for (const Triangle& t : mill.end_walls.triangles) {
      const Vec3 area = area_vector_m2(mill.end_walls, t);
      const double z_m = mill.end_walls.nodes_m[t[0]].z();
      for (const Index v : t) ASSERT_EQ(mill.end_walls.nodes_m[v].z(), z_m);
      // Strictly positive along the inward axis: no folded or inverted triangle anywhere.
      if (z_m == 0.0) {
        ASSERT_GT(area.z(), 0.0) << "facet angle " << angle_deg;
        near_m2 += area.norm();
      } else {
        ASSERT_EQ(z_m, spec.length_m);
        ASSERT_LT(area.z(), 0.0) << "facet angle " << angle_deg;
        far_m2 += area.norm();
      }
    }
    const double polygon_m2 = regular_polygon_area_m2(n, radius_m);
    EXPECT_NEAR(near_m2, polygon_m2, kTight * polygon_m2) << "facet angle " << angle_deg;
    EXPECT_NEAR(far_m2, polygon_m2, kTight * polygon_m2) << "facet angle " << angle_deg;
    for (const Vec3& p : mill.end_walls.nodes_m) {
      EXPECT_LE(std::hypot(p.x(), p.y()), radius_m * (1.0 + kTight));
    }
  }
}

TEST(EndWalls, TrianglesStayReasonablyShaped) {
  // Ratio of the longest edge to the height on it: 1.15 for an equilateral triangle, unbounded for
  // the slivers of a plain fan. The node count grows with the rim, not with its square.
  for (const double angle_deg : {60.0, 10.0, 1.0, 0.25, 0.05}) {
    DrumSpec spec = lab_mill();
    spec.max_facet_angle_deg = angle_deg;
    const MillMeshes mill = build_drum(spec);
    const TriangleMesh& walls = mill.end_walls;
    double worst = 0.0;
    for (const Triangle& t : walls.triangles) {
      const Vec3& a = walls.nodes_m[t[0]];
      const Vec3& b = walls.nodes_m[t[1]];
      const Vec3& c = walls.nodes_m[t[2]];
      const double longest_m = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
      const double height_m = 2.0 * area_vector_m2(walls, t).norm() / longest_m;
      worst = std::max(worst, longest_m / height_m);
    }
    EXPECT_LT(worst, 5.0) << "facet angle " << angle_deg;
    const int n = shell_facet_count(angle_deg);
    EXPECT_LT(walls.nodes_m.size(), static_cast<std::size_t>(2 * (4 * n + 1000)))
        << "facet angle " << angle_deg;
  }
}

TEST(EndWalls, CloseTheShellIntoAWatertightDrum) {
  for (const double angle_deg : {30.0, 1.0, 0.2}) {
    DrumSpec spec = lab_mill();
    spec.max_facet_angle_deg = angle_deg;
    const MillMeshes mill = build_drum(spec);
    EXPECT_EQ(summarise_edges(mill.end_walls).inconsistent, 0);

    TriangleMesh drum = mill.shell;
    append(drum, mill.end_walls);
    weld_nodes(drum, 1e-12);
    const auto edges = summarise_edges(drum);
    EXPECT_EQ(edges.boundary, 0) << "facet angle " << angle_deg;
    EXPECT_EQ(edges.inconsistent, 0) << "facet angle " << angle_deg;
    // A closed surface of genus 0: V - E + F = 2.
    const auto euler = static_cast<long>(drum.nodes_m.size()) - edges.interior +
                       static_cast<long>(drum.triangles.size());
    EXPECT_EQ(euler, 2);
    // The normals face the balls, i.e. into the drum: the enclosed volume comes out negative.
    const int n = shell_facet_count(angle_deg);
    const double prism_m3 = regular_polygon_area_m2(n, 0.5 * spec.inner_diameter_m) * spec.length_m;
    EXPECT_NEAR(-enclosed_volume_m3(drum), prism_m3, 1e-12 * prism_m3);
  }
}

TEST(EndWalls, AbsentWhenNotRequested) {
  DrumSpec spec = lab_mill();
  spec.end_walls = false;
  const MillMeshes mill = build_drum(spec);
  EXPECT_TRUE(mill.end_walls.triangles.empty());
  EXPECT_TRUE(mill.end_walls.nodes_m.empty());
  EXPECT_FALSE(mill.shell.triangles.empty());
}

// ---------------------------------------------------------------------------------------------
// Lifters

struct Bar {
  Vec3 e_r;
  Vec3 e_t;
};

std::vector<Bar> bars(const LifterSpec& lifter) {
  std::vector<Bar> out;
  for (int i = 0; i < lifter.count; ++i) {
    const double angle_rad = lifter.first_angle_deg * kRadPerDeg + 2.0 * kPi * i / lifter.count;
    const Vec3 e_r(std::cos(angle_rad), std::sin(angle_rad), 0.0);
    out.push_back({e_r, Vec3::UnitZ().cross(e_r)});
  }
  return out;
}

// The bar a point belongs to: the one whose centre line is nearest in angle.
int nearest_bar(const std::vector<Bar>& all, const Vec3& p) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(all.size()); ++i) {
    if (all[i].e_r.dot(p) > all[best].e_r.dot(p)) best = i;
  }
  return best;
}

// Inside the solid bar as specified: between the shell tangent line and the top, within the side
// faces, and within the drum length.
bool inside_bar(const Bar& bar, const DrumSpec& spec, const Vec3& p) {
  const double radius_m = 0.5 * spec.inner_diameter_m;
  const LifterSpec& l = spec.lifters;
  const double in_m = radius_m - p.dot(bar.e_r);
  const double tan_face =
      l.profile == LifterProfile::trapezoidal ? std::tan(l.face_angle_deg * kRadPerDeg) : 0.0;
  return p.z() > 0.0 && p.z() < spec.length_m && in_m > 0.0 && in_m < l.height_m &&
         std::abs(p.dot(bar.e_t)) < 0.5 * l.width_m - in_m * tan_face;
}

// One TriangleMesh per bar, split off by nearest centre line.
std::vector<TriangleMesh> split_bars(const MillMeshes& mill, const std::vector<Bar>& all) {
  std::vector<TriangleMesh> out(all.size());
  for (auto& m : out) m.nodes_m = mill.lifters.nodes_m;
  for (const Triangle& t : mill.lifters.triangles) {
    out[nearest_bar(all, centroid(mill.lifters, t))].triangles.push_back(t);
  }
  for (auto& m : out) remove_unused_nodes(m);
  return out;
}

void check_bars(const DrumSpec& spec) {
  SCOPED_TRACE(spec.lifters.profile == LifterProfile::rectangular ? "rectangular" : "trapezoidal");
  const MillMeshes mill = build_drum(spec);
  const LifterSpec& l = spec.lifters;
  const double radius_m = 0.5 * spec.inner_diameter_m;
  const double top_m = lifter_top_width_m(l);
  const double section_m2 = 0.5 * (l.width_m + top_m) * l.height_m;
  const std::vector<Bar> all = bars(l);
  const std::vector<TriangleMesh> split = split_bars(mill, all);

  ASSERT_EQ(mill.lifters.triangles.size(), static_cast<std::size_t>(10 * l.count));
  for (int i = 0; i < l.count; ++i) {
    SCOPED_TRACE("bar " + std::to_string(i));
    const TriangleMesh& bar = split[i];
    // Welded prism: 8 corners, 10 triangles, consistently oriented, open only along the base.
    EXPECT_EQ(bar.nodes_m.size(), 8U);
    EXPECT_EQ(bar.triangles.size(), 10U);
    const auto edges = summarise_edges(bar);
    EXPECT_EQ(edges.inconsistent, 0);
    EXPECT_EQ(edges.boundary, 4);

    // Divergence theorem with the origin on the base plane (which holds the missing base face):
    // normals point out of the bar, so the volume is the section area times the length.
    const Vec3 on_base_m = radius_m * all[i].e_r;
    EXPECT_NEAR(enclosed_volume_m3(bar, on_base_m), section_m2 * spec.length_m, 1e-12);

    double near_cap_m2 = 0.0;
    double far_cap_m2 = 0.0;
    int top_faces = 0;
    for (const Triangle& t : bar.triangles) {
      const Vec3 c = centroid(bar, t);
      const Vec3 n = unit_normal(bar, t);
      // Normals point away from the solid bar.
      const double step_m = 1e-6;
      EXPECT_TRUE(inside_bar(all[i], spec, c - step_m * n));
      EXPECT_FALSE(inside_bar(all[i], spec, c + step_m * n));
      const double area_m2 = area_vector_m2(bar, t).norm();
      if (n.z() < -0.5) near_cap_m2 += area_m2;
      if (n.z() > 0.5) far_cap_m2 += area_m2;
      if (n.dot(-all[i].e_r) > 1.0 - 1e-12) {
        ++top_faces;
        for (const Index v : t) {
          EXPECT_NEAR(bar.nodes_m[v].dot(all[i].e_r), radius_m - l.height_m, 1e-12);
        }
      }
    }
    EXPECT_EQ(top_faces, 2);
    EXPECT_NEAR(near_cap_m2, section_m2, 1e-14);
    EXPECT_NEAR(far_cap_m2, section_m2, 1e-14);
    // The base corners sit on the shell or just behind it: no gap under the bar.
    for (const Vec3& p : bar.nodes_m) {
      EXPECT_LE(std::hypot(p.x(), p.y()), std::hypot(radius_m, 0.5 * l.width_m) * (1 + kTight));
    }
  }
}

TEST(Lifters, RectangularSectionIsHeightTimesWidth) {
  const DrumSpec spec = lab_mill();
  check_bars(spec);
  EXPECT_EQ(lifter_top_width_m(spec.lifters), spec.lifters.width_m);
  // Side faces are parallel to the centre line.
  const MillMeshes mill = build_drum(spec);
  const std::vector<Bar> all = bars(spec.lifters);
  for (const Triangle& t : mill.lifters.triangles) {
    const Vec3 n = unit_normal(mill.lifters, t);
    const Bar& bar = all[nearest_bar(all, centroid(mill.lifters, t))];
    if (std::abs(n.dot(bar.e_t)) > 0.5) {
      EXPECT_NEAR(std::abs(n.dot(bar.e_t)), 1.0, 1e-12);
    }
  }
}

TEST(Lifters, TrapezoidalSectionAndFaceAngle) {
  DrumSpec spec = lab_mill();
  spec.lifters.profile = LifterProfile::trapezoidal;
  spec.lifters.face_angle_deg = 20.0;
  spec.lifters.first_angle_deg = 7.5;
  spec.lifters.count = 12;
  EXPECT_NEAR(lifter_top_width_m(spec.lifters),
              spec.lifters.width_m - 2.0 * spec.lifters.height_m * std::tan(20.0 * kRadPerDeg),
              1e-15);
  check_bars(spec);
  // Each side face leans towards the axis by the face angle: n . e_r = -sin(face angle).
  const MillMeshes mill = build_drum(spec);
  const std::vector<Bar> all = bars(spec.lifters);
  int side_faces = 0;
  for (const Triangle& t : mill.lifters.triangles) {
    const Vec3 n = unit_normal(mill.lifters, t);
    const Bar& bar = all[nearest_bar(all, centroid(mill.lifters, t))];
    if (std::abs(n.dot(bar.e_t)) > 0.5) {
      ++side_faces;
      EXPECT_NEAR(n.dot(bar.e_r), -std::sin(20.0 * kRadPerDeg), 1e-12);
    }
  }
  EXPECT_EQ(side_faces, 4 * spec.lifters.count);
}

TEST(Lifters, StandAtTheirAngles) {
  DrumSpec spec = lab_mill();
  spec.lifters.count = 4;
  spec.lifters.first_angle_deg = 15.0;
  const MillMeshes mill = build_drum(spec);
  const std::vector<TriangleMesh> split = split_bars(mill, bars(spec.lifters));
  for (int i = 0; i < 4; ++i) {
    Vec3 mean = Vec3::Zero();
    for (const Vec3& p : split[i].nodes_m) mean += p / 8.0;
    EXPECT_NEAR(std::atan2(mean.y(), mean.x()) * kDegPerRad, std::remainder(15.0 + 90.0 * i, 360.0),
                1e-9);
  }
}

TEST(Lifters, NoneWhenCountIsZero) {
  DrumSpec spec = lab_mill();
  spec.lifters = LifterSpec{};
  const MillMeshes mill = build_drum(spec);
  EXPECT_TRUE(mill.lifters.triangles.empty());
  EXPECT_EQ(mill.lifters.name, "lifters");
}

// ---------------------------------------------------------------------------------------------
// Impossible specs

TEST(DrumSpecErrors, NameTheOffendingField) {
  const auto with = [](auto change) {
    DrumSpec spec = lab_mill();
    change(spec);
    return [spec] { build_drum(spec); };
  };
  expect_error(with([](DrumSpec& s) { s.inner_diameter_m = 0.0; }), "inner_diameter_m");
  expect_error(with([](DrumSpec& s) { s.length_m = std::nan(""); }), "length_m");
  expect_error(with([](DrumSpec& s) { s.max_facet_angle_deg = 0.0; }), "max_facet_angle_deg");
  expect_error(with([](DrumSpec& s) { s.lifters.count = -1; }), "lifters.count");
  expect_error(with([](DrumSpec& s) { s.lifters.height_m = 0.15; }), "lifters.height_m", "radius");
  expect_error(with([](DrumSpec& s) { s.lifters.height_m = -0.01; }), "lifters.height_m");
  expect_error(with([](DrumSpec& s) { s.lifters.width_m = 0.0; }), "lifters.width_m");
  expect_error(with([](DrumSpec& s) { s.lifters.count = 40; }), "lifters.count", "overlap");
  expect_error(with([](DrumSpec& s) {
                 s.lifters.profile = LifterProfile::trapezoidal;
                 s.lifters.face_angle_deg = 40.0;  // 0.025 - 2 * 0.02 * tan 40 < 0
               }),
               "lifters.face_angle_deg", "top width");
  expect_error(with([](DrumSpec& s) {
                 s.lifters.profile = LifterProfile::trapezoidal;
                 s.lifters.face_angle_deg = -5.0;
               }),
               "lifters.face_angle_deg");
}

TEST(DrumSpecErrors, TallRectangularBarsOverlapAtTheTopFirst) {
  // 16 bars 0.05 m wide fit at the shell of a 0.3 m drum (2 atan(0.025 / 0.15) = 18.9 < 22.5
  // degrees) but not at the top when 0.03 m high (2 atan(0.025 / 0.12) = 23.5 degrees).
  DrumSpec spec = lab_mill();
  spec.lifters.count = 16;
  spec.lifters.width_m = 0.05;
  spec.lifters.height_m = 0.01;
  EXPECT_NO_THROW(build_drum(spec));
  spec.lifters.height_m = 0.03;
  expect_error([&] { build_drum(spec); }, "overlap");
}

TEST(DrumSpecErrors, TopWiderThanTheChordOfTheShellIsRefused) {
  // A bar 0.012 m high in a 0.15 m radius drum: the shell's chord at its top is
  // 2 √(0.15² − 0.138²) = 0.1176 m. A wider top has its corners outside the drum.
  DrumSpec spec = lab_mill();
  spec.lifters.count = 1;
  spec.lifters.height_m = 0.012;
  spec.lifters.width_m = 0.11;
  EXPECT_NO_THROW(build_drum(spec));
  spec.lifters.width_m = 0.2;
  expect_error([&] { build_drum(spec); }, "lifters.width_m", "chord");
}

}  // namespace
}  // namespace millsim::geometry
