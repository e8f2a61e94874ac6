// Tangential law `mindlin`: Mindlin's (1949) no-slip spring with history, a Coulomb limit and
// optional viscous damping with the normal law's α (evaluated in evaluate_contact).
#include <cmath>

#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/contact_law_registry.hpp"

namespace millsim::dem::laws {

namespace {

// The spring without slip: k_t = r k_n (r = 4G*/E* for the Hertz spring, 2(1−ν)/(2−ν) for the
// linear one) on the mass (2/7) m*, damped by α √(m* k_t).
double mindlin_stable_dt_fraction(const PairLaw& law, double omega_tc) {
  const double r = law.spring == NormalSpring::hertz
                       ? 4.0 * law.elastic.G_star_Pa / law.elastic.E_star_Pa
                       : law.linear_tangential_ratio;
  const double tangential_omega = std::sqrt(r / kTangentialMassRatio);
  const double zeta_t =
      law.tangential_damping ? 0.5 * law.damping_alpha / std::sqrt(kTangentialMassRatio) : 0.0;
  return stable_omega_dt(zeta_t) / (omega_tc * tangential_omega);
}

// ω² = k_t / ((2/7) m*), ζ = α √(7/8) with damping: the weight on k_t / m* includes the 7/2.
double mindlin_stability_weight(const PairLaw& law) {
  return 3.5 *
         stability_weight(law.tangential_damping ? law.damping_alpha * std::sqrt(7.0 / 8.0) : 0.0);
}

}  // namespace

extern const TangentialLawSpec kTangentialMindlin;
const TangentialLawSpec kTangentialMindlin{
    TangentialLaw::mindlin,
    "mindlin",
    "Mindlin no-slip spring with history and a Coulomb limit",
    "the pair's sliding_friction; contact.tangential_damping",
    mindlin_stable_dt_fraction,
    mindlin_stability_weight,
};

}  // namespace millsim::dem::laws
