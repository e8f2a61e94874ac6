// Plane Poiseuille flow from rest (cases/verification/sph-poiseuille.toml; set-up, reference and
// gates in src/millsim/verification/sph_poiseuille.cpp).
#include "../support/verification_case.hpp"

namespace millsim {
namespace {

TEST(SphPoiseuille, StartFromRestMorris1997) {
  test::expect_verification_passes("sph-poiseuille.toml");
}

}  // namespace
}  // namespace millsim
