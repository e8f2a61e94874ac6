// Unit tests of the pair contact law against closed forms: the damping-restitution inversion
// (linear spring-dashpot with the force clipped at zero: Schwager & Pöschel 2007; Hertz:
// first-order perturbation), the Hertz and linear elastic forces, Mindlin's tangential stiffness,
// the Coulomb limit and the EPSD rolling limit.
#include "millsim/dem/contact_law.hpp"
#include "../../support/steel.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"

namespace {

using millsim::kPi;
using millsim::Vec3;
using namespace millsim::dem;

// ---------------------------------------------------------------------------------------------
// Damping from restitution.

// The inversion is a bisection on the same integrator that defines e(α): both directions agree to
// round-off (50 halvings of a bracket of order 1 leave ~1e-15 on α).
constexpr double kInversionTolerance = 1e-12;

TEST(DampingForRestitution, InvertsRestitutionForDamping) {
  for (NormalLaw law : {NormalLaw::hertz, NormalLaw::linear}) {
    for (double e : {0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 0.999}) {
      const double alpha = damping_for_restitution(law, e);
      EXPECT_GT(alpha, 0.0);
      EXPECT_NEAR(restitution_for_damping(law, alpha), e, kInversionTolerance)
          << to_string(law) << " e = " << e;
    }
    for (double alpha : {1e-3, 0.3, 3.0}) {
      const double e = restitution_for_damping(law, alpha);
      EXPECT_NEAR(damping_for_restitution(law, e) / alpha, 1.0, kInversionTolerance)
          << to_string(law) << " alpha = " << alpha;
    }
  }
}

TEST(DampingForRestitution, ElasticAndMonotone) {
  for (NormalLaw law : {NormalLaw::hertz, NormalLaw::linear}) {
    EXPECT_EQ(damping_for_restitution(law, 1.0), 0.0);
    // Without damping the RK4 integration (step 2e-4 of a unit-order collision) conserves the
    // energy to ~1e-12.
    EXPECT_NEAR(restitution_for_damping(law, 0.0), 1.0, 1e-9) << to_string(law);
    double previous = 1.0;
    for (double alpha = 0.05; alpha < 5.0; alpha += 0.05) {
      const double e = restitution_for_damping(law, alpha);
      EXPECT_LT(e, previous) << to_string(law) << " alpha = " << alpha;
      previous = e;
    }
  }
}

TEST(DampingForRestitution, RejectsRestitutionOutsideZeroToOne) {
  for (double e : {0.0, -0.1, 1.1}) {
    EXPECT_THROW(damping_for_restitution(NormalLaw::hertz, e), millsim::InputError);
  }
}

// A vanishing restitution would need an unbounded damping whose integration never ends (the
// fuzz tests found 5e-324 hanging the scenario check): it is refused, the minimum still solved.
TEST(DampingForRestitution, RefusesRestitutionBelowTheMinimum) {
  for (NormalLaw law : {NormalLaw::hertz, NormalLaw::linear}) {
    for (double e : {5e-324, 1e-300, 1e-8, 0.5 * kMinRestitution}) {
      EXPECT_THROW(damping_for_restitution(law, e), millsim::InputError) << e;
    }
    const double alpha = damping_for_restitution(law, kMinRestitution);
    EXPECT_NEAR(restitution_for_damping(law, alpha), kMinRestitution, kInversionTolerance);
  }
}

// Linear spring-dashpot m x'' = -k x - c x', ζ = c / (2 √(m k)), α = c / √(m k) = 2ζ. The law
// clips the total force at zero, so the spheres separate when k x + c x' = 0, before x = 0; the
// exact restitution is then (Schwager & Pöschel 2007, Granular Matter 9:465, eq. 24):
//   ζ < 1: e = exp(-ζ/ω (π - atan2(2ζω, 1 - 2ζ²))), ω = √(1 - ζ²);
//   ζ > 1: λ± = -ζ ± √(ζ² - 1), separation at τ* = ln((1 + 2ζλ-)/(1 + 2ζλ+)) / (λ+ - λ-),
//          e = -(λ+ e^{λ+ τ*} - λ- e^{λ- τ*}) / (λ+ - λ-).
// (Time in units of √(m/k), impact speed 1.)
double clipped_linear_restitution(double zeta) {
  if (zeta < 1.0) {
    const double w = std::sqrt(1.0 - zeta * zeta);
    return std::exp(-zeta / w * (kPi - std::atan2(2.0 * zeta * w, 1.0 - 2.0 * zeta * zeta)));
  }
  const double s = std::sqrt(zeta * zeta - 1.0);
  const double lp = -zeta + s, lm = -zeta - s;
  const double t = std::log((1.0 + 2.0 * zeta * lm) / (1.0 + 2.0 * zeta * lp)) / (lp - lm);
  return -(lp * std::exp(lp * t) - lm * std::exp(lm * t)) / (lp - lm);
}

// The classical result without clipping, separation at x = 0: ζ = -ln e / √(π² + ln² e).
double classical_damping_ratio(double e) {
  const double l = std::log(e);
  return -l / std::sqrt(kPi * kPi + l * l);
}

// RK4 with step 2e-4: the only non-smooth points are the onset and the release of the force,
// where RK4 still errs by ~1e-10 on e; 1e-8 leaves room.
constexpr double kClosedFormTolerance = 1e-8;

TEST(DampingForRestitution, LinearLawMatchesClippedDashpotClosedForm) {
  for (double zeta : {0.01, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.8, 0.9, 0.99, 1.2, 2.0, 3.0}) {
    EXPECT_NEAR(restitution_for_damping(NormalLaw::linear, 2.0 * zeta),
                clipped_linear_restitution(zeta), kClosedFormTolerance)
        << "zeta = " << zeta;
  }
}

// With clipping the last, attractive part of the dashpot force is lost, so the same e needs more
// damping than the classical formula gives. Expanding the closed form for small ζ,
// ln e = -πζ + 2ζ² - (π/2) ζ³ + O(ζ⁴), whereas classically ln e = -πζ_c - (π/2) ζ_c³ + O(ζ_c⁵);
// hence α / (2 ζ_c) = 1 + (2/π) ζ_c + (8/π²) ζ_c² + O(ζ_c³). The classical formula is only the
// e -> 1 limit: at e = 0.5 it gives 18 % too little damping.
TEST(DampingForRestitution, LinearLawTendsToClassicalFormulaOnlyAsRestitutionTendsToOne) {
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9, 0.95, 0.99, 0.999}) {
    const double zc = classical_damping_ratio(e);
    const double ratio = damping_for_restitution(NormalLaw::linear, e) / (2.0 * zc);
    EXPECT_GT(ratio, 1.0) << "e = " << e;
    if (e >= 0.95) {
      // The neglected O(ζ_c³) term is O(ζ_c) relative to the two kept (ζ_c <= 0.016 here).
      const double expansion = 2.0 / kPi * zc + 8.0 / (kPi * kPi) * zc * zc;
      EXPECT_NEAR((ratio - 1.0) / expansion, 1.0, 0.05) << "e = " << e;
    }
  }
  EXPECT_GT(damping_for_restitution(NormalLaw::linear, 0.5) / (2.0 * classical_damping_ratio(0.5)),
            1.15);
}

