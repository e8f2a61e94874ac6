// Elastic materials and the contact parameters of a material pair (ball-ball, ball-liner).
#pragma once

#include <string>

namespace millsim::dem {

struct Material {
  std::string name;
  double density_kg_m3 = 7800.0;
  double youngs_modulus_Pa = 200e9;
  double poisson_ratio = 0.3;

  double shear_modulus_Pa() const { return youngs_modulus_Pa / (2.0 * (1.0 + poisson_ratio)); }
};

// The laws of the three slots of a pair contact (registered by name in contact_law_registry.hpp).
enum class NormalLaw { hertz, linear, tsuji };
enum class TangentialLaw { mindlin };
enum class RollingLaw { none, epsd };
// The elastic normal force a normal law evaluates per contact: F = (4/3) E* √R* δ^(3/2) or k δ.
enum class NormalSpring { hertz, linear };

// Effective elastic constants of two bodies in contact (Johnson 1985, Contact Mechanics, §4 and
// §7).
struct EffectiveElastic {
  double E_star_Pa;  // 1/E* = (1-ν1²)/E1 + (1-ν2²)/E2
  double G_star_Pa;  // 1/G* = (2-ν1)/G1 + (2-ν2)/G2   (Mindlin 1949)
};

inline EffectiveElastic effective_elastic(const Material& a, const Material& b) {
  const double inv_E = (1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_Pa +
                       (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_Pa;
  const double inv_G = (2.0 - a.poisson_ratio) / a.shear_modulus_Pa() +
                       (2.0 - b.poisson_ratio) / b.shear_modulus_Pa();
  return {1.0 / inv_E, 1.0 / inv_G};
}

// What the user specifies for a pair of materials.
struct PairProperties {
  double restitution = 0.5;       // normal coefficient of restitution, (0, 1]
  double sliding_friction = 0.3;  // Coulomb coefficient μ
  double rolling_friction = 0.0;  // dimensionless μ_r: limiting rolling moment μ_r R* F_n
  double rolling_damping = 0.0;   // EPSD viscous damping ratio of the rolling spring
};

}  // namespace millsim::dem
