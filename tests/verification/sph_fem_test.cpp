// The pulp on the structure (cases/verification/sph-fem-plate.toml; set-up, reference and gates
// in src/millsim/verification/sph_fem_plate.cpp): an elastic plate under a water column.
#include "../support/verification_case.hpp"

namespace millsim {
namespace {

TEST(SphFem, ElasticPlateUnderWaterColumnDeflectsAsPlateTheory) {
  test::expect_verification_passes("sph-fem-plate.toml", {});
}

}  // namespace
}  // namespace millsim
