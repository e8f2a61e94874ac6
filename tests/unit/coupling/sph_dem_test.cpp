#include "millsim/coupling/sph_dem.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "millsim/core/constants.hpp"
#include "millsim/sph/lattice.hpp"
#include "millsim/sph/system.hpp"

namespace millsim::coupling {
namespace {

dem::Balls two_balls() {
  dem::Balls b;
  b.add(Vec3(0.0, 0.0, 0.0), 0.01, 7800.0, Vec3(0.1, 0.0, 0.0), Vec3(0.0, 0.0, 5.0));
  b.add(Vec3(0.05, 0.0, 0.0), 0.008, 7800.0);
  return b;
}

TEST(SphDemCoupling, BoundaryParticlesFillTheBallsToTheirDepth) {
  const dem::Balls balls = two_balls();
  SphDemSettings s;
  s.dp_m = 0.0033;
  s.wall_depth_m = 4.0 * s.dp_m;  // more than either radius
  const SphDemCoupling c(balls, s, 2);
  const sph::WallParticles& w = c.wall_particles();
  ASSERT_GT(w.size(), 0u);
  std::array<double, 2> volume{0.0, 0.0};
  for (std::size_t k = 0; k < w.size(); ++k) {
    const Index b = w.surface[k] - 2;
    ASSERT_TRUE(b == 0 || b == 1);
    const double r = (w.position_m[k] - balls.position_m[b]).norm();
    EXPECT_LT(r, balls.radius_m[b] - 0.4 * s.dp_m);  // half a spacing behind the surface
    volume[b] += w.volume[k];
    // Attached exactly: x = Σ λ x_i + d n over the ball's own surface.
    const geometry::Surface& surf = c.surfaces()[b];
    const auto& t = surf.triangles[w.triangle[k]];
    const Vec3 n = (surf.nodes_m[t[1]] - surf.nodes_m[t[0]])
                       .cross(surf.nodes_m[t[2]] - surf.nodes_m[t[0]])
                       .normalized();
    const Vec3 x = w.weight[k][0] * surf.nodes_m[t[0]] + w.weight[k][1] * surf.nodes_m[t[1]] +
                   w.weight[k][2] * surf.nodes_m[t[2]] + w.offset_m[k] * n;
    EXPECT_LT((x - w.position_m[k]).norm(), 1e-15);
  }
  // Both balls are thinner than the wall depth: filled to the centre, their particles' volumes
  // add up to the ball's.
  for (int b = 0; b < 2; ++b) {
    const double R = balls.radius_m[b];
    EXPECT_NEAR(volume[b], 4.0 / 3.0 * kPi * R * R * R, 1e-12 * R * R * R) << b;
  }
}

TEST(SphDemCoupling, OutsideBallsDropsThePointsInsideThem) {
  const dem::Balls balls = two_balls();
  SphDemSettings s;
  s.dp_m = 0.004;
  s.wall_depth_m = 0.012;
  const SphDemCoupling c(balls, s, 0);
  const std::vector<Vec3> pts = {Vec3(0.0, 0.0, 0.0), Vec3(0.0099, 0.0, 0.0), Vec3(0.0101, 0.0, 0.0),
                                 Vec3(0.05, 0.0079, 0.0), Vec3(0.05, 0.0081, 0.0), Vec3(1, 1, 1)};
  const auto out = c.outside_balls(pts, balls);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0], pts[2]);
  EXPECT_EQ(out[1], pts[4]);
  EXPECT_EQ(out[2], pts[5]);
  EXPECT_EQ(c.fluid_inside(pts, balls, 0.0), 3u);
  EXPECT_EQ(c.fluid_inside(pts, balls, 0.002), 1u);  // only the centre is 2 mm deep
}

// One fluid particle next to a ball, the ball the only wall: the force the coupling gathers on
// the ball is minus the wall's force on the fluid particle (Newton's third law), and a kick moves
// the ball by that impulse and books the kinetic energy it adds.
TEST(SphDemCoupling, GathersTheFluidsReactionAndKicksByItsImpulse) {
  dem::Balls balls = two_balls();
  SphDemSettings s;
  s.dp_m = 0.004;
  s.wall_depth_m = 3.0 * 1.5 * s.dp_m;
  SphDemCoupling c(balls, s, 0);
  sph::SphSettings st;
  st.dp_m = s.dp_m;
  st.eos.c0_m_s = 10.0;
  st.gravity_m_s2 = Vec3::Zero();
  sph::Fluid f;
  const double m = 1000.0 * std::pow(s.dp_m, 3);
  f.add(Vec3(0.0125, 0.001, 0.0), Vec3::Zero(), 1010.0, m);  // compressed: it pushes
  std::vector<const geometry::Surface*> surfaces;
  for (const auto& surf : c.surfaces()) surfaces.push_back(&surf);
  sph::SphSystem sys(std::move(f), c.wall_particles(), surfaces, st);
  c.configure(sys, balls);
  sys.initialise();
  c.gather(sys, balls);
  const Vec3 on_fluid = m * sys.fluid().acceleration_m_s2[0];
  ASSERT_GT(on_fluid.norm(), 0.0);
  EXPECT_LT((c.total_force_N() + on_fluid).norm(), 1e-12 * on_fluid.norm());
  EXPECT_GT(c.pair_loads()[0].force_N.x(), -1.0);  // the fluid on the +x side pushes ball 0 to −x
  EXPECT_LT(c.pair_loads()[0].force_N.x(), 0.0);
  const Vec3 v0 = balls.velocity_m_s[0], w0 = balls.omega_rad_s[0];
  const double e0 = 0.5 * balls.mass_kg[0] * v0.squaredNorm() +
                    0.5 * balls.inertia_kg_m2[0] * w0.squaredNorm();
  const double dt = 1e-3;
  c.kick(balls, dt, 0.0);
  EXPECT_LT((balls.velocity_m_s[0] - v0 - dt * c.pair_loads()[0].force_N / balls.mass_kg[0]).norm(),
            1e-15);
  const double e1 = 0.5 * balls.mass_kg[0] * balls.velocity_m_s[0].squaredNorm() +
                    0.5 * balls.inertia_kg_m2[0] * balls.omega_rad_s[0].squaredNorm();
  EXPECT_NEAR(c.work_on_balls_J(), e1 - e0, 1e-15);
}

}  // namespace
}  // namespace millsim::coupling
