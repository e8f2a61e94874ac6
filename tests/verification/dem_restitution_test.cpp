// Binary head-on collisions with damping: the realised coefficient of restitution equals the input
// for the Hertz and the linear normal law, at two impact speeds a decade apart (speed independence;
// Tsuji et al. 1992 for the Hertz form of the damping, benchmarks.md "Restitution and damping").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../support/record_check.hpp"
#include "dem_impact.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/system.hpp"

namespace {

using millsim::Vec3;
using namespace millsim::dem;
using namespace millsim::dem::testing;

constexpr double kRadius_m = 0.01;
constexpr double kLinearStiffness_N_m = 1e7;  // δ_max = v √(m*/k) = 2 % of R at 5 m/s
constexpr double kStepsPerContact = 200.0;
// The damping is the exact inverse of e(α) for either law, so only the time integration separates
// the run from the input: velocity Verlet evaluates the damping with the half-step velocity, an
// error of first order in dt that grows with the damping (at t_c/200: -0.57 % Hertz, +0.55 %
// linear at e = 0.1; it halves with dt). 1 % is the requirement.
constexpr double kTolerance = 0.01;

Material steel() {
  return material("steel", 2.0e11, 0.30, 7800.0);
}

void check_law(NormalLaw normal, double stiffness_N_m) {
  const ScopedThreadCount serial(1);
  const Material m = steel();
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    const PairLaw law = make_pair_law(normal, RollingLaw::none, m, m,
                                      PairProperties{e, 0.3, 0.0, 0.0}, stiffness_N_m);
    for (double speed : {0.5, 5.0}) {
      const double measured = head_on_restitution(law, m, kRadius_m, speed, kStepsPerContact);
      std::printf("[restitution] %-6s e_in %.1f  v %.1f m/s  e_out %.5f (%+.2e)\n",
                  to_string(normal).c_str(), e, speed, measured, measured / e - 1.0);
      const std::string source = "the input e (Tsuji et al. 1992 damping; benchmarks.md)";
      millsim::test::expect_relative(
          {to_string(normal) + " e = " + std::to_string(e).substr(0, 3) + " at " +
               std::to_string(speed).substr(0, 3) + " m/s: restitution",
           "", source},
          measured, e, kTolerance);
    }
  }
}

TEST(DemRestitution, HertzLawRealisesInputAtAnySpeed) {
  check_law(NormalLaw::hertz, 0.0);
}

TEST(DemRestitution, LinearLawRealisesInputAtAnySpeed) {
  check_law(NormalLaw::linear, kLinearStiffness_N_m);
}

}  // namespace
