// The normal impact energy of a contact that has just begun, booked by ball-ball, ball-wall and
// ball-structure contacts alike (collision energy spectra).
#pragma once

#include "millsim/dem/contact_law.hpp"

namespace millsim::dem {

// ½ m* v_n² of the relative normal velocity of a closing contact; 0 when it is not closing.
inline double impact_energy_J(const ContactKinematics& kin) {
  const double vn = kin.velocity_rel_m_s.dot(kin.normal);
  return vn < 0.0 ? 0.5 * kin.m_eff_kg * vn * vn : 0.0;
}

}  // namespace millsim::dem
