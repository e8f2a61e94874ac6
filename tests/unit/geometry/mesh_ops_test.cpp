// Welding, cleaning and placement of triangle meshes.
#include "millsim/geometry/mesh_ops.hpp"

#include <gtest/gtest.h>

#include <random>

#include "mesh_checks.hpp"

namespace millsim::geometry {
namespace {

using testing::expect_error;

TriangleMesh two_separate_triangles(double gap_m) {
  TriangleMesh mesh;
  mesh.nodes_m = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {gap_m, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {3, 4, 5}};
  return mesh;
}

TEST(Weld, MergesWithinToleranceOnly) {
  TriangleMesh near = two_separate_triangles(0.9e-6);
  EXPECT_EQ(weld_nodes(near, 1e-6), 2U);
  EXPECT_EQ(near.nodes_m.size(), 4U);
  EXPECT_EQ(near.triangles[1], (Triangle{0, 2, 3}));

  TriangleMesh far = two_separate_triangles(1.1e-6);
  EXPECT_EQ(weld_nodes(far, 1e-6), 1U);
  EXPECT_EQ(far.nodes_m.size(), 5U);
}

TEST(Weld, FindsNeighboursAcrossCellBoundaries) {
  // Pairs straddling the grid cell boundaries in every direction, each pair within tolerance.
  const double tol_m = 1e-3;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  TriangleMesh mesh;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(std::round(unit(rng) * 1e3) * tol_m, std::round(unit(rng) * 1e3) * tol_m,
                 std::round(unit(rng) * 1e3) * tol_m);
    const Vec3 dir = Vec3(unit(rng), unit(rng), unit(rng)).normalized();
    mesh.nodes_m.push_back(p - 0.45 * tol_m * dir);
    mesh.nodes_m.push_back(p + 0.45 * tol_m * dir);
  }
  const std::size_t before = mesh.nodes_m.size();
  const std::size_t removed = weld_nodes(mesh, tol_m);
  // Each pair merges; random pairs may in rare cases also merge with each other.
  EXPECT_GE(removed, before / 2);
  EXPECT_LT(mesh.nodes_m.size(), before / 2 + 1);
}

TEST(Weld, ExactModeJoinsSignedZeros) {
  TriangleMesh mesh;
  mesh.nodes_m = {{0.0, 1.0, 2.0}, {-0.0, 1.0, 2.0}, {0.0, 1.0, 2.0 + 1e-15}};
  EXPECT_EQ(weld_nodes(mesh, 0.0), 1U);
  EXPECT_EQ(mesh.nodes_m.size(), 2U);
}

TEST(Weld, RejectsBadTolerance) {
  TriangleMesh mesh = two_separate_triangles(0.0);
  expect_error([&] { weld_nodes(mesh, -1.0); }, "tolerance");
  mesh.nodes_m[0].x() = 1e300;
  expect_error([&] { weld_nodes(mesh, 1e-9); }, "too large");
}

TEST(Degenerate, RemovesCollapsedAndCollinearTrianglesThenUnusedNodes) {
  TriangleMesh mesh;
  mesh.nodes_m = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {7, 7, 7}};
  mesh.triangles = {{0, 1, 2}, {0, 1, 3}, {1, 1, 2}, {4, 0, 4}};
  EXPECT_EQ(remove_degenerate_triangles(mesh), 3U);
  ASSERT_EQ(mesh.triangles.size(), 1U);
  EXPECT_EQ(mesh.nodes_m.size(), 3U);
}

TEST(Transform, ScalesThenShifts) {
  TriangleMesh mesh = two_separate_triangles(0.0);
  const double area_m2 = surface_area_m2(mesh);
  transform(mesh, 1e-3, Vec3(0, 0, 5));
  EXPECT_NEAR(surface_area_m2(mesh), area_m2 * 1e-6, 1e-20);
  EXPECT_EQ(mesh.nodes_m[2], Vec3(1e-3, 1e-3, 5));
  expect_error([&] { transform(mesh, -1.0, Vec3::Zero()); }, "scale");
}

TEST(Validate, ReportsBadIndicesAndNonFiniteNodes) {
  TriangleMesh mesh{.name = "m", .nodes_m = two_separate_triangles(0.0).nodes_m, .triangles = {}};
  mesh.triangles = two_separate_triangles(0.0).triangles;
  EXPECT_NO_THROW(validate(mesh));
  mesh.triangles.push_back({0, 1, 6});
  expect_error([&] { validate(mesh); }, "'m'", "triangle 2", "node 6");
  mesh.triangles.pop_back();
  mesh.nodes_m[1].y() = std::nan("");
  expect_error([&] { validate(mesh); }, "node 1", "finite");
}

TEST(Append, OffsetsTheIndices) {
  TriangleMesh a = two_separate_triangles(0.0);
  append(a, two_separate_triangles(0.0));
  EXPECT_EQ(a.nodes_m.size(), 12U);
  EXPECT_EQ(a.triangles[3], (Triangle{9, 10, 11}));
}

}  // namespace
}  // namespace millsim::geometry
