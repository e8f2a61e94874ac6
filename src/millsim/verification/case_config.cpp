// The keys of a verification scenario that several cases read.
#include "millsim/verification/case_config.hpp"

namespace millsim::verification {

int refine_from(const config::Config& cfg) {
  return static_cast<int>(cfg.integer("verification.refine"));
}

int dimension_from(const config::Config& cfg) {
  return static_cast<int>(cfg.integer("verification.dimension"));
}

double ball_spacings_from(const config::Config& cfg) {
  return cfg.real("verification.ball_spacings") * refine_from(cfg);
}

sph::KernelType kernel_from(const config::Config& cfg) {
  return cfg.string("verification.kernel") == "cubic_spline" ? sph::KernelType::cubic_spline
                                                             : sph::KernelType::wendland_c2;
}

}  // namespace millsim::verification
