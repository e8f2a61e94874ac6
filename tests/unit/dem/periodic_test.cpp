// A periodic slice along z: a collision across the seam is the same collision as one away from it
// (the pair meets by its nearest image), momentum is conserved through it, and a ball that crosses
// the seam comes back in at the other end with its velocity.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/geometry/surface.hpp"

namespace {

using millsim::Vec3;
using namespace millsim::dem;

constexpr double kL_m = 0.05, kR_m = 0.005, kSpeed_m_s = 1.0;

DemSystem make_system(const Balls& balls) {
  Material soft;  // a 4 µs step resolves its contact (t_c ≈ 40 µs at 2 m/s)
  soft.youngs_modulus_Pa = 5e8;
  soft.poisson_ratio = 0.3;
  soft.density_kg_m3 = 7800.0;
  const PairLaw law = make_pair_law(NormalLaw::hertz, RollingLaw::epsd, soft, soft,
                                    PairProperties{0.5, 0.4, 0.05, 0.3});
  DemSettings settings;
  settings.gravity_m_s2 = Vec3::Zero();
  settings.dt_s = 4e-6;
  settings.domain_lower_m = Vec3(-0.05, -0.05, 0.0);
  settings.domain_upper_m = Vec3(0.05, 0.05, kL_m);
  settings.period_z_m = kL_m;
  // A floor far below the balls, which they never reach (the system needs a wall).
  const double y = -0.04, h = 0.04;
  const millsim::geometry::TriangleMesh floor{
      "floor",
      {Vec3(-h, y, 0.0), Vec3(-h, y, kL_m), Vec3(h, y, kL_m), Vec3(h, y, 0.0)},
      {{0, 1, 2}, {0, 2, 3}}};
  return DemSystem(balls, law, law, {floor}, settings);
}

// Two balls 14 mm apart along z (a 4 mm gap) closing at 2 m/s, the first at z_a moving towards
// −z, the second at z_a − 14 mm (wrapped) towards +z, with a small offset in x for an oblique
// impact; after 5 ms, long after they have parted.
Balls run_pair(double z_a) {
  Balls b;
  const double z_b = std::fmod(z_a - 0.014 + kL_m, kL_m);
  b.add(Vec3(0.0, 0.0, z_a), kR_m, 7800.0, Vec3(0.0, 0.0, -kSpeed_m_s));
  b.add(Vec3(0.002, 0.0, z_b), kR_m, 7800.0, Vec3(0.0, 0.0, kSpeed_m_s));
  DemSystem dem = make_system(b);
  dem.initialise();
  for (int s = 0; s < 1250; ++s) dem.step(0.0, 0.0);
  return dem.balls();
}

TEST(Periodic, ACollisionAcrossTheSeamIsTheCollisionAwayFromIt) {
  const Balls across = run_pair(0.007);  // the pair straddles z = 0 = L
  const Balls middle = run_pair(0.032);  // the same pair in the middle of the slice
  for (std::size_t i = 0; i < 2; ++i) {
    // The same velocities to round-off (the positions differ by the shift of 25 mm).
    EXPECT_LT((across.velocity_m_s[i] - middle.velocity_m_s[i]).norm(), 1e-9 * kSpeed_m_s) << i;
    EXPECT_LT((across.omega_rad_s[i] - middle.omega_rad_s[i]).norm(), 1e-6) << i;
    EXPECT_GE(across.position_m[i].z(), 0.0);
    EXPECT_LT(across.position_m[i].z(), kL_m);
  }
  // They met: the normal velocities turned (restitution 0.5 of the closing speed along the line
  // of centres), and the momentum along z is zero as before.
  EXPECT_GT(across.velocity_m_s[0].z(), 0.0);
  EXPECT_LT(across.velocity_m_s[1].z(), 0.0);
  EXPECT_NEAR(across.velocity_m_s[0].z() + across.velocity_m_s[1].z(), 0.0, 1e-12);
  EXPECT_NEAR(across.velocity_m_s[0].x() + across.velocity_m_s[1].x(), 0.0, 1e-12);
}

TEST(Periodic, ABallCrossingTheSeamComesBackInAtTheOtherEnd) {
  Balls b;
  b.add(Vec3(0.0, 0.0, 0.002), kR_m, 7800.0, Vec3(0.0, 0.0, -kSpeed_m_s));
  DemSystem dem = make_system(b);
  dem.initialise();
  for (int s = 0; s < 1000; ++s) dem.step(0.0, 0.0);  // 4 ms: 4 mm, 2 mm past the seam
  EXPECT_NEAR(dem.balls().position_m[0].z(), kL_m - 0.002, 1e-12);
  EXPECT_EQ(dem.balls().velocity_m_s[0].z(), -kSpeed_m_s);
  // The move through the seam is 4 mm, not a slice length: no more rebuilds than 4 mm needs.
  EXPECT_LE(dem.neighbour_rebuilds(), 1 + static_cast<long long>(0.004 / (0.5 * 0.1 * kR_m)));
}

}  // namespace
