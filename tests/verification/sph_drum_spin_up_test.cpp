// Spin-up of a filled drum (cases/verification/sph-drum-spin-up.toml; set-up, series solution and
// gates in src/millsim/verification/sph_drum_spin_up.cpp).
#include "../support/verification_case.hpp"

namespace millsim {
namespace {

TEST(SphDrumSpinUp, FilledDrumReachesRigidRotation) {
  test::expect_verification_passes("sph-drum-spin-up.toml");
}

}  // namespace
}  // namespace millsim
