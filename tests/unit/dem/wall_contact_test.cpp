// Ball-wall contacts on faceted walls: a ball pressed into a flat wall feels the same Hertz force
// whether the wall under it is one triangle, the shared edge of two coplanar triangles or the
// vertex shared by six: the contact is counted once. A real corner gives two contacts.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../../support/steel.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/geometry/surface.hpp"

namespace {

using millsim::kPi;
using millsim::Vec3;
using millsim::geometry::TriangleMesh;
using millsim::test::steel;
using namespace millsim::dem;

constexpr double kRadius_m = 0.01;
constexpr double kOverlap_m = 1e-5;
constexpr double kHalfSize_m = 0.05;
// The overlap is rebuilt from coordinates (R - distance of the centre to the plane), which loses
// ~1e-16 R / δ ~ 1e-13 of it; 1e-9 on the force leaves room for any summation order.
constexpr double kTolerance = 1e-9;

double hertz_force_N(double overlap_m) {
  return millsim::test::steel_on_wall_hertz_force_N(kRadius_m, overlap_m);
}

// All meshes lie in the plane y = 0 with (b-a)x(c-a) along +y.
TriangleMesh one_triangle() {
  const double L = kHalfSize_m;
  return {"one", {Vec3(-L, 0.0, -L), Vec3(0.0, 0.0, 2.0 * L), Vec3(2.0 * L, 0.0, -L)}, {{0, 1, 2}}};
}

TriangleMesh two_triangles() {  // a square split along its diagonal x = z
  const double L = kHalfSize_m;
  return {"two",
          {Vec3(-L, 0.0, -L), Vec3(-L, 0.0, L), Vec3(L, 0.0, L), Vec3(L, 0.0, -L)},
          {{0, 1, 2}, {0, 2, 3}}};
}

TriangleMesh hexagon_fan() {  // six triangles around the node at the origin
  TriangleMesh mesh{"fan", {Vec3::Zero()}, {}};
  for (int k = 0; k < 6; ++k) {
    const double phi = k * kPi / 3.0;
    mesh.nodes_m.emplace_back(kHalfSize_m * std::cos(phi), 0.0, kHalfSize_m * std::sin(phi));
  }
  for (int k = 0; k < 6; ++k) {
    const millsim::Index rim = 1 + k, next = 1 + (k + 1) % 6;
    mesh.triangles.push_back({0, next, rim});
  }
  return mesh;
}

TriangleMesh wall_x0() {  // the plane x = 0, facing +x
  const double L = kHalfSize_m;
  return {"side",
          {Vec3(0.0, -L, -L), Vec3(0.0, L, -L), Vec3(0.0, L, L), Vec3(0.0, -L, L)},
          {{0, 1, 2}, {0, 2, 3}}};
}

DemSystem static_system(const Vec3& centre, std::vector<TriangleMesh> walls) {
  const Material s = steel();
  const PairLaw law =
      make_pair_law(NormalLaw::hertz, RollingLaw::none, s, s, PairProperties{0.5, 0.3, 0.0, 0.0});
  DemSettings settings;
  settings.gravity_m_s2 = Vec3::Zero();
  settings.dt_s = 1e-7;
  settings.domain_lower_m = Vec3::Constant(-0.1);
  settings.domain_upper_m = Vec3::Constant(0.1);
  Balls balls;
  balls.add(centre, kRadius_m, s.density_kg_m3);
  DemSystem system(balls, law, law, std::move(walls), settings);
  system.set_wall_motion(0.0, 0.0);
  system.initialise();
  return system;
}

void expect_single_flat_contact(const DemSystem& system) {
  const double f = hertz_force_N(kOverlap_m);
  EXPECT_EQ(system.wall_contacts(), 1u);
  const Vec3& force = system.balls().force_N[0];
  EXPECT_NEAR(force.y() / f, 1.0, kTolerance);
  EXPECT_NEAR(force.x(), 0.0, kTolerance * f);
  EXPECT_NEAR(force.z(), 0.0, kTolerance * f);
  ASSERT_EQ(system.wall_loads().size(), 1u);
  EXPECT_NEAR(system.wall_loads()[0].force_N.y() / -f, 1.0, kTolerance);
}

const double kHeight_m = kRadius_m - kOverlap_m;

TEST(WallContact, OneTriangleGivesHertzForce) {
  expect_single_flat_contact(static_system(Vec3(0.0, kHeight_m, 0.0), {one_triangle()}));
}

TEST(WallContact, SharedEdgeOfCoplanarTrianglesCountsOnce) {
  // The centre right above the diagonal: both triangles find the contact on their common edge.
  expect_single_flat_contact(static_system(Vec3(0.0, kHeight_m, 0.0), {two_triangles()}));
  expect_single_flat_contact(static_system(Vec3(0.02, kHeight_m, 0.02), {two_triangles()}));
  // Just beside the edge: one face contact and one edge contact of the neighbour.
  expect_single_flat_contact(static_system(Vec3(0.02, kHeight_m, 0.02 + 1e-6), {two_triangles()}));
}

TEST(WallContact, VertexSharedBySixTrianglesCountsOnce) {
  expect_single_flat_contact(static_system(Vec3(0.0, kHeight_m, 0.0), {hexagon_fan()}));
  expect_single_flat_contact(static_system(Vec3(1e-6, kHeight_m, 2e-6), {hexagon_fan()}));
}

TEST(WallContact, RealCornerGivesTwoContacts) {
  // Floor y = 0 and side wall x = 0 at 90°: two independent Hertz contacts.
  constexpr double overlap_side = 2e-5;
  const DemSystem system =
      static_system(Vec3(kRadius_m - overlap_side, kHeight_m, 0.0), {two_triangles(), wall_x0()});
  EXPECT_EQ(system.wall_contacts(), 2u);
  const Vec3& force = system.balls().force_N[0];
  EXPECT_NEAR(force.y() / hertz_force_N(kOverlap_m), 1.0, kTolerance);
  EXPECT_NEAR(force.x() / hertz_force_N(overlap_side), 1.0, kTolerance);
  EXPECT_NEAR(system.wall_loads()[0].force_N.y() / -hertz_force_N(kOverlap_m), 1.0, kTolerance);
  EXPECT_NEAR(system.wall_loads()[1].force_N.x() / -hertz_force_N(overlap_side), 1.0, kTolerance);
}

TEST(WallContact, BallBehindWallFeelsNothing) {
  // The floor faces +y; a ball just below it is on the back side and must not be pushed through.
  const DemSystem system = static_system(Vec3(0.02, -kHeight_m, 0.0), {two_triangles()});
  EXPECT_EQ(system.wall_contacts(), 0u);
  EXPECT_EQ(system.balls().force_N[0].norm(), 0.0);
}

}  // namespace
