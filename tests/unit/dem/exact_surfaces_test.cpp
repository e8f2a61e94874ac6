// Balls against the exact shell (the inside of r = R) and the exact end walls (z = 0, z = L) of a
// drum: the Hertz force of the overlap, along the surface normal, booked on the right surface; a
// corner gives two contacts; nothing behind a surface; and an impact on an exact plane rebounds
// as on a triangulated one (the same contact law on the same plane).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../../support/steel.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/exact_surfaces.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/geometry/mill_geometry.hpp"

namespace {

using millsim::kPi;
using millsim::Vec3;
using millsim::test::steel;
using namespace millsim::dem;

constexpr double kRadius_m = 0.01;
constexpr double kOverlap_m = 1e-5;
constexpr double kDrumRadius_m = 0.15;
constexpr double kLength_m = 0.2;
// The overlap is rebuilt from coordinates (R − distance), which loses ~1e-16 R / δ ~ 1e-12 of it;
// 1e-9 on the force leaves room for any summation order.
constexpr double kTolerance = 1e-9;

double hertz_force_N(double overlap_m) {
  return millsim::test::steel_on_wall_hertz_force_N(kRadius_m, overlap_m);
}

// The drum's meshes (shell 0, end walls 1) and their exact shapes.
std::vector<millsim::geometry::TriangleMesh> drum_walls() {
  millsim::geometry::DrumSpec spec;
  spec.inner_diameter_m = 2.0 * kDrumRadius_m;
  spec.length_m = kLength_m;
  spec.max_facet_angle_deg = 5.0;
  auto m = millsim::geometry::build_drum(spec);
  m.shell.name = "shell";
  m.end_walls.name = "end_walls";
  return {m.shell, m.end_walls};
}

std::vector<ExactSurface> drum_shapes() {
  ExactSurface shell{0, ExactShape::cylinder_inside, kDrumRadius_m, 0.0, kLength_m};
  ExactSurface near_end{1, ExactShape::plane, kDrumRadius_m};
  ExactSurface far_end = near_end;
  far_end.normal = -Vec3::UnitZ();
  far_end.offset_m = -kLength_m;
  return {shell, near_end, far_end};
}

DemSystem static_system(const Vec3& centre, const Vec3& velocity = Vec3::Zero()) {
  const Material s = steel();
  const PairLaw law =
      make_pair_law(NormalLaw::hertz, RollingLaw::none, s, s, PairProperties{0.5, 0.3, 0.0, 0.0});
  DemSettings settings;
  settings.gravity_m_s2 = Vec3::Zero();
  settings.dt_s = 1e-7;
  settings.domain_lower_m = Vec3::Constant(-0.3);
  settings.domain_upper_m = Vec3::Constant(0.3);
  settings.exact_surfaces = drum_shapes();
  Balls balls;
  balls.add(centre, kRadius_m, s.density_kg_m3, velocity);
  DemSystem system(balls, law, law, drum_walls(), settings);
  system.set_wall_motion(0.0, 0.0);
  system.initialise();
  return system;
}

TEST(ExactSurfaces, BallOnTheShellFeelsTheHertzForceAlongTheRadius) {
  const double f = hertz_force_N(kOverlap_m);
  for (double phi_deg : {-90.0, -37.0, 12.5, 181.0}) {
    const double phi = phi_deg * kPi / 180.0;
    const Vec3 out(std::cos(phi), std::sin(phi), 0.0);
    const double rho = kDrumRadius_m - kRadius_m + kOverlap_m;
    const DemSystem system = static_system(Vec3(rho * out.x(), rho * out.y(), 0.5 * kLength_m));
    ASSERT_EQ(system.wall_contacts(), 1u) << phi_deg;
    const Vec3& force = system.balls().force_N[0];
    EXPECT_NEAR(force.dot(-out) / f, 1.0, kTolerance) << phi_deg;
    EXPECT_NEAR((force + force.dot(-out) * out).norm() / f, 0.0, kTolerance) << phi_deg;
    EXPECT_NEAR(system.wall_loads()[0].force_N.dot(out) / f, 1.0, kTolerance) << phi_deg;
    // A radial force has no moment about the axis.
    EXPECT_NEAR(system.drive_torque_Nm() / (f * kDrumRadius_m), 0.0, kTolerance) << phi_deg;
  }
}

TEST(ExactSurfaces, BallOnEitherEndWallFeelsTheHertzForceAlongTheAxis) {
  const double f = hertz_force_N(kOverlap_m);
  const DemSystem near_end = static_system(Vec3(0.03, -0.05, kRadius_m - kOverlap_m));
  ASSERT_EQ(near_end.wall_contacts(), 1u);
  EXPECT_NEAR(near_end.balls().force_N[0].z() / f, 1.0, kTolerance);
  EXPECT_NEAR(near_end.wall_loads()[1].force_N.z() / -f, 1.0, kTolerance);
  const DemSystem far_end = static_system(Vec3(-0.07, 0.02, kLength_m - kRadius_m + kOverlap_m));
  ASSERT_EQ(far_end.wall_contacts(), 1u);
  EXPECT_NEAR(far_end.balls().force_N[0].z() / -f, 1.0, kTolerance);
}

TEST(ExactSurfaces, CornerOfShellAndEndWallGivesTwoContacts) {
  const double rho = kDrumRadius_m - kRadius_m + kOverlap_m;
  const DemSystem system = static_system(Vec3(0.0, -rho, kRadius_m - 2.0 * kOverlap_m));
  EXPECT_EQ(system.wall_contacts(), 2u);
  const Vec3& force = system.balls().force_N[0];
  EXPECT_NEAR(force.y() / hertz_force_N(kOverlap_m), 1.0, kTolerance);
  EXPECT_NEAR(force.z() / hertz_force_N(2.0 * kOverlap_m), 1.0, kTolerance);
}

TEST(ExactSurfaces, BallsApartOrBehindASurfaceFeelNothing) {
  for (const Vec3& centre :
       {Vec3(0.0, -(kDrumRadius_m - kRadius_m - 1e-6), 0.1),  // a micrometre off the shell
        Vec3(0.0, 0.0, kRadius_m + 1e-6),                     // and off the end wall
        Vec3(0.0, 0.0, -kRadius_m + kOverlap_m)}) {           // behind the end wall
    const ExactSurface plane = drum_shapes()[1];
    WallCandidate c;
    if (centre.z() < 0.0) {
      EXPECT_FALSE(sphere_exact_candidate(plane, centre, kRadius_m, c));
      continue;
    }
    EXPECT_EQ(static_system(centre).wall_contacts(), 0u);
  }
  // A centre outside the shell (passed through it) and beyond the shell's ends: no contact.
  const ExactSurface shell = drum_shapes()[0];
  WallCandidate c;
  EXPECT_FALSE(sphere_exact_candidate(shell, Vec3(kDrumRadius_m + 1e-3, 0.0, 0.1), kRadius_m, c));
  EXPECT_FALSE(sphere_exact_candidate(shell, Vec3(kDrumRadius_m - 1e-3, 0.0, -1e-3), kRadius_m, c));
  // Beyond the disc's rim an end wall is not there.
  const ExactSurface plane = drum_shapes()[1];
  EXPECT_FALSE(sphere_exact_candidate(plane, Vec3(kDrumRadius_m + 1e-3, 0.0, 1e-3), kRadius_m, c));
}

// A ball thrown at a wall at 30° from its normal, with spin: the rebound (velocity and spin)
// from the exact end wall and from the same plane as two triangles.
TEST(ExactSurfaces, ObliqueImpactOnAnExactPlaneReboundsAsOnTriangles) {
  const Material s = steel();
  const PairLaw law =
      make_pair_law(NormalLaw::hertz, RollingLaw::none, s, s, PairProperties{0.7, 0.3, 0.0, 0.0});
  const Vec3 v0(0.5, 0.0, -std::sqrt(3.0) * 0.5);
  auto rebound = [&](bool exact) {
    DemSettings settings;
    settings.gravity_m_s2 = Vec3::Zero();
    settings.dt_s = 2e-8;
    settings.domain_lower_m = Vec3::Constant(-0.3);
    settings.domain_upper_m = Vec3::Constant(0.3);
    const double L = 0.1;
    std::vector<millsim::geometry::TriangleMesh> walls = {
        {"floor",
         {Vec3(-L, -L, 0.0), Vec3(L, -L, 0.0), Vec3(L, L, 0.0), Vec3(-L, L, 0.0)},
         {{0, 1, 2}, {0, 2, 3}}}};
    if (exact) settings.exact_surfaces = {ExactSurface{0, ExactShape::plane, 2.0 * L}};
    Balls balls;
    balls.add(Vec3(0.0, 0.01, kRadius_m + 1e-5), kRadius_m, s.density_kg_m3, v0);
    balls.omega_rad_s[0] = Vec3(0.0, 20.0, 0.0);
    DemSystem system(balls, law, law, walls, settings);
    system.set_wall_motion(0.0, 0.0);
    system.initialise();
    for (int k = 0; k < 20000; ++k) system.step(0.0, 0.0);
    EXPECT_EQ(system.wall_contacts(), 0u);  // flown off again
    return std::pair{system.balls().velocity_m_s[0], system.balls().omega_rad_s[0]};
  };
  const auto [v_exact, w_exact] = rebound(true);
  const auto [v_tri, w_tri] = rebound(false);
  EXPECT_GT(v_exact.z(), 0.0);
  // Closest points computed two ways differ by round-off of the coordinates (~1e-17 m on δ ~ 1e-5
  // m): 1e-9 relative on the rebound.
  EXPECT_NEAR((v_exact - v_tri).norm() / v0.norm(), 0.0, 1e-9);
  EXPECT_NEAR((w_exact - w_tri).norm() / 20.0, 0.0, 1e-9);
}

}  // namespace