// Hertz, first order in α: the dissipated energy on the elastic trajectory x'² = 1 - (4/5) x^{5/2}
// of x'' = -x^{3/2} is 1 - e² = 2 αβ ∫ x^{1/4} x'² dτ = 4 αβ ∫_0^{x_max} x^{1/4} √(1 - 0.8 x^{5/2})
// dx = 1.6 αβ √1.25 B(1/2, 3/2), with B(1/2, 3/2) = π/2 and β = √1.5; so 1 - e = αβ 0.8 √1.25 π/2.
// Clipping only trims a region x < (αβ)^{4/5} of the release and enters at O(α²).
TEST(DampingForRestitution, HertzLawMatchesFirstOrderPerturbation) {
  const double slope = std::sqrt(1.5) * 0.8 * std::sqrt(1.25) * kPi / 2.0;  // 1.7208
  for (double alpha : {1e-5, 1e-4}) {
    const double e = restitution_for_damping(NormalLaw::hertz, alpha);
    // Relative error of the linearisation: O(α) with a unit-order constant (measured -1.5e-4 at
    // α = 1e-4); 1e-3 bounds it.
    EXPECT_NEAR((1.0 - e) / (slope * alpha), 1.0, 1e-3) << "alpha = " << alpha;
  }
}

// ---------------------------------------------------------------------------------------------
// Forces of one contact.

using millsim::test::steel;

constexpr double kRadius_m = 0.01;
constexpr double kMass_kg = 0.0327;
constexpr double kDt_s = 1e-6;
constexpr double kRoundOff = 1e-12;

// E* and G* of two steel bodies, written out (Johnson 1985, eq. 4.22; Mindlin 1949).
double steel_E_star() {
  const Material s = steel();
  return s.youngs_modulus_Pa / (2.0 * (1.0 - s.poisson_ratio * s.poisson_ratio));
}
double steel_G_star() {
  const Material s = steel();
  const double G = s.youngs_modulus_Pa / (2.0 * (1.0 + s.poisson_ratio));
  return G / (2.0 * (2.0 - s.poisson_ratio));
}

