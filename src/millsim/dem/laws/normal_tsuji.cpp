// Normal law `tsuji`: the Hertz spring with the viscous damping of Tsuji, Tanaka & Ishida (1992),
// its coefficient from the restitution by the polynomial fit LAMMPS uses for `damping tsuji`
// (pair_style granular; Marshall 2009, J. Comput. Phys. 228:1541, eq. 53).
#include <cmath>

#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/contact_law_registry.hpp"

namespace millsim::dem::laws {

namespace {

// Below this restitution the fit is not checked against the exact collision (tests/unit/dem).
constexpr double kTsujiMinRestitution = 0.1;

// LAMMPS (gran_sub_mod_damping.cpp): η_n = √2 α(e) √(m* F_ne/δ), F_ne/δ = (4/3) E* a the secant
// stiffness of the Hertz spring, with α(e) the fit below; the √2 is Tsuji's mass convention.
// The force is not clipped (LAMMPS without limit_damping): the fit assumes the attraction at the
// end of the contact. evaluate_contact writes η_n = α √(m* k_n) with the tangent stiffness
// k_n = 2 E* a = (3/2) F_ne/δ, so its α is √2 α(e) √(2/3).
double tsuji_damping_alpha(double e) {
  const double fit = 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) +
                     27.467 * std::pow(e, 4) - 18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
  return std::sqrt(2.0) * fit * std::sqrt(2.0 / 3.0);
}

}  // namespace

extern const NormalLawSpec kNormalTsuji;
const NormalLawSpec kNormalTsuji{
    NormalLaw::tsuji,
    "tsuji",
    "Hertz spring with the damping of Tsuji et al. (1992), α from the restitution by the fit of "
    "LAMMPS `damping tsuji`; the normal force may turn attractive at the end of a contact",
    "the pair's restitution (at least 0.1); the materials' E and ν",
    NormalSpring::hertz,
    true,
    kTsujiMinRestitution,
    tsuji_damping_alpha,
    nullptr,
};

}  // namespace millsim::dem::laws
