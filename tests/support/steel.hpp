// The steel of the DEM unit tests (E = 200 GPa, ν = 0.3, 7 800 kg/m³) and the Hertz force of a
// steel sphere pressed into a flat steel wall, written out from the theory, not from the code.
#pragma once

#include <cmath>

#include "millsim/dem/material.hpp"

namespace millsim::test {

inline dem::Material steel() {
  dem::Material m;
  m.name = "steel";
  m.youngs_modulus_Pa = 2.0e11;
  m.poisson_ratio = 0.3;
  m.density_kg_m3 = 7800.0;
  return m;
}

// F = (4/3) E* √R δ^{3/2}, E* = E / (2 (1 − ν²)) for two steel bodies (Johnson 1985, eq. 4.22),
// R the sphere's radius: a wall is flat.
inline double steel_on_wall_hertz_force_N(double radius_m, double overlap_m) {
  const double E_star = 2.0e11 / (2.0 * (1.0 - 0.09));
  return 4.0 / 3.0 * E_star * std::sqrt(radius_m) * std::pow(overlap_m, 1.5);
}

}  // namespace millsim::test