ContactKinematics at_rest(double overlap_m) {
  return ContactKinematics{Vec3::UnitY(), overlap_m, Vec3::Zero(),
                           Vec3::Zero(),  kRadius_m, kMass_kg};
}

PairLaw steel_law(double restitution, double friction, double rolling_friction = 0.0,
                  NormalLaw normal = NormalLaw::hertz, double stiffness_N_m = 0.0) {
  return make_pair_law(normal, RollingLaw::epsd, steel(), steel(),
                       PairProperties{restitution, friction, rolling_friction, 0.0}, stiffness_N_m);
}

TEST(EvaluateContact, HertzElasticForceAndEnergy) {
  const PairLaw law = steel_law(0.5, 0.3);
  for (double delta : {1e-7, 1e-6, 1e-5}) {
    ContactHistory history;
    const ContactResult r = evaluate_contact(law, at_rest(delta), history, kDt_s);
    // F = (4/3) E* √R δ^{3/2}; stored energy ∫F dδ = (8/15) E* √R δ^{5/2} (Johnson 1985, §4.2).
    const double force = 4.0 / 3.0 * steel_E_star() * std::sqrt(kRadius_m) * std::pow(delta, 1.5);
    const double energy = 8.0 / 15.0 * steel_E_star() * std::sqrt(kRadius_m) * std::pow(delta, 2.5);
    EXPECT_NEAR(r.normal_force_N / force, 1.0, kRoundOff);
    EXPECT_NEAR(r.force_N.y() / force, 1.0, kRoundOff);
    EXPECT_NEAR(r.force_N.x(), 0.0, kRoundOff * force);
    EXPECT_NEAR(r.elastic_energy_J / energy, 1.0, kRoundOff);
  }
}

TEST(EvaluateContact, LinearElasticForce) {
  constexpr double k = 1e6;
  const PairLaw law = steel_law(0.5, 0.3, 0.0, NormalLaw::linear, k);
  ContactHistory history;
  const ContactResult r = evaluate_contact(law, at_rest(1e-5), history, kDt_s);
  EXPECT_NEAR(r.normal_force_N, k * 1e-5, kRoundOff * k * 1e-5);
  EXPECT_NEAR(r.elastic_energy_J, 0.5 * k * 1e-10, kRoundOff * k * 1e-10);
}

TEST(EvaluateContact, LinearLawNeedsStiffness) {
  EXPECT_THROW(steel_law(0.5, 0.3, 0.0, NormalLaw::linear, 0.0), millsim::InputError);
}

TEST(EvaluateContact, NormalDampingAddsWhileApproachingAndNeverAttracts) {
  const PairLaw law = steel_law(0.5, 0.3);
  constexpr double delta = 1e-6;
  const double a = std::sqrt(kRadius_m * delta);
  const double f_elastic = 4.0 / 3.0 * steel_E_star() * a * delta;
  // η = α √(m* k_n), k_n = dF/dδ = 2 E* a (contact_law.hpp).
  const double eta = law.damping_alpha * std::sqrt(kMass_kg * 2.0 * steel_E_star() * a);
  ContactKinematics approaching = at_rest(delta);
  approaching.velocity_rel_m_s = Vec3(0.0, -0.1, 0.0);  // i moves towards the partner
  ContactHistory h1;
  const ContactResult r1 = evaluate_contact(law, approaching, h1, kDt_s);
  EXPECT_NEAR(r1.normal_force_N / (f_elastic + eta * 0.1), 1.0, kRoundOff);

  // Separating fast: the dashpot would pull; the law clips the force at zero.
  ContactKinematics separating = at_rest(delta);
  separating.velocity_rel_m_s = Vec3(0.0, 10.0, 0.0);
  ASSERT_GT(eta * 10.0, f_elastic);
  ContactHistory h2;
  const ContactResult r2 = evaluate_contact(law, separating, h2, kDt_s);
  EXPECT_EQ(r2.normal_force_N, 0.0);
  EXPECT_EQ(r2.force_N.y(), 0.0);
}

