#include "millsim/fem/material.hpp"

#include <fmt/format.h>

#include <cmath>

#include "millsim/core/error.hpp"

namespace millsim::fem {

namespace {

// Blatz–Ko rubber: Poisson's ratio 1/4 is built into the law (Blatz & Ko 1962), so lambda = mu.
constexpr double kBlatzKoLambdaOverMu = 1.0;

}  // namespace

double Material::shear_modulus() const {
  switch (model) {
    case MaterialModel::saint_venant_kirchhoff:
    case MaterialModel::neo_hookean:
      return youngs_modulus_Pa / (2.0 * (1.0 + poisson_ratio));
    case MaterialModel::blatz_ko:
      return shear_modulus_Pa;
    case MaterialModel::mooney_rivlin:
      return 2.0 * (c10_Pa + c01_Pa);
  }
  return 0.0;
}

double Material::lame_lambda() const {
  switch (model) {
    case MaterialModel::saint_venant_kirchhoff:
    case MaterialModel::neo_hookean:
      return youngs_modulus_Pa * poisson_ratio /
             ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio));
    case MaterialModel::blatz_ko:
      return kBlatzKoLambdaOverMu * shear_modulus_Pa;
    case MaterialModel::mooney_rivlin:
      return bulk_modulus_Pa - 2.0 / 3.0 * shear_modulus();
  }
  return 0.0;
}

double Material::wave_speed_m_s() const {
  return std::sqrt(p_wave_modulus() / density_kg_m3);
}

Mat3 first_piola_Pa(const Material& m, const Mat3& F) {
  const Mat3 I = Mat3::Identity();
  switch (m.model) {
    case MaterialModel::saint_venant_kirchhoff: {
      // S = lambda tr(E) I + 2 mu E, P = F S.
      const Mat3 E = green_lagrange_strain(F);
      const Mat3 S = m.lame_lambda() * E.trace() * I + 2.0 * m.shear_modulus() * E;
      return F * S;
    }
    case MaterialModel::neo_hookean: {
      // P = mu (F - F^-T) + lambda ln J F^-T (Bonet & Wood 2008, eq. 6.28).
      const double J = F.determinant();
      const Mat3 FinvT = F.inverse().transpose();
      return m.shear_modulus() * (F - FinvT) + m.lame_lambda() * std::log(J) * FinvT;
    }
    case MaterialModel::blatz_ko: {
      // W = G/2 (tr C^-1 + 2 J - 5) since I2/I3 = tr C^-1: P = G (J F^-T - F^-T C^-1).
      const double J = F.determinant();
      const Mat3 Finv = F.inverse();
      const Mat3 FinvT = Finv.transpose();
      const Mat3 Cinv = Finv * FinvT;
      return m.shear_modulus_Pa * (J * FinvT - FinvT * Cinv);
    }
    case MaterialModel::mooney_rivlin: {
      // S = 2 dW/dC with dI1/dC = I, dI2/dC = I1 I - C, dJ/dC = J C^-1 / 2.
      const Mat3 C = F.transpose() * F;
      const Mat3 Cinv = C.inverse();
      const double J = F.determinant();
      const double I1 = C.trace();
      const double I2 = 0.5 * (I1 * I1 - (C * C).trace());
      const double J23 = std::pow(J, -2.0 / 3.0);
      const Mat3 S = 2.0 * m.c10_Pa * J23 * (I - I1 / 3.0 * Cinv) +
                     2.0 * m.c01_Pa * J23 * J23 * (I1 * I - C - 2.0 / 3.0 * I2 * Cinv) +
                     m.bulk_modulus_Pa * (J - 1.0) * J * Cinv;
      return F * S;
    }
  }
  return Mat3::Zero();
}

