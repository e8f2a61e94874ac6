// The pulp in the mill: the outer boundary (shell, end walls) holds particles within
// pulp.boundary_penetration_limit, the lifters keep pulp.penetration_limit (docs/theory.md §13).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "millsim/config/config.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/sim/pulp.hpp"
#include "millsim/sim/scenario.hpp"

namespace {

using millsim::Vec3;

millsim::sim::Scenario water_mill() {
  return millsim::sim::build_scenario(millsim::config::parse_config(
      "", "case.toml",
      {"charge.enabled=false", "pulp.enabled=true", "pulp.dp_m=0.01", "pulp.fill_fraction=0.3",
       "mill.lifters.count=4", "mill.lifters.height_m=0.012", "mill.lifters.width_m=0.012",
       "mill.lifters.first_angle_deg=0"}));
}

}  // namespace

// Three particles moved by hand into the walls of the resting mill, then one step of 1 µs (the
// particles move by less than 1e-9 dp on their own): 0.8 dp behind the shell (between lifters)
// and 0.8 dp behind an end wall, both put back to 0.45 dp; 0.6 dp inside the lifter on the x
// axis (12 × 12 mm at dp = 10 mm: its centre), within the lifters' limit of 1 dp, left alone.
TEST(PulpModel, ShellAndEndWallsHoldParticlesWithinTheBoundaryLimitLiftersKeepTheirs) {
  const millsim::sim::Scenario s = water_mill();
  ASSERT_DOUBLE_EQ(s.pulp.boundary_penetration_limit, 0.45);
  ASSERT_DOUBLE_EQ(s.pulp.settings.penetration_limit, 1.0);
  millsim::sim::PulpModel pulp(s, 0.0);
  const double R = s.mill_radius_m(), L = s.drum.length_m, dp = s.pulp.settings.dp_m;
  auto& fluid = pulp.mutable_system().mutable_fluid();
  auto& x = fluid.position_m;
  ASSERT_GE(x.size(), 3u);
  const double c = std::cos(-millsim::kPi / 4.0), sn = std::sin(-millsim::kPi / 4.0);
  const Vec3 behind_shell((R + 0.8 * dp) * c, (R + 0.8 * dp) * sn, 0.5 * L);
  const Vec3 behind_end_wall(0.5 * R * c, 0.5 * R * sn, -0.8 * dp);
  const Vec3 in_lifter(R - 0.006, 0.0, 0.5 * L);
  x[0] = behind_shell;
  x[1] = behind_end_wall;
  x[2] = in_lifter;
  const std::vector<std::int64_t> ids{fluid.id[0], fluid.id[1], fluid.id[2]};
  pulp.initialise(0.0, 0.0);
  pulp.step(1e-6, 0.0, 0.0);
  // The fluid is re-sorted by cell when its lists are built: find the three by id.
  const auto& moved = pulp.system().fluid();
  Vec3 after[3];
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t i = 0; i < moved.size(); ++i)
      if (moved.id[i] == ids[k]) after[k] = moved.position_m[i];
  // The shell is faceted (1° facets): its triangle lies inside the circle by at most
  // R (1 − cos 0.5°) = 5.7e-6 m = 5.7e-4 dp.
  const double depth_shell = std::hypot(after[0][0], after[0][1]) - R;
  EXPECT_NEAR(depth_shell / dp, 0.45, 1e-3);
  EXPECT_NEAR(-after[1][2] / dp, 0.45, 1e-9);
  EXPECT_NEAR((after[2] - in_lifter).norm() / dp, 0.0, 1e-6);
  EXPECT_EQ(pulp.system().wall_corrections(), 2);
  EXPECT_EQ(pulp.leaked(), 0u);
}

// Under a lifter a particle behind the shell is deeper behind the lifter (inside its sides'
// lower edges) than behind the shell, and the deepest surface sets the limit. A particle 0.75 dp
// beyond the shell's radius under the middle of a 12 mm lifter at dp = 10 mm is 0.96 dp from the
// lifter's lower edges, within the lifters' limit of 1 dp, so no triangle corrects it
// (docs/theory.md sec. 13 has the wet-quick run that showed it). The mill's outer radial bound puts
// it back to the boundary limit, 0.45 dp beyond the radius, at its angle, and the nearest mill
// triangle, the shell's, takes its outward momentum radially.
TEST(PulpModel, OuterBoundHoldsParticlesUnderALifter) {
  const millsim::sim::Scenario s = water_mill();
  millsim::sim::PulpModel pulp(s, 0.0);
  const double R = s.mill_radius_m(), L = s.drum.length_m, dp = s.pulp.settings.dp_m;
  auto& fluid = pulp.mutable_system().mutable_fluid();
  ASSERT_GE(fluid.size(), 1u);
  const Vec3 under_lifter(R + 0.75 * dp, 0.0, 0.5 * L);  // the lifter on the x axis
  fluid.position_m[0] = under_lifter;
  fluid.velocity_m_s[0] = Vec3(0.2, 0.0, 0.0);
  const std::int64_t id = fluid.id[0];
  pulp.initialise(0.0, 0.0);
  const double dt = 1e-6;
  pulp.step(dt, 0.0, 0.0);
  const auto& after = pulp.system().fluid();
  std::size_t k = after.size();
  for (std::size_t i = 0; i < after.size(); ++i)
    if (after.id[i] == id) k = i;
  ASSERT_LT(k, after.size());
  const Vec3& x = after.position_m[k];
  EXPECT_NEAR((std::hypot(x[0], x[1]) - R) / dp, 0.45, 1e-6);
  EXPECT_NEAR(x[1] / dp, 0.0, 1e-6);
  EXPECT_NEAR(x[2] / dp, 0.5 * L / dp, 1e-6);
  EXPECT_NEAR(after.velocity_m_s[k][0], 0.0, 1e-3);
  ASSERT_EQ(pulp.system().last_wall_corrections().size(), 1u);
  const auto& g = pulp.system().last_wall_corrections()[0];
  ASSERT_GE(g.surface, 0);
  EXPECT_EQ(pulp.mill_surfaces()[static_cast<std::size_t>(g.surface)]->name, "shell");
  EXPECT_GT(g.force_N[0], 0.0);
  EXPECT_NEAR(g.force_N[1], 0.0, 1e-9 * g.force_N[0]);
  EXPECT_EQ(pulp.leaked(), 0u);
}
