// The DEM stops with a diagnosis, never with NaNs: a non-finite state (injected here: no valid
// scenario reaches one, the other checks stop a run first), a ball outside the walls, a contact
// stiffer than the time step can integrate; each names the ball, the time and what to change.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "millsim/core/error.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/system.hpp"

namespace {

using millsim::InstabilityError;
using millsim::Vec3;
using namespace millsim::dem;

PairLaw steel() {
  const Material m;  // steel: 7800 kg/m³, 200 GPa, 0.3
  PairProperties p;
  p.restitution = 0.5;
  p.sliding_friction = 0.3;
  return make_pair_law(NormalLaw::hertz, RollingLaw::none, m, m, p);
}

// Two balls resting side by side on a floor y = 0, inside a cylinder of radius 0.1 m.
DemSystem two_balls(double dt_s) {
  Balls b;
  b.add(Vec3(0.0, 0.01, 0.05), 0.01, 7800.0);
  b.add(Vec3(0.03, 0.01, 0.05), 0.01, 7800.0);
  millsim::geometry::TriangleMesh floor{
      "floor",
      {Vec3(-0.1, 0, 0), Vec3(-0.1, 0, 0.1), Vec3(0.1, 0, 0.1), Vec3(0.1, 0, 0)},
      {{0, 1, 2}, {0, 2, 3}}};
  DemSettings s;
  s.dt_s = dt_s;
  s.domain_lower_m = Vec3(-0.2, -0.2, -0.2);
  s.domain_upper_m = Vec3(0.2, 0.2, 0.3);
  s.containment_radius_m = 0.1;
  s.containment_z_min_m = 0.0;
  s.containment_z_max_m = 0.1;
  DemSystem dem(std::move(b), steel(), steel(), {floor}, s);
  dem.set_wall_motion(0.0, 0.0);
  dem.initialise();
  return dem;
}

std::string failure_of(DemSystem& dem, int steps) {
  try {
    for (int i = 0; i < steps; ++i) dem.step(0.0, 0.0);
  } catch (const InstabilityError& e) {
    return e.what();
  }
  return "(no failure)";
}

TEST(Instability, ANonFiniteVelocityIsNamedBeforeItSpreads) {
  DemSystem dem = two_balls(1e-6);
  dem.step(0.0, 0.0);
  dem.mutable_balls().velocity_m_s[1].x() = std::numeric_limits<double>::quiet_NaN();
  const std::string msg = failure_of(dem, 1);
  EXPECT_NE(msg.find("non-finite"), std::string::npos) << msg;
  EXPECT_NE(msg.find("ball 1 "), std::string::npos) << msg;
  EXPECT_NE(msg.find("t = 2e-06 s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("{dem.dt_fraction}"), std::string::npos) << msg;
}

TEST(Instability, AnInfiniteAngularVelocityIsNamed) {
  DemSystem dem = two_balls(1e-6);
  dem.mutable_balls().omega_rad_s[0].z() = std::numeric_limits<double>::infinity();
  const std::string msg = failure_of(dem, 1);
  EXPECT_NE(msg.find("non-finite"), std::string::npos) << msg;
  EXPECT_NE(msg.find("ball 0 "), std::string::npos) << msg;
}

TEST(Instability, ABallOutsideTheWallsHasLeftTheMill) {
  DemSystem dem = two_balls(1e-6);
  dem.mutable_balls().position_m[0] = Vec3(0.0, -0.12, 0.05);  // below the floor, past the shell
  const std::string msg = failure_of(dem, 1);
  EXPECT_NE(msg.find("ball left the mill"), std::string::npos) << msg;
  EXPECT_NE(msg.find("through the shell"), std::string::npos) << msg;

  DemSystem dem2 = two_balls(1e-6);
  dem2.mutable_balls().position_m[1] = Vec3(0.03, 0.01, 0.115);
  const std::string msg2 = failure_of(dem2, 1);
  EXPECT_NE(msg2.find("through an end wall"), std::string::npos) << msg2;
}

TEST(Instability, AStepTooLongForTheContactStiffnessIsRefused) {
  // Two 20 mm steel balls colliding at 4 m/s. Hertz: k_n = 2 E* a, a = sqrt(R* δ); at the peak
  // overlap δ_max = (15 m* v² / (16 E* sqrt(R*)))^(2/5) = 6.3e-5 m, k_n/m* = (8.7e4 rad/s)²
  // (E* = 110 GPa, R* = 5 mm, m* = 16.3 g): the undamped normal spring alone needs
  // dt < 2/ω = 2.3e-5 s (contact time 4.6e-5 s); the damped tangential spring, stiffer on its
  // (2/7) m*, needs less. A 2.1e-5 s step is past the limit; a 5e-7 s step is far inside it.
  for (double dt : {5e-7, 2.1e-5}) {
    DemSystem dem = two_balls(dt);
    dem.mutable_balls().velocity_m_s[0] = Vec3(2.0, 0.0, 0.0);
    dem.mutable_balls().velocity_m_s[1] = Vec3(-2.0, 0.0, 0.0);
    const int steps = static_cast<int>(std::ceil(0.006 / dt));
    const std::string msg = failure_of(dem, steps);
    if (dt < 1e-6) {
      EXPECT_EQ(msg, "(no failure)");
    } else {
      EXPECT_NE(msg.find("time step beyond the stability limit"), std::string::npos) << msg;
      EXPECT_NE(msg.find("{dem.reference_speed_m_s}"), std::string::npos) << msg;
    }
  }
}

}  // namespace
