// Tait equation of state of a weakly compressible liquid (Monaghan 1994; Batchelor 1967):
// p = B [(ρ/ρ₀)^γ − 1] + p_b with B = ρ₀ c₀² / γ, and its inverse and stored compression energy.
#pragma once

#include <cmath>

namespace millsim::sph {

struct Tait {
  double rho0_kg_m3 = 1000.0;
  double c0_m_s = 10.0;
  double gamma = 7.0;
  double background_Pa = 0.0;  // p_b: keeps internal flows in compression (Adami et al. 2013)

  double stiffness_Pa() const { return rho0_kg_m3 * c0_m_s * c0_m_s / gamma; }
  double pressure_Pa(double rho) const {
    return stiffness_Pa() * (std::pow(rho / rho0_kg_m3, gamma) - 1.0) + background_Pa;
  }
  double density(double p_Pa) const {
    const double x = 1.0 + (p_Pa - background_Pa) / stiffness_Pa();
    return rho0_kg_m3 * std::pow(x > 0.0 ? x : 0.0, 1.0 / gamma);
  }
  // Sound speed at density ρ: c² = dp/dρ = c₀² (ρ/ρ₀)^(γ−1).
  double sound_speed_m_s(double rho) const {
    return c0_m_s * std::sqrt(std::pow(rho / rho0_kg_m3, gamma - 1.0));
  }
  // Compression energy per unit mass e(ρ) = ∫_{ρ₀}^{ρ} p/s² ds (zero at ρ₀):
  // B [(ρ^(γ−1)/ρ₀^γ − 1/ρ₀)/(γ − 1) + 1/ρ − 1/ρ₀] + p_b (1/ρ₀ − 1/ρ).
  double energy_J_kg(double rho) const {
    const double B = stiffness_Pa();
    const double r0 = rho0_kg_m3;
    return B * ((std::pow(rho / r0, gamma - 1.0) / r0 - 1.0 / r0) / (gamma - 1.0) + 1.0 / rho -
                1.0 / r0) +
           background_Pa * (1.0 / r0 - 1.0 / rho);
  }
};

}  // namespace millsim::sph