double strain_energy_density_J_m3(const Material& m, const Mat3& F) {
  switch (m.model) {
    case MaterialModel::saint_venant_kirchhoff: {
      const Mat3 E = green_lagrange_strain(F);
      const double trE = E.trace();
      return 0.5 * m.lame_lambda() * trE * trE + m.shear_modulus() * (E * E).trace();
    }
    case MaterialModel::neo_hookean: {
      const double lnJ = std::log(F.determinant());
      const double I1 = (F.transpose() * F).trace();
      return 0.5 * m.shear_modulus() * (I1 - 3.0) - m.shear_modulus() * lnJ +
             0.5 * m.lame_lambda() * lnJ * lnJ;
    }
    case MaterialModel::blatz_ko: {
      const double J = F.determinant();
      const Mat3 Finv = F.inverse();
      return 0.5 * m.shear_modulus_Pa * ((Finv * Finv.transpose()).trace() + 2.0 * J - 5.0);
    }
    case MaterialModel::mooney_rivlin: {
      const Mat3 C = F.transpose() * F;
      const double J = F.determinant();
      const double I1 = C.trace();
      const double I2 = 0.5 * (I1 * I1 - (C * C).trace());
      const double J23 = std::pow(J, -2.0 / 3.0);
      return m.c10_Pa * (J23 * I1 - 3.0) + m.c01_Pa * (J23 * J23 * I2 - 3.0) +
             0.5 * m.bulk_modulus_Pa * (J - 1.0) * (J - 1.0);
    }
  }
  return 0.0;
}

Mat3 cauchy_stress_Pa(const Mat3& P, const Mat3& F) {
  const Mat3 sigma = P * F.transpose() / F.determinant();
  return 0.5 * (sigma + sigma.transpose());
}

double von_mises(const Mat3& s) {
  const Mat3 dev = s - s.trace() / 3.0 * Mat3::Identity();
  return std::sqrt(1.5 * (dev.array() * dev.array()).sum());
}

Mat3 green_lagrange_strain(const Mat3& F) {
  return 0.5 * (F.transpose() * F - Mat3::Identity());
}

namespace {

void check_mooney_rivlin(const Material& m, const std::string& section) {
  if (m.c10_Pa + m.c01_Pa <= 0.0)
    throw InputError(section + ".c10_Pa", fmt::format("{:g}", m.c10_Pa),
                     "C10 + C01 > 0 (the initial shear modulus is 2 (C10 + C01))");
  if (m.lame_lambda() <= -2.0 / 3.0 * m.shear_modulus())
    throw InputError(section + ".bulk_modulus_Pa", fmt::format("{:g}", m.bulk_modulus_Pa),
                     "a positive bulk modulus");
}

}  // namespace

const std::vector<MaterialModelSpec>& material_models() {
  static const std::vector<MaterialModelSpec> all = {
      {MaterialModel::saint_venant_kirchhoff, "saint_venant_kirchhoff", "E, ν; steel", nullptr},
      {MaterialModel::neo_hookean, "neo_hookean", "E, ν; steel at large strain", nullptr},
      {MaterialModel::blatz_ko, "blatz_ko", "shear modulus; foam rubber, ν = 0.25 implied",
       nullptr},
      {MaterialModel::mooney_rivlin, "mooney_rivlin", "C10, C01, bulk modulus; rubber",
       check_mooney_rivlin},
  };
  return all;
}

namespace {

const MaterialModelSpec& spec_of(MaterialModel model) {
  for (const MaterialModelSpec& s : material_models())
    if (s.id == model) return s;
  throw Error("FE material registry: a model without a registry entry");
}

}  // namespace

std::string_view model_name(MaterialModel model) {
  return spec_of(model).name;
}

std::vector<std::string> model_names() {
  std::vector<std::string> names;
  for (const MaterialModelSpec& s : material_models()) names.emplace_back(s.name);
  return names;
}

std::string model_docs() {
  std::string text;
  for (const MaterialModelSpec& s : material_models())
    text += fmt::format("{}`{}` ({})", text.empty() ? "" : "; ", s.name, s.description);
  return text;
}

MaterialModel model_from_name(std::string_view name, const std::string& key) {
  for (const MaterialModelSpec& s : material_models())
    if (name == s.name) return s.id;
  std::string allowed;
  for (const MaterialModelSpec& s : material_models())
    allowed += fmt::format("{}\"{}\"", allowed.empty() ? "one of " : ", ", s.name);
  throw InputError(key, std::string(name), allowed);
}

void check_material(const Material& material, const std::string& section) {
  const MaterialModelSpec& s = spec_of(material.model);
  if (s.check) s.check(material, section);
}

}  // namespace millsim::fem
