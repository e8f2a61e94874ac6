// FeSystem: instability diagnosis, exact restart from its state, momentum of a free body.
#include <gtest/gtest.h>

#include <cmath>

#include "../../support/fem_box.hpp"
#include "millsim/core/error.hpp"
#include "millsim/fem/system.hpp"

namespace millsim {
namespace {

fem::FeSystem free_block(fem::FeSettings settings = {}) {
  test::Box box = test::box_mesh(4, 2, 2, Vec3(0.2, 0.1, 0.1));
  settings.gravity_m_s2 = Vec3::Zero();
  const fem::Material steel;
  return fem::FeSystem(box.mesh, steel, steel, settings);
}

TEST(FeSystem, CrushedElementStopsWithADiagnosis) {
  fem::FeSystem fe = free_block();
  // A point load of 1e12 N on one corner: the corner passes through its element.
  fe.applied_load_N[0] = Vec3(1e12, 1e12, 1e12);
  try {
    for (int s = 0; s < 200; ++s) fe.step(fe.stable_dt_s(), 0.0, 0.0);
    FAIL() << "no instability reported";
  } catch (const InstabilityError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("inverted"), std::string::npos) << what;
    EXPECT_NE(what.find("{fem.dt_fraction}"), std::string::npos) << what;
  }
}

TEST(FeSystem, NonFiniteLoadStopsWithADiagnosis) {
  fem::FeSystem fe = free_block();
  fe.applied_load_N[3] = Vec3(std::nan(""), 0, 0);
  try {
    fe.step(fe.stable_dt_s(), 0.0, 0.0);
    FAIL() << "no instability reported";
  } catch (const InstabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
  }
}

TEST(FeSystem, StepBeyondTheStabilityLimitIsRefusedWhenChecked) {
  fem::FeSettings s;
  s.check_interval_steps = 1;
  fem::FeSystem fe = free_block(s);
  // Twice the guaranteed stable step (the reference step is dt_fraction = 0.9 of 2 / omega).
  EXPECT_THROW(fe.step(2.5 * fe.stable_dt_s(), 0.0, 0.0), InstabilityError);
}

TEST(FeSystem, RestoredStateContinuesBitForBit) {
  fem::FeSystem a = free_block();
  a.applied_load_N[5] = Vec3(0, 1e5, 0);
  const double dt = a.stable_dt_s();
  for (int s = 0; s < 50; ++s) a.step(dt, 0.0, 0.0);
  fem::FeSystem b = free_block();
  b.applied_load_N = a.applied_load_N;
  b.restore(a.state());
  for (int s = 0; s < 50; ++s) {
    a.step(dt, 0.0, 0.0);
    b.step(dt, 0.0, 0.0);
  }
  for (std::size_t n = 0; n < a.node_count(); ++n) {
    EXPECT_EQ(a.positions_m()[n], b.positions_m()[n]);
    EXPECT_EQ(a.velocities_m_s()[n], b.velocities_m_s()[n]);
  }
  EXPECT_EQ(a.energy().strain_J, b.energy().strain_J);
}

TEST(FeSystem, FreeBodyKeepsZeroMomentumAndTheLoadsImpulse) {
  // Internal forces sum to zero, so a load pair that cancels leaves the momentum at zero while
  // the block vibrates; a net load F for time T gives momentum F T.
  fem::FeSystem fe = free_block();
  fe.applied_load_N[0] = Vec3(1e4, 2e3, 0);
  fe.applied_load_N[fe.node_count() - 1] = Vec3(-1e4, -2e3, 0);
  const double dt = fe.stable_dt_s();
  auto momentum = [&] {
    Vec3 p = Vec3::Zero();
    for (std::size_t n = 0; n < fe.node_count(); ++n)
      p += fe.nodal_mass_kg()[n] * fe.velocities_m_s()[n];
    return p;
  };
  for (int s = 0; s < 300; ++s) fe.step(dt, 0.0, 0.0);
  EXPECT_LT(momentum().norm(), 1e-12 * 1e4 * 300 * dt);
  fe.applied_load_N[fe.node_count() - 1].setZero();
  for (int s = 0; s < 300; ++s) fe.step(dt, 0.0, 0.0);
  EXPECT_NEAR((momentum() - Vec3(1e4, 2e3, 0) * 300 * dt).norm(), 0.0, 1e-9 * 1e4 * 300 * dt);
}

// Symmetry planes normal to the axis ("axial_symmetry"): their nodes keep their axial
// coordinate whatever the load, the other directions move freely; the symmetry faces are no
// contact surface; a face off a plane z = const is refused.
TEST(FeSystem, AxialSymmetryPlanesHoldTheAxialCoordinate) {
  test::Box box = test::box_mesh(4, 2, 1, Vec3(0.2, 0.1, 0.05));
  auto& sets = box.mesh.face_sets;
  sets[fem::kDrivenSet] = sets["x0"];
  sets[fem::kAxialSymmetrySet] = sets["z0"];
  sets[fem::kAxialSymmetrySet].insert(sets[fem::kAxialSymmetrySet].end(), sets["z1"].begin(),
                                      sets["z1"].end());
  fem::FeSettings settings;
  settings.gravity_m_s2 = Vec3::Zero();
  const fem::Material steel;
  fem::FeSystem fe(box.mesh, steel, steel, settings);
  fe.initialise(0.0, 0.0);
  for (Index n : test::nodes_on_plane(box.mesh, 0, 0.2)) fe.applied_load_N[n] = Vec3(0.0, -1e5, 3e5);
  for (int s = 0; s < 300; ++s) fe.step(fe.stable_dt_s(), 0.0, 0.0);
  double sag = 0.0;
  for (std::size_t n = 0; n < fe.node_count(); ++n) {
    EXPECT_EQ(fe.positions_m()[n].z(), box.mesh.nodes_m[n].z()) << n;
    EXPECT_EQ(fe.velocities_m_s()[n].z(), 0.0) << n;
    sag = std::max(sag, box.mesh.nodes_m[n].y() - fe.positions_m()[n].y());
  }
  EXPECT_GT(sag, 1e-7);  // the load bends it in the plane
  // The contact surface: the free boundary less the driven and the symmetry faces (y0, y1, x1).
  EXPECT_EQ(fe.contact_surface().triangle_count(), 2u * (4 + 4 + 2));

  box.mesh.face_sets[fem::kAxialSymmetrySet] = sets["x1"];  // planes x = const: not allowed
  EXPECT_THROW(fem::FeSystem(box.mesh, steel, steel, settings), Error);
}

}  // namespace
}  // namespace millsim
