// Head-on impacts with the `tsuji` normal law (Hertz spring, damping of Tsuji et al. 1992 with the
// coefficient from LAMMPS' polynomial fit): two equal balls, and a ball on a plane, realise the
// target restitution from 0.3 to 0.95 at two impact speeds a decade apart (the damping
// η = α √(m* k_n) with k_n ∝ δ^(1/2) makes e independent of the speed; docs/theory.md sec. 1).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "../support/record_check.hpp"
#include "dem_impact.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/system.hpp"

namespace {

using millsim::Vec3;
using namespace millsim::dem;
using namespace millsim::dem::testing;

constexpr double kRadius_m = 0.01;
constexpr double kStepsPerContact = 200.0;
constexpr double kApproachSteps = 5.0;
// The fit is within 0.2 % of the exact restitution of the unclipped collision over 0.3..0.95
// (tests/unit/dem/contact_law_registry_test.cpp); velocity Verlet with the damping at the
// half-step velocity adds a first-order error of at most ~0.5 % at t_c/200 (dem_restitution_test:
// -0.57 % at e = 0.1, less at higher e). 1 % covers both (measured: -0.19 % at e = 0.3, +0.12 % at
// 0.95, the same to 1e-5 at both speeds).
constexpr double kTolerance = 0.01;

Material steel() {
  return material("steel", 2.0e11, 0.30, 7800.0);
}

double binary_restitution(const PairLaw& law, double speed_m_s) {
  return head_on_restitution(law, steel(), kRadius_m, speed_m_s, kStepsPerContact);
}

double wall_restitution(const PairLaw& law, double speed_m_s) {
  const Material m = steel();
  const double mass = sphere_mass_kg(m, kRadius_m);
  const double dt = contact_time_s(law, kRadius_m, mass, speed_m_s) / kStepsPerContact;
  Balls balls;
  balls.add(Vec3(0.0, kRadius_m + speed_m_s * kApproachSteps * dt, 0.0), kRadius_m, m.density_kg_m3,
            Vec3(0.0, -speed_m_s, 0.0));
  DemSystem system(balls, law, law, {floor_plane(0.05)}, settings_without_gravity(dt, 0.1));
  system.set_wall_motion(0.0, 0.0);
  system.initialise();
  const ImpactRecord rec =
      run_impact(system, floor_overlap_m, 50 * static_cast<long>(kStepsPerContact));
  EXPECT_TRUE(rec.separated);
  return system.balls().velocity_m_s[0].y() / speed_m_s;
}

void check(const char* what, double (*restitution)(const PairLaw&, double)) {
  const ScopedThreadCount serial(1);
  const Material m = steel();
  for (double e : {0.3, 0.5, 0.7, 0.9, 0.95}) {
    const PairLaw law =
        make_pair_law(NormalLaw::tsuji, RollingLaw::none, m, m, PairProperties{e, 0.3, 0.0, 0.0});
    for (double speed : {0.5, 5.0}) {
      const double measured = restitution(law, speed);
      std::printf("[tsuji] %-6s e_in %.2f  v %.1f m/s  e_out %.5f (%+.2e)\n", what, e, speed,
                  measured, measured / e - 1.0);
      millsim::test::expect_relative(
          {std::string("tsuji ") + what + " e = " + std::to_string(e).substr(0, 4) + " at " +
               std::to_string(speed).substr(0, 3) + " m/s: restitution",
           "", "the input e (Tsuji et al. 1992 damping, LAMMPS fit)"},
          measured, e, kTolerance);
    }
  }
}

TEST(DemTsuji, BinaryImpactRealisesTheTargetRestitutionAtAnySpeed) {
  check("binary", binary_restitution);
}

TEST(DemTsuji, BallOnWallRealisesTheTargetRestitutionAtAnySpeed) {
  check("wall", wall_restitution);
}

}  // namespace
