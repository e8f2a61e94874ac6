// Worn surfaces against geometry facts: node normals and offsets of the faceted shell and of a box
// corner, area-weighted nodal depths, connected components, the receded shell, and bad input.
#include "millsim/geometry/worn_surface.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "mesh_checks.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/geometry/mill_geometry.hpp"

namespace millsim::geometry {
namespace {

using testing::expect_error;

// Round-off allowance for positions of order 1 m after a few dozen operations and a 3 x 3
// symmetric eigen-decomposition (each ~1e-16 relative).
constexpr double kRoundOff_m = 1e-12;

constexpr double kRadius_m = 1.0;
constexpr double kLength_m = 1.5;
constexpr double kFacetAngle_deg = 5.0;  // coarse, so that 1 / cos(alpha / 2) - 1 ~ 1e-3 shows

DrumSpec drum(int lifter_count) {
  DrumSpec spec;
  spec.inner_diameter_m = 2.0 * kRadius_m;
  spec.length_m = kLength_m;
  spec.end_walls = false;
  spec.max_facet_angle_deg = kFacetAngle_deg;
  spec.lifters = {.count = lifter_count,
                  .profile = LifterProfile::rectangular,
                  .height_m = 0.1,
                  .width_m = 0.12,
                  .face_angle_deg = 0.0,
                  .first_angle_deg = 10.0};
  return spec;
}

Vec3 radial_of(const Vec3& p) {
  return Vec3(p.x(), p.y(), 0.0).normalized();
}

// Runs f and checks it throws millsim::InputError for the parameter `key`.
template <typename F>
void expect_input_error(F&& f, const std::string& key) {
  try {
    f();
    ADD_FAILURE() << "expected millsim::InputError for " << key << ", nothing was thrown";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

TEST(NodeNormals, ShellIsRadialInward) {
  const TriangleMesh shell = build_drum(drum(0)).shell;
  const std::vector<Vec3> normals = node_normals(shell);
  ASSERT_EQ(normals.size(), shell.nodes_m.size());
  for (std::size_t n = 0; n < normals.size(); ++n) {
    EXPECT_LT((normals[n] + radial_of(shell.nodes_m[n])).norm(), 1e-12) << "node " << n;
  }
}

TEST(NodeNormals, BoxCornerIsTheDiagonalWhateverTheSplit) {
  // Unit cube corner at the origin, the three faces x = 0, y = 0, z = 0 facing the -x, -y, -z
  // side, each a quad split from the corner (two triangles at it) or across it (one triangle).
  TriangleMesh corner;
  corner.nodes_m = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  corner.triangles = {{0, 2, 1}, {0, 3, 2},   // z = 0, split from the corner
                      {0, 1, 5}, {0, 5, 4},   // y = 0, split from the corner
                      {3, 0, 4}, {3, 4, 6}};  // x = 0, split across the corner
  const Vec3 diagonal = -Vec3(1, 1, 1).normalized();
  EXPECT_LT((node_normals(corner)[0] - diagonal).norm(), 1e-15);
  // Offsetting the three planes by 1 moves their common corner by (-1, -1, -1).
  EXPECT_LT((node_offset_vectors(corner)[0] - Vec3(-1, -1, -1)).norm(), kRoundOff_m);
}

TEST(NodeDepths, AreaWeightedMeanOfAdjacentTriangles) {
  // Triangles of areas 1/2 and 1 sharing the edge 1-2, with depths 1 mm and 4 mm.
  TriangleMesh mesh;
  mesh.nodes_m = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {1, 3, 2}};
  const std::vector<double> depth_m = {1e-3, 4e-3};
  const std::vector<double> nodal = node_depths(mesh, depth_m);
  ASSERT_EQ(nodal.size(), 4U);
  EXPECT_DOUBLE_EQ(nodal[0], 1e-3);
  EXPECT_DOUBLE_EQ(nodal[3], 4e-3);
  EXPECT_DOUBLE_EQ(nodal[1], (0.5 * 1e-3 + 1.0 * 4e-3) / 1.5);
  EXPECT_DOUBLE_EQ(nodal[2], nodal[1]);
}

TEST(TriangleComponents, OnePerLifterBarInBarOrder) {
  const MillMeshes mill = build_drum(drum(5));
  EXPECT_EQ(triangle_components(mill.shell).size(), 1U);
  const auto bars = triangle_components(mill.lifters);
  ASSERT_EQ(bars.size(), 5U);
  for (std::size_t k = 0; k < bars.size(); ++k) {
    EXPECT_EQ(bars[k].size(), 10U);  // two sides, top and two end caps, two triangles each
    // A bar's nodes are symmetric about its centre line: their mean lies on it.
    Vec3 mean = Vec3::Zero();
    for (const Vec3& p : submesh(mill.lifters, bars[k]).nodes_m) mean += p;
    const double expected_deg = std::remainder(10.0 + 72.0 * static_cast<double>(k), 360.0);
    EXPECT_NEAR(std::atan2(mean.y(), mean.x()) * kDegPerRad, expected_deg, 1e-9) << "bar " << k;
  }
}

TEST(Recede, ShellMovesEveryFacetPlaneByTheDepth) {
  // A shell node lies on two facet planes whose normals are at +-alpha/2 from -r. Moving both
  // planes out by d moves their intersection line along r by d / cos(alpha / 2), so every node
  // goes to radius R + d / cos(alpha / 2) and every facet plane to R cos(alpha / 2) + d.
  const TriangleMesh shell = build_drum(drum(0)).shell;
  const double depth_m = 0.01;
  const std::vector<double> depths(shell.nodes_m.size(), depth_m);
  const WornSurface worn = recede(shell, depths, {});
  const double half_facet_rad = kPi / (0.5 * static_cast<double>(shell.nodes_m.size()));
  const double node_move_m = depth_m / std::cos(half_facet_rad);
  ASSERT_EQ(worn.mesh.nodes_m.size(), shell.nodes_m.size());
  for (std::size_t n = 0; n < shell.nodes_m.size(); ++n) {
    const Vec3& p = worn.mesh.nodes_m[n];
    EXPECT_NEAR(std::hypot(p.x(), p.y()), kRadius_m + node_move_m, kRoundOff_m) << "node " << n;
    EXPECT_NEAR(p.z(), shell.nodes_m[n].z(), kRoundOff_m);
    EXPECT_NEAR(std::atan2(p.y(), p.x()), std::atan2(shell.nodes_m[n].y(), shell.nodes_m[n].x()),
                kRoundOff_m);
  }
  for (const Triangle& t : worn.mesh.triangles) {
    const Vec3 n = area_vector_m2(worn.mesh, t).normalized();
    EXPECT_NEAR(-n.dot(worn.mesh.nodes_m[t[0]]), kRadius_m * std::cos(half_facet_rad) + depth_m,
                kRoundOff_m);
  }
  EXPECT_NEAR(worn.max_node_move_m, node_move_m, kRoundOff_m);
  EXPECT_EQ(worn.triangles_checked, shell.triangles.size());
  EXPECT_TRUE(worn.removed.empty());
  EXPECT_EQ(worn.source_node.size(), shell.nodes_m.size());
}

TEST(Recede, ZeroDepthLeavesTheMeshAlone) {
  const TriangleMesh shell = build_drum(drum(0)).shell;
  const WornSurface worn = recede(shell, std::vector<double>(shell.nodes_m.size(), 0.0), {});
  EXPECT_EQ(worn.mesh.nodes_m, shell.nodes_m);
  EXPECT_EQ(worn.max_node_move_m, 0.0);
}

TEST(Recede, LinerThatTurnsOverIsAnError) {
  // One bar 0.12 m wide as a liner surface: a depth over half its width turns its top face over.
  const MillMeshes mill = build_drum(drum(1));
  const std::vector<double> depths(mill.lifters.nodes_m.size(), 0.07);
  expect_error([&] { recede(mill.lifters, depths, {}); }, "mesh 'lifters'", "triangle",
               "too large");
}

TEST(WornSurfaceInput, DepthsOfWrongSizeOrSignNameTheParameter) {
  const TriangleMesh shell = build_drum(drum(0)).shell;
  std::vector<double> depths(shell.nodes_m.size() - 1, 0.0);
  expect_input_error([&] { recede(shell, depths, {}); }, "node_depth_m");
  depths.assign(shell.nodes_m.size(), 0.0);
  depths[3] = -1e-3;
  expect_input_error([&] { recede(shell, depths, {}); }, "node_depth_m[3]");
  depths[3] = std::nan("");
  expect_input_error([&] { recede(shell, depths, {}); }, "node_depth_m[3]");

  std::vector<double> per_triangle(shell.triangles.size() + 1, 0.0);
  expect_input_error([&] { node_depths(shell, per_triangle); }, "triangle_depth_m");
  per_triangle.assign(shell.triangles.size(), 0.0);
  per_triangle.back() = -2e-3;
  expect_input_error([&] { node_depths(shell, per_triangle); },
                     "triangle_depth_m[" + std::to_string(shell.triangles.size() - 1) + "]");
}

TEST(WornSurfaceInput, OptionsNameTheParameter) {
  const TriangleMesh lifters = build_drum(drum(3)).lifters;
  const std::vector<double> depths(lifters.nodes_m.size(), 0.0);
  RecedeOptions options{.kind = WornMeshKind::lifter_bars};
  expect_input_error([&] { recede(lifters, depths, options); }, "shell_radius_m");
  options.shell_radius_m = kRadius_m;
  options.min_height_m = -0.01;
  expect_input_error([&] { recede(lifters, depths, options); }, "min_height_m");
  options.min_height_m = 0.0;
  options.min_area_fraction = 1.0;
  expect_input_error([&] { recede(lifters, depths, options); }, "min_area_fraction");
  const std::vector<Index> missing = {30};
  expect_input_error([&] { submesh(lifters, missing); }, "triangles");
}

}  // namespace
}  // namespace millsim::geometry
