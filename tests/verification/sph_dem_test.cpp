// Pulp and balls (cases/verification/sph-dem-*.toml; set-ups, references and gates in
// src/millsim/verification/sph_dem_*.cpp): buoyancy of a ball held fixed, the depth of a
// floating ball, the momentum of a ball and the fluid together, and the Stokes-regime trend of a
// settling sphere (the CI version of the ten Cate et al. 2002 validation,
// scripts/validate_settling_sphere.sh).
#include "../support/verification_case.hpp"

namespace millsim {
namespace {

TEST(SphDem, BuoyancyOfABallHeldInLiquid) {
  test::expect_verification_passes("sph-dem-buoyancy.toml", {});
}
TEST(SphDem, LightBallFloatsAtArchimedesDepth) {
  test::expect_verification_passes("sph-dem-floating.toml", {});
}
TEST(SphDem, BallAndFluidMomentumConserved) {
  test::expect_verification_passes("sph-dem-momentum.toml", {});
}
TEST(SphDem, SettlingSpeedDoublesWithWeightInStokesRegime) {
  test::expect_verification_passes("sph-dem-settling.toml", {});
}

}  // namespace
}  // namespace millsim
