// Hyperelastic materials of the structure, written for finite deformation: each gives the first
// Piola–Kirchhoff stress P(F) and the strain energy density W(F) of the deformation gradient F, so
// a rigid rotation of the body, however large, gives no stress (objectivity).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "millsim/core/types.hpp"

namespace millsim::fem {

enum class MaterialModel {
  // W = lambda/2 (tr E)^2 + mu tr(E^2), E = (C - I)/2: linear elasticity in the Green–Lagrange
  // strain, exact for large rotations, for small strains (steel).
  saint_venant_kirchhoff,
  // W = mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2 (compressible Neo-Hookean; Bonet & Wood 2008,
  // "Nonlinear continuum mechanics for finite element analysis", eq. 6.27).
  neo_hookean,
  // W = G/2 (I2/I3 + 2 sqrt(I3) - 5): the Blatz–Ko foam rubber law of explicit codes (LS-DYNA
  // *MAT_BLATZ-KO_RUBBER, Blatz & Ko 1962), shear modulus input, Poisson's ratio 0.25 implied.
  blatz_ko,
  // W = C10 (I1bar - 3) + C01 (I2bar - 3) + K/2 (J - 1)^2 with isochoric invariants
  // I1bar = J^(-2/3) I1, I2bar = J^(-4/3) I2 (compressible Mooney–Rivlin; C01 = 0 is the
  // decoupled Neo-Hookean rubber law).
  mooney_rivlin,
};

// Parameters of one material. Which are used depends on the model: E and nu for
// saint_venant_kirchhoff and neo_hookean, shear_modulus_Pa for blatz_ko, c10/c01/bulk for
// mooney_rivlin.
struct Material {
  MaterialModel model = MaterialModel::saint_venant_kirchhoff;
  double density_kg_m3 = 7800.0;
  double youngs_modulus_Pa = 200e9;
  double poisson_ratio = 0.3;
  double shear_modulus_Pa = 0.0;                             // blatz_ko
  double c10_Pa = 0.0, c01_Pa = 0.0, bulk_modulus_Pa = 0.0;  // mooney_rivlin

  // Small-strain (initial tangent) moduli: what the wave speed, the stable time step and the
  // hourglass and damping scales use.
  double shear_modulus() const;  // mu
  double lame_lambda() const;    // lambda
  double p_wave_modulus() const { return lame_lambda() + 2.0 * shear_modulus(); }
  // Dilatational wave speed sqrt((lambda + 2 mu) / rho) of the undeformed material.
  double wave_speed_m_s() const;
};

// First Piola–Kirchhoff stress P = dW/dF, in Pa. F must have det F > 0.
Mat3 first_piola_Pa(const Material& material, const Mat3& F);

// Strain energy per unit reference volume W(F), in J/m^3.
double strain_energy_density_J_m3(const Material& material, const Mat3& F);

// Cauchy (true) stress sigma = P F^T / det F.
Mat3 cauchy_stress_Pa(const Mat3& P, const Mat3& F);

// Von Mises equivalent of a symmetric stress: sqrt(3/2 s:s), s the deviator.
double von_mises(const Mat3& stress);

// Green–Lagrange strain E = (F^T F - I) / 2.
Mat3 green_lagrange_strain(const Mat3& F);

// The material models by name, in registration order (the scenario schema's choices): the name
// as the scenario spells it, what the model is for and which parameters it reads, and the checks
// of those parameters beyond the schema's ranges. A new model is an enumerator, its cases in the
// switches of material.cpp and its entry in the table there.
struct MaterialModelSpec {
  MaterialModel id;
  const char* name;
  const char* description;  // parameters and use, for the input reference
  // InputError naming `section`.<key> for parameters the model cannot use (may be null).
  void (*check)(const Material& material, const std::string& section);
};
const std::vector<MaterialModelSpec>& material_models();

std::string_view model_name(MaterialModel model);
std::vector<std::string> model_names();
// "`a` (description); `b` (description)" for the input reference.
std::string model_docs();
// InputError naming `key`, the value and the registered names.
MaterialModel model_from_name(std::string_view name, const std::string& key);
// The model's own checks of a material read from the scenario section `section`.
void check_material(const Material& material, const std::string& section);

}  // namespace millsim::fem
