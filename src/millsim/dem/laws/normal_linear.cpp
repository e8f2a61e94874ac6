// Normal law `linear`: a linear spring k δ with viscous damping whose α is the exact inverse of
// the restitution of the clipped, damped linear collision (contact_law.hpp).
#include <string>

#include "millsim/core/error.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/contact_law_registry.hpp"

namespace millsim::dem::laws {

namespace {

void check_linear(const PairLaw& law) {
  if (!(law.linear_stiffness_N_m > 0.0))
    throw InputError("contact.linear_stiffness_N_m", std::to_string(law.linear_stiffness_N_m),
                     "a positive stiffness for the linear normal law");
}

}  // namespace

extern const NormalLawSpec kNormalLinear;
const NormalLawSpec kNormalLinear{
    NormalLaw::linear,
    "linear",
    "linear spring F = k δ, viscous damping set exactly from the restitution",
    "the pair's restitution; contact.linear_stiffness_N_m",
    NormalSpring::linear,
    false,
    kMinRestitution,
    [](double e) { return exact_damping_for_restitution(NormalSpring::linear, false, e); },
    check_linear,
};

}  // namespace millsim::dem::laws
