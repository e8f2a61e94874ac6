// Normal law `hertz`: Hertz's elastic spring with viscous damping whose α is the exact inverse of
// the restitution of the clipped, damped Hertz collision (contact_law.hpp).
#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/contact_law_registry.hpp"

namespace millsim::dem::laws {

extern const NormalLawSpec kNormalHertz;
const NormalLawSpec kNormalHertz{
    NormalLaw::hertz,
    "hertz",
    "Hertz spring F = (4/3) E* √R* δ^(3/2), viscous damping set exactly from the restitution",
    "the pair's restitution; the materials' E and ν",
    NormalSpring::hertz,
    false,
    kMinRestitution,
    [](double e) { return exact_damping_for_restitution(NormalSpring::hertz, false, e); },
    nullptr,
};

}  // namespace millsim::dem::laws
