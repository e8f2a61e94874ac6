// Dam break, Martin & Moyce (1952) n² = 2, in 2-D and 3-D (cases/verification/sph-dam-break-*.toml;
// set-up, reference and gates in src/millsim/verification/sph_dam_break.cpp).
#include "../support/verification_case.hpp"

namespace millsim {
namespace {

TEST(SphDamBreak, MartinMoyce2D) {
  test::expect_verification_passes("sph-dam-break-2d.toml");
}
TEST(SphDamBreak, MartinMoyce3DChannel) {
  test::expect_verification_passes("sph-dam-break-3d.toml");
}

}  // namespace
}  // namespace millsim
