// The keys of a verification scenario that several cases read (docs/verification-reference.md).
#pragma once

#include "millsim/config/config.hpp"
#include "millsim/sph/kernel.hpp"

namespace millsim::verification {

int refine_from(const config::Config& cfg);     // verification.refine
int dimension_from(const config::Config& cfg);  // verification.dimension
// verification.ball_spacings times verification.refine: spacings across the ball.
double ball_spacings_from(const config::Config& cfg);
sph::KernelType kernel_from(const config::Config& cfg);  // verification.kernel

}  // namespace millsim::verification