TEST(EvaluateContact, MindlinTangentialStiffness) {
  // Elastic (α = 0, so no tangential damping) and friction that does not limit.
  const PairLaw law = steel_law(1.0, 10.0);
  constexpr double delta = 1e-6;
  constexpr double shift = 1e-9;  // tangential displacement in one step
  ContactKinematics kin = at_rest(delta);
  kin.velocity_rel_m_s = Vec3(shift / kDt_s, 0.0, 0.0);
  ContactHistory history;
  const ContactResult r = evaluate_contact(law, kin, history, kDt_s);
  // No-slip tangential stiffness k_t = 8 G* a (Mindlin 1949), opposing the displacement.
  const double k_t = 8.0 * steel_G_star() * std::sqrt(kRadius_m * delta);
  EXPECT_NEAR(r.force_N.x() / (-k_t * shift), 1.0, kRoundOff);
  EXPECT_NEAR(history.tangential_spring_m.x(), shift, kRoundOff * shift);
  // The spring keeps its displacement: a second step at rest keeps the force.
  kin.velocity_rel_m_s.setZero();
  const ContactResult again = evaluate_contact(law, kin, history, kDt_s);
  EXPECT_NEAR(again.force_N.x() / (-k_t * shift), 1.0, kRoundOff);
}

TEST(EvaluateContact, CoulombLimitWhileSliding) {
  constexpr double mu = 0.3;
  const PairLaw law = steel_law(1.0, mu);
  constexpr double delta = 1e-6;
  ContactKinematics kin = at_rest(delta);
  kin.velocity_rel_m_s = Vec3(0.6, 0.0, 0.8);  // slides far in one step
  ContactHistory history;
  const ContactResult r = evaluate_contact(law, kin, history, kDt_s);
  const Vec3 tangential = r.force_N - r.force_N.dot(kin.normal) * kin.normal;
  EXPECT_NEAR(tangential.norm() / (mu * r.normal_force_N), 1.0, kRoundOff);
  EXPECT_NEAR(tangential.normalized().dot(-kin.velocity_rel_m_s.normalized()), 1.0, kRoundOff);
  // The spring is left at the limit, k_t |ξ| = μ F_n, so that the force stays continuous.
  const double k_t = 8.0 * steel_G_star() * std::sqrt(kRadius_m * delta);
  EXPECT_NEAR(k_t * history.tangential_spring_m.norm() / (mu * r.normal_force_N), 1.0, kRoundOff);
}

TEST(EvaluateContact, EpsdRollingMomentStiffnessAndLimit) {
  constexpr double mu_r = 0.05;
  const PairLaw law = steel_law(1.0, 0.3, mu_r);
  ASSERT_EQ(law.rolling, RollingLaw::epsd);
  constexpr double delta = 1e-6;
  const double a = std::sqrt(kRadius_m * delta);
  const double f_n = 4.0 / 3.0 * steel_E_star() * a * delta;
  // Ai et al. (2011), eq. 16: k_r = 2.25 k_n μ_r² R², k_n = 2 E* a; limit μ_r R F_n.
  const double k_r = 2.25 * 2.0 * steel_E_star() * a * mu_r * mu_r * kRadius_m * kRadius_m;
  const double limit = mu_r * kRadius_m * f_n;

  ContactKinematics kin = at_rest(delta);
  constexpr double omega = 1.0;
  kin.omega_rel_rad_s = Vec3(0.0, 0.0, omega);
  ContactHistory history;
  const ContactResult first = evaluate_contact(law, kin, history, kDt_s);
  ASSERT_LT(k_r * omega * kDt_s, limit);
  EXPECT_NEAR(first.rolling_torque_Nm.z() / (-k_r * omega * kDt_s), 1.0, kRoundOff);
  // Keep rolling: the moment grows linearly until it reaches the limit and stays there.
  ContactResult r = first;
  const int steps = static_cast<int>(2.0 * limit / (k_r * omega * kDt_s)) + 1;
  for (int s = 0; s < steps; ++s) r = evaluate_contact(law, kin, history, kDt_s);
  EXPECT_NEAR(r.rolling_torque_Nm.z() / -limit, 1.0, kRoundOff);
  EXPECT_NEAR(r.rolling_torque_Nm.x(), 0.0, kRoundOff * limit);
  // Rotation about the normal (twisting) is not resisted by the rolling law.
  ContactKinematics twist = at_rest(delta);
  twist.omega_rel_rad_s = Vec3(0.0, 5.0, 0.0);
  ContactHistory h2;
  EXPECT_EQ(evaluate_contact(law, twist, h2, kDt_s).rolling_torque_Nm.norm(), 0.0);
}

TEST(EvaluateContact, ContactTimeOfLinearLaw) {
  constexpr double k = 1e6;
  const PairLaw law = steel_law(0.5, 0.3, 0.0, NormalLaw::linear, k);
  // Half a period of the undamped oscillator m* x'' = -k x.
  EXPECT_NEAR(contact_time_s(law, kRadius_m, kMass_kg, 1.0), kPi * std::sqrt(kMass_kg / k),
              kRoundOff);
}

}  // namespace
