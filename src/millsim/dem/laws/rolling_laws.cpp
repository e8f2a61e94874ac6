// Rolling laws `epsd` (elastic-plastic spring-dashpot, Ai, Chen, Rotter & Ooi 2011, model C) and
// `none` (evaluated in evaluate_contact).
#include <cmath>
#include <limits>

#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/contact_law_registry.hpp"

namespace millsim::dem::laws {

namespace {

// k_r = 2.25 μ_r² R*² k_n (Ai et al. 2011 eq. 16) on the inertia 1.4 m* R*², damped at the
// ratio η_r of its critical value.
double epsd_stable_dt_fraction(const PairLaw& law, double omega_tc) {
  if (!(law.props.rolling_friction > 0.0)) return std::numeric_limits<double>::infinity();
  const double rolling_omega = std::sqrt(2.25 / 1.4) * law.props.rolling_friction;
  return stable_omega_dt(law.props.rolling_damping) / (omega_tc * rolling_omega);
}

double no_spring(const PairLaw&, double) {
  return std::numeric_limits<double>::infinity();
}

}  // namespace

extern const RollingLawSpec kRollingEpsd;
const RollingLawSpec kRollingEpsd{
    RollingLaw::epsd,
    "epsd",
    "elastic-plastic spring-dashpot (Ai et al. 2011)",
    "the pair's rolling_friction and rolling_damping",
    epsd_stable_dt_fraction,
};

extern const RollingLawSpec kRollingNone;
const RollingLawSpec kRollingNone{
    RollingLaw::none, "none", "no rolling resistance", "-", no_spring,
};

}  // namespace millsim::dem::laws
