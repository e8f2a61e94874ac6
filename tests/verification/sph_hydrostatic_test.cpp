// Hydrostatic tank (cases/verification/sph-hydrostatic.toml; set-up, reference and gates in
// src/millsim/verification/sph_hydrostatic.cpp), with both kernels.
#include "../support/verification_case.hpp"

namespace millsim {
namespace {

TEST(SphHydrostatic, Tank2DWendland) {
  test::expect_verification_passes("sph-hydrostatic.toml", {"verification.kernel=wendland_c2"});
}
TEST(SphHydrostatic, Tank2DCubicSpline) {
  test::expect_verification_passes("sph-hydrostatic.toml", {"verification.kernel=cubic_spline"});
}

}  // namespace
}  // namespace millsim
