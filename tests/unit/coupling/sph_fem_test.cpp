#include "millsim/coupling/sph_fem.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/geometry/box.hpp"
#include "millsim/sph/lattice.hpp"
#include "millsim/sph/system.hpp"

namespace millsim::coupling {
namespace {

Mat3 rot_z(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

// A square of 2 x 2 quads in the plane z = 0.05 at radius 0.1 .. 0.2 on the x axis (a piece of
// "lining" in the mill's frame), as a surface at drive angle `angle` with its nodes displaced by
// `u` (mill frame).
geometry::Surface piece(double angle, const Vec3& u = Vec3::Zero()) {
  geometry::Surface s;
  for (int j = 0; j <= 2; ++j)
    for (int i = 0; i <= 2; ++i)
      s.nodes_m.push_back(rot_z(angle) * (Vec3(0.1 + 0.05 * i, 0.05 * j, 0.05) + u));
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const Index a = 3 * j + i;
      s.triangles.push_back({a, a + 1, a + 4});
      s.triangles.push_back({a, a + 4, a + 3});
    }
  s.velocities_m_s.assign(s.nodes_m.size(), Vec3::Zero());
  s.clear_forces();
  return s;
}

TEST(SphFemCoupling, WallMovesWithTheDriveExactlyAndTheDeformationAtItsMeanRate) {
  const double omega = 6.0, dt = 1e-4;
  SphFemCoupling c(piece(0.3), 0.3, omega, 0);
  // Rigid rotation over one SPH step: velocities ω e_z × x, accelerations −ω² x⊥.
  c.move_wall(piece(0.3 + omega * dt), 0.3 + omega * dt, omega, dt);
  const geometry::Surface& w = c.wall();
  for (std::size_t i = 0; i < w.nodes_m.size(); ++i) {
    const Vec3& x = w.nodes_m[i];
    EXPECT_LT((w.velocities_m_s[i] - omega * Vec3::UnitZ().cross(x)).norm(), 1e-12);
    EXPECT_LT((w.accelerations_m_s2[i] + omega * omega * Vec3(x[0], x[1], 0.0)).norm(), 1e-9);
  }
  // A deformation u over the next step adds R(θ) u / Δt, and a speed-up adds ω̇ e_z × x to the
  // acceleration (not the deformation's).
  const Vec3 u(1e-6, -2e-6, 0.5e-6);
  const double a1 = 0.3 + 2.0 * omega * dt, omega1 = omega + 0.01;
  c.move_wall(piece(a1, u), a1, omega1, dt);
  for (std::size_t i = 0; i < w.nodes_m.size(); ++i) {
    const Vec3& x = w.nodes_m[i];
    const Vec3 v = omega1 * Vec3::UnitZ().cross(x) + rot_z(a1) * u / dt;
    EXPECT_LT((w.velocities_m_s[i] - v).norm(), 1e-9 * v.norm());
    const Vec3 a = 0.01 / dt * Vec3::UnitZ().cross(x) - omega1 * omega1 * Vec3(x[0], x[1], 0.0);
    EXPECT_LT((w.accelerations_m_s2[i] - a).norm(), 1e-9 * a.norm());
  }
}

// Liquid at rest on a plate (the coupling's surface) in a closed box: the load gathered is the
// fluid's force on the plate's nodes, and the kick hands its impulse to the structure in one
// structure step, with its work.
TEST(SphFemCoupling, KickCarriesTheFluidsLoadOnTheNodesAsOneImpulse) {
  const double dp = 0.01, L = 0.1;
  geometry::Surface plate = geometry::surface_at_rest(
      geometry::rectangle(Vec3(-0.02, 0.0, -0.02), Vec3(0.0, 0.0, L + 0.04),
                          Vec3(L + 0.04, 0.0, 0.0), "plate"));
  SphFemCoupling c(plate, 0.0, 0.0, 0);
  const geometry::Surface tank = geometry::surface_at_rest(
      geometry::closed_box(Vec3(0.0, -0.05, 0.0), Vec3(L, 0.1, L), "tank"));
  sph::SphSettings st;
  st.dp_m = dp;
  st.eos.c0_m_s = 10.0;
  const std::vector<const geometry::Surface*> surfaces{&c.wall(), &tank};
  sph::LatticeSpec ls;
  ls.dp_m = dp;
  ls.wall_depth_m = st.support_m();
  ls.seed_m = Vec3(0.5 * L + 0.5 * dp, 0.5 * dp, 0.5 * L + 0.5 * dp);
  sph::Lattice lattice = sph::build_lattice(surfaces, ls);
  const std::vector<Vec3> pts =
      sph::fill_to_volume(lattice.fluid_points_m, lattice.cell_volume, 0.04 * L * L, st.gravity_m_s2);
  st.domain_lower_m = Vec3::Constant(-0.1);
  st.domain_upper_m = Vec3::Constant(0.2);
  sph::SphSystem sph(sph::fluid_at_rest(pts, lattice.cell_volume, st.eos, st.gravity_m_s2, dp),
                     std::move(lattice.walls), surfaces, st);
  sph.initialise();
  c.gather(sph);
  // The load on the nodes is what the fluid puts on the plate; the fluid rests on it (and a
  // little on the tank's side walls): about its weight, downwards.
  EXPECT_LT((c.total_force_N() - sph.surface_loads()[0].force_N).norm(), 1e-12);
  const double weight = sph.total_mass_kg() * 9.80665;
  EXPECT_NEAR(-c.total_force_N()[1] / weight, 1.0, 0.1);

  // The kick: kick_s / dt_fe times the load, added to what is on the nodes already.
  geometry::Surface structure = plate;
  structure.forces_N.assign(structure.nodes_m.size(), Vec3(0.0, 1.0, 0.0));
  const double kick = 2e-4, dt_fe = 1e-6;
  c.apply_kick(structure, kick, dt_fe);
  for (std::size_t i = 0; i < structure.nodes_m.size(); ++i)
    EXPECT_LT((structure.forces_N[i] - Vec3(0.0, 1.0, 0.0) - kick / dt_fe * c.held_load_N()[i])
                  .norm(),
              1e-9 * (1.0 + c.held_load_N()[i].norm() * kick / dt_fe));
  // Its work with the velocities across the kick step: kick F · ½ (v_before + v_after).
  for (auto& v : structure.velocities_m_s) v = Vec3(0.0, -0.02, 0.0);
  c.book_kick(structure, kick);
  EXPECT_NEAR(c.work_on_structure_J(), kick * c.total_force_N()[1] * -0.01, 1e-15);
}

TEST(SphFemCoupling, RestoreRefusesAStateOfAnotherSurface) {
  SphFemCoupling c(piece(0.0), 0.0, 0.0, 0);
  SphFemState s = c.state();
  s.wall_m.pop_back();
  EXPECT_THROW(c.restore(s), Error);
  // And a state of its own restores exactly.
  SphFemState own = c.state();
  own.work_on_structure_J = 3.5;
  c.restore(own);
  EXPECT_EQ(c.work_on_structure_J(), 3.5);
}

}  // namespace
}  // namespace millsim::coupling
