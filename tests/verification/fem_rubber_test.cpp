// Rubber: the uniaxial stress–stretch response of one hexahedron against the analytic laws
// (within 0.5 %, the accuracy asked of the FE verification). The element is stretched to lambda
// along x with equal lateral stretch mu, found so that the lateral nodal forces vanish (uniaxial
// stress); its axial nodal force over the reference area is the nominal stress. The references come
// from the strain energy in principal stretches, derived here independently of the code's tensor
// formulas:
//   Blatz–Ko  W = G/2 (sum 1/l_i^2 + 2 l1 l2 l3 - 5): lateral mu = lambda^(-1/4),
//             P = G (lambda^(-1/2) - lambda^(-3))  (closed form);
//   Neo-Hookean W = mu/2 (sum l_i^2 - 3) - mu ln J + lam/2 (ln J)^2: P_i = mu (l_i - 1/l_i) +
//             lam ln J / l_i, lateral mu from P_2 = 0 by bisection;
//   Mooney–Rivlin (isochoric + K/2 (J-1)^2): P_i = dW/dl_i by the chain rule, lateral from P_2 = 0.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "../support/record_check.hpp"
#include "millsim/fem/element.hpp"

namespace millsim {
namespace {

using test::expect_near;
using test::expect_relative;

// Root of f on [lo, hi] by bisection (f changes sign there).
double bisect(const std::function<double(double)>& f, double lo, double hi) {
  double flo = f(lo);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double fm = f(mid);
    if ((fm < 0) == (flo < 0)) {
      lo = mid;
      flo = fm;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// The element: a unit cube. Returns the axial nominal stress at stretch lambda with the lateral
// stretch that zeroes the lateral force, and that lateral stretch.
struct Uniaxial {
  double nominal_stress_Pa = 0.0, lateral_stretch = 0.0;
};

Uniaxial element_uniaxial(const fem::Material& mat, double lambda, fem::HexFormulation form) {
  std::array<Vec3, 8> X;
  for (int a = 0; a < 8; ++a)
    X[a] = 0.5 * (Vec3(fem::kHexNodeXi[a][0], fem::kHexNodeXi[a][1], fem::kHexNodeXi[a][2]) +
                  Vec3::Ones());
  const fem::HexReduced red = fem::hex_reduced_reference(X);
  const fem::HexFull full = fem::hex_full_reference(X);
  auto forces = [&](double mu, std::array<Vec3, 8>& f) {
    std::array<Vec3, 8> x, v;
    for (int a = 0; a < 8; ++a) {
      x[a] = Vec3(lambda * X[a].x(), mu * X[a].y(), mu * X[a].z());
      v[a].setZero();
    }
    if (form == fem::HexFormulation::reduced)
      fem::hex_reduced_forces(red, mat, {}, {}, x, v, f);
    else
      fem::hex_full_forces(full, mat, {}, x, v, f);
  };
  // Lateral force on the face y = 1 (nodes 2, 3, 6, 7): zero at the uniaxial state.
  auto lateral = [&](double mu) {
    std::array<Vec3, 8> f;
    forces(mu, f);
    return f[2].y() + f[3].y() + f[6].y() + f[7].y();
  };
  Uniaxial u;
  u.lateral_stretch = bisect(lateral, 0.3, 1.5);
  std::array<Vec3, 8> f;
  forces(u.lateral_stretch, f);
  u.nominal_stress_Pa = f[1].x() + f[2].x() + f[5].x() + f[6].x();  // face x = 1, area 1
  return u;
}

// Nominal stress along 1 of a law given by W(l1, l2, l3), by a central difference of W
// (the reference: independent of the code's stress formulas), with the lateral stretch from
// dW/dl2 = 0.
Uniaxial analytic_uniaxial(const std::function<double(double, double, double)>& W, double lambda) {
  const double h = 1e-6;
  auto dW1 = [&](double mu) { return (W(lambda + h, mu, mu) - W(lambda - h, mu, mu)) / (2 * h); };
  auto dW2 = [&](double mu) { return (W(lambda, mu + h, mu) - W(lambda, mu - h, mu)) / (2 * h); };
  Uniaxial u;
  u.lateral_stretch = bisect(dW2, 0.3, 1.5);
  u.nominal_stress_Pa = dW1(u.lateral_stretch);
  return u;
}

void check_law(const fem::Material& mat, const std::function<double(double, double, double)>& W,
               const char* name, double scale_Pa) {
  for (fem::HexFormulation form : {fem::HexFormulation::reduced, fem::HexFormulation::full})
    for (double lambda : {0.7, 0.9, 1.1, 1.5, 2.0, 3.0}) {
      const Uniaxial fe = element_uniaxial(mat, lambda, form);
      const Uniaxial ref = analytic_uniaxial(W, lambda);
      SCOPED_TRACE(::testing::Message() << name << " lambda " << lambda);
      // 0.5 % of the stress, or of the shear modulus where the stress passes through zero.
      const std::string at = std::string(name) +
                             (form == fem::HexFormulation::reduced ? " one-point" : " 2x2x2") +
                             " lambda " + std::to_string(lambda).substr(0, 3) + ": ";
      const std::string source = "strain energy in principal stretches (central difference of W)";
      expect_near({at + "nominal stress", "Pa", source}, fe.nominal_stress_Pa,
                  ref.nominal_stress_Pa,
                  0.005 * std::max(std::abs(ref.nominal_stress_Pa), scale_Pa));
      expect_near({at + "lateral stretch", "", source}, fe.lateral_stretch, ref.lateral_stretch,
                  1e-4);
    }
}

TEST(FemRubber, BlatzKoUniaxialMatchesClosedForm) {
  fem::Material m;
  m.model = fem::MaterialModel::blatz_ko;
  m.shear_modulus_Pa = 1.0e6;
  m.density_kg_m3 = 1100.0;
  for (double lambda : {0.7, 1.2, 2.0, 3.0}) {
    const Uniaxial fe = element_uniaxial(m, lambda, fem::HexFormulation::reduced);
    const double P = m.shear_modulus_Pa * (std::pow(lambda, -0.5) - std::pow(lambda, -3.0));
    const std::string at = "Blatz-Ko lambda " + std::to_string(lambda).substr(0, 3) + ": ";
    const std::string source = "Blatz-Ko closed form P = G (lambda^-1/2 - lambda^-3)";
    expect_relative({at + "nominal stress", "Pa", source}, fe.nominal_stress_Pa, P, 0.005);
    expect_near({at + "lateral stretch", "", "Blatz-Ko closed form lambda^-1/4"},
                fe.lateral_stretch, std::pow(lambda, -0.25), 1e-4);
  }
  check_law(
      m,
      [&](double a, double b, double c) {
        return 0.5 * m.shear_modulus_Pa *
               (1 / (a * a) + 1 / (b * b) + 1 / (c * c) + 2 * a * b * c - 5);
      },
      "blatz_ko", m.shear_modulus_Pa);
}

TEST(FemRubber, NeoHookeanUniaxialMatchesEnergy) {
  fem::Material m;
  m.model = fem::MaterialModel::neo_hookean;
  m.youngs_modulus_Pa = 3.0e6;
  m.poisson_ratio = 0.45;
  const double mu = m.shear_modulus(), lam = m.lame_lambda();
  check_law(
      m,
      [&](double a, double b, double c) {
        const double lnJ = std::log(a * b * c);
        return 0.5 * mu * (a * a + b * b + c * c - 3) - mu * lnJ + 0.5 * lam * lnJ * lnJ;
      },
      "neo_hookean", mu);
}

TEST(FemRubber, MooneyRivlinUniaxialMatchesEnergy) {
  fem::Material m;
  m.model = fem::MaterialModel::mooney_rivlin;
  m.c10_Pa = 0.4e6;
  m.c01_Pa = 0.1e6;
  m.bulk_modulus_Pa = 50e6;
  check_law(
      m,
      [&](double a, double b, double c) {
        const double J = a * b * c;
        const double I1 = a * a + b * b + c * c;
        const double I2 = a * a * b * b + b * b * c * c + c * c * a * a;
        return m.c10_Pa * (std::pow(J, -2.0 / 3.0) * I1 - 3) +
               m.c01_Pa * (std::pow(J, -4.0 / 3.0) * I2 - 3) +
               0.5 * m.bulk_modulus_Pa * (J - 1) * (J - 1);
      },
      "mooney_rivlin", m.shear_modulus());
}

}  // namespace
}  // namespace millsim
