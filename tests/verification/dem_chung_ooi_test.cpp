// Chung & Ooi (2011), Granular Matter 13:643-656, DEM benchmark tests 1-4 (benchmarks.md, DEM):
// elastic normal impacts against Hertz theory, prescribed restitution of a sphere on a plane, and
// oblique impacts on a plane against rigid-body impact theory.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "../support/record_check.hpp"
#include "dem_impact.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/system.hpp"

namespace {

using millsim::kDegPerRad;
using millsim::kRadPerDeg;
using millsim::Vec3;
using namespace millsim::dem;
using namespace millsim::dem::testing;
using millsim::test::Bound;
using millsim::test::expect_at_least;
using millsim::test::expect_at_most;
using millsim::test::expect_near;
using millsim::test::expect_relative;

const std::string kHertzSource = "Hertz impact theory (benchmarks.md, Chung & Ooi 2011)";
const std::string kPublishedSource = "Chung & Ooi (2011), Granular Matter 13:643, quoted values";

// Hertz theory is the exact solution of the contact law integrated here; what separates the run
// from it is the time step (t_c/200: velocity-Verlet error O((dt/t_c)^2) ~ 1e-4 on F_max and t_c)
// and sampling the peak at step ends (relative error ~ (π dt / t_c)^2 ~ 1e-4). The required 2 %
// (the acceptance band of the DEM verification) is thus a loose bound; measured errors are ~1e-4.
constexpr double kHertzTolerance = 0.02;
// Chung & Ooi and benchmarks.md quote F_max and t_c to three or four digits.
constexpr double kPublishedRounding = 0.005;
// Without damping velocity Verlet conserves the energy of the impact to O((dt/t_c)^2): the
// rebound speed equals the impact speed to better than 1e-4 (measured 1e-7).
constexpr double kElasticRebound = 1e-4;
constexpr double kStepsPerContact = 200.0;
constexpr double kApproachSteps = 5.0;  // free flight before the contact starts

// ---------------------------------------------------------------------------------------------
// Test 1: two equal elastic spheres, head-on at ±10 m/s.

struct HeadOnCase {
  Material material;
  double published_peak_force_N;
  double published_contact_time_s;
};

void check_head_on(const HeadOnCase& c) {
  SCOPED_TRACE(c.material.name);
  constexpr double kRadius_m = 0.010;
  constexpr double kSpeed_m_s = 10.0;  // each sphere; the relative speed is twice this
  const double mass = sphere_mass_kg(c.material, kRadius_m);
  const HertzImpact ref = hertz_impact(hertz_modulus_Pa(c.material, c.material), 0.5 * kRadius_m,
                                       0.5 * mass, 2.0 * kSpeed_m_s);
  const std::string name = c.material.name;
  expect_relative({name + ": Hertz F_max against the published", "N", kPublishedSource},
                  ref.peak_force_N, c.published_peak_force_N, kPublishedRounding);
  expect_relative({name + ": Hertz t_c against the published", "s", kPublishedSource},
                  ref.contact_time_s, c.published_contact_time_s, kPublishedRounding);

  const double dt = ref.contact_time_s / kStepsPerContact;
  const double gap = 2.0 * kSpeed_m_s * kApproachSteps * dt;
  Balls balls;
  balls.add(Vec3(-kRadius_m - 0.5 * gap, 0.0, 0.0), kRadius_m, c.material.density_kg_m3,
            Vec3(kSpeed_m_s, 0.0, 0.0));
  balls.add(Vec3(kRadius_m + 0.5 * gap, 0.0, 0.0), kRadius_m, c.material.density_kg_m3,
            Vec3(-kSpeed_m_s, 0.0, 0.0));
  const PairProperties props{1.0, 0.35, 0.0, 0.0};  // elastic: e = 1; μ = 0.35 (head-on: unused)
  const PairLaw law =
      make_pair_law(NormalLaw::hertz, RollingLaw::none, c.material, c.material, props);
  DemSystem system(balls, law, law, {}, settings_without_gravity(dt, 0.1));
  system.initialise();
  const ImpactRecord rec =
      run_impact(system, pair_overlap_m, 10 * static_cast<long>(kStepsPerContact));
  ASSERT_TRUE(rec.separated);

  const double force_error = rec.peak_force_N / ref.peak_force_N - 1.0;
  const double time_error = rec.duration_s() / ref.contact_time_s - 1.0;
  std::printf(
      "[chung-ooi 1] %-10s F_max %.4g N (Hertz %.4g, %+.2e)  t_c %.4g us (Hertz %.4g, %+.2e)\n",
      c.material.name.c_str(), rec.peak_force_N, ref.peak_force_N, force_error,
      rec.duration_s() * 1e6, ref.contact_time_s * 1e6, time_error);
  expect_relative({name + ": peak force F_max", "N", kHertzSource}, rec.peak_force_N,
                  ref.peak_force_N, kHertzTolerance, Bound::below);
  expect_relative({name + ": contact time t_c", "s", kHertzSource}, rec.duration_s(),
                  ref.contact_time_s, kHertzTolerance, Bound::below);
  // Elastic: each sphere leaves with its impact speed reversed (energy conservation).
  const std::string energy = "energy conservation of an elastic impact";
  expect_near({name + ": rebound velocity of sphere 1", "m/s", energy},
              system.balls().velocity_m_s[0].x(), -kSpeed_m_s, kElasticRebound * kSpeed_m_s);
  expect_near({name + ": rebound velocity of sphere 2", "m/s", energy},
              system.balls().velocity_m_s[1].x(), kSpeed_m_s, kElasticRebound * kSpeed_m_s);
}

TEST(ChungOoiTest1, ElasticHeadOnImpactOfTwoSpheresMatchesHertz) {
  const ScopedThreadCount serial(1);
  check_head_on({glass(), 10.70e3, 40.3e-6});
  check_head_on({limestone(), 7.108e3, 54.2e-6});
}

// ---------------------------------------------------------------------------------------------
// Test 2: elastic sphere on a rigid plane at 0.2 m/s.

void check_on_plane(const HeadOnCase& c) {
  SCOPED_TRACE(c.material.name);
  constexpr double kRadius_m = 0.10;
  constexpr double kSpeed_m_s = 0.2;
  const Material wall = rigid_wall_of(c.material);
  const double mass = sphere_mass_kg(c.material, kRadius_m);
  const HertzImpact ref =
      hertz_impact(hertz_modulus_Pa(c.material, wall), kRadius_m, mass, kSpeed_m_s);
  const std::string name = c.material.name;
  expect_relative({name + ": Hertz F_max against the published", "N", kPublishedSource},
                  ref.peak_force_N, c.published_peak_force_N, kPublishedRounding);
  expect_relative({name + ": Hertz t_c against the published", "s", kPublishedSource},
                  ref.contact_time_s, c.published_contact_time_s, kPublishedRounding);

  const double dt = ref.contact_time_s / kStepsPerContact;
  Balls balls;
  balls.add(Vec3(-0.1, kRadius_m + kSpeed_m_s * kApproachSteps * dt, 0.1), kRadius_m,
            c.material.density_kg_m3, Vec3(0.0, -kSpeed_m_s, 0.0));
  const PairProperties props{1.0, 0.0, 0.0, 0.0};  // elastic, frictionless
  const PairLaw law = make_pair_law(NormalLaw::hertz, RollingLaw::none, c.material, wall, props);
  DemSystem system(balls, law, law, {floor_plane(0.5)}, settings_without_gravity(dt, 0.6));
  system.set_wall_motion(0.0, 0.0);
  system.initialise();
  const ImpactRecord rec =
      run_impact(system, floor_overlap_m, 10 * static_cast<long>(kStepsPerContact));
  ASSERT_TRUE(rec.separated);

  const double force_error = rec.peak_force_N / ref.peak_force_N - 1.0;
  const double time_error = rec.duration_s() / ref.contact_time_s - 1.0;
  std::printf(
      "[chung-ooi 2] %-10s F_max %.4g N (Hertz %.4g, %+.2e)  t_c %.4g us (Hertz %.4g, %+.2e)\n",
      c.material.name.c_str(), rec.peak_force_N, ref.peak_force_N, force_error,
      rec.duration_s() * 1e6, ref.contact_time_s * 1e6, time_error);
  expect_relative({name + ": peak force F_max", "N", kHertzSource}, rec.peak_force_N,
                  ref.peak_force_N, kHertzTolerance, Bound::below);
  expect_relative({name + ": contact time t_c", "s", kHertzSource}, rec.duration_s(),
                  ref.contact_time_s, kHertzTolerance, Bound::below);
  expect_near({name + ": rebound velocity", "m/s", "energy conservation of an elastic impact"},
              system.balls().velocity_m_s[0].y(), kSpeed_m_s, kElasticRebound * kSpeed_m_s);
}

TEST(ChungOoiTest2, ElasticImpactOfSphereOnRigidPlaneMatchesHertz) {
  const ScopedThreadCount serial(1);
  check_on_plane({aluminium_alloy(), 11.37e3, 732e-6});
  check_on_plane({magnesium_alloy(), 7.23e3, 767e-6});
}

// ---------------------------------------------------------------------------------------------
// Tests 3 and 4: a 5 mm sphere at 3.9 m/s on a plane, normal or oblique.

constexpr double kSmallRadius_m = 0.0025;
constexpr double kImpactSpeed_m_s = 3.9;

struct Rebound {
  double normal_restitution;      // −v_n' / v_n of the centre
  double tangential_restitution;  // v_t' / v_t of the centre (no spin before the impact)
  double contact_point_ratio;     // v_c' / v_c, tangential velocity of the contact point
  double rebound_angle_deg;       // angle of the contact point's velocity to the normal, after
};

// Sphere of material m at kImpactSpeed_m_s, incidence angle from the normal, on the plane the law
// was made for (its E* gives the contact time that sets the step).
Rebound impact_on_plane(const Material& m, const PairLaw& law, double incidence_deg) {
  const double theta = incidence_deg * kRadPerDeg;
  const double vn = kImpactSpeed_m_s * std::cos(theta), vt = kImpactSpeed_m_s * std::sin(theta);
  const double mass = sphere_mass_kg(m, kSmallRadius_m);
  const double t_c = hertz_impact(law.elastic.E_star_Pa, kSmallRadius_m, mass, vn).contact_time_s;
  const double dt = t_c / kStepsPerContact;
  Balls balls;
  balls.add(Vec3(-0.005, kSmallRadius_m + vn * kApproachSteps * dt, 0.005), kSmallRadius_m,
            m.density_kg_m3, Vec3(vt, -vn, 0.0));
  DemSystem system(balls, law, law, {floor_plane(0.02)}, settings_without_gravity(dt, 0.03));
  system.set_wall_motion(0.0, 0.0);
  system.initialise();
  const ImpactRecord rec =
      run_impact(system, floor_overlap_m, 20 * static_cast<long>(kStepsPerContact));
  EXPECT_TRUE(rec.separated);
  const Vec3 v = system.balls().velocity_m_s[0];
  const Vec3 w = system.balls().omega_rad_s[0];
  const Vec3 contact_point_velocity = v + w.cross(Vec3(0.0, -kSmallRadius_m, 0.0));
  Rebound r{};
  r.normal_restitution = v.y() / vn;
  r.tangential_restitution = v.x() / vt;
  r.contact_point_ratio = contact_point_velocity.x() / vt;
  r.rebound_angle_deg = std::atan2(contact_point_velocity.x(), v.y()) * kDegPerRad;
  return r;
}

// The normal law's damping is the exact inverse of e(α) (contact_law.hpp), so the realised
// restitution differs from the input only by the time integration at dt = t_c/200; 1 % is the
// tolerance of the restitution requirement. The error is largest at small e (-0.57 % at e = 0.1):
// velocity Verlet evaluates the damping with the half-step velocity, a first-order error in dt.
constexpr double kRestitutionTolerance = 0.01;

TEST(ChungOoiTest3, RealisedRestitutionOfSphereOnPlaneEqualsInput) {
  const ScopedThreadCount serial(1);
  // The plane is of the sphere's own material: e must not depend on E*, m* or the speed.
  for (const Material& m : {aluminium_oxide(), cast_iron()}) {
    for (int k = 1; k <= 10; ++k) {
      const double e = 0.1 * k;
      const PairLaw law =
          make_pair_law(NormalLaw::hertz, RollingLaw::none, m, m, PairProperties{e, 0.0, 0.0, 0.0});
      const Rebound r = impact_on_plane(m, law, 0.0);
      std::printf("[chung-ooi 3] %-10s e_in %.2f  e_out %.5f (%+.2e)\n", m.name.c_str(), e,
                  r.normal_restitution, r.normal_restitution / e - 1.0);
      expect_relative({m.name + " e = " + std::to_string(e).substr(0, 3) + ": restitution", "",
                       "the input e (Chung & Ooi 2011 test 3)"},
                      r.normal_restitution, e, kRestitutionTolerance);
    }
  }
}

// Test 4, rigid-body impact theory for a solid sphere without initial spin (benchmarks.md):
// gross sliding throughout the impact when tan θ > (7/2) μ (1 + e_n); then the friction impulse is
// μ (1 + e_n) m v_n, so v_t' / v_t = 1 − μ (1 + e_n) / tan θ for the centre, and the contact point
// leaves at tan ψ = (tan θ − 3.5 μ (1 + e_n)) / e_n. Below that angle a rigid sphere's contact
// point sticks (e_t = 5/7, ψ = 0); an elastic one does not come to rest (see the no-slip test).
constexpr double kFriction = 0.092;
constexpr double kNormalRestitution = 0.98;
// e_t in gross sliding depends only on the normal impulse, which the law reproduces exactly, and
// on the friction limit; ψ depends on the tangential impulse relative to the incident tangential
// velocity, which tangential compliance changes near the threshold: the first step of 5° above it
// (35°) is already within 3 % (measured 1.7 % and 2.6 %; below 1 % from 40° on).
constexpr double kRigidBodyTolerance = 0.03;
constexpr double kFirstSlidingAngle_deg = 35.0;
// Sticking regime, 10-20°: the band in which the codes compared by Chung & Ooi (2011) scatter;
// measured by Kharaz, Gorham & Salman (2001): 0.675 at 9.8°, 0.599 at 20.2° (benchmarks.md).
constexpr double kStickingLowest = 0.5;
constexpr double kStickingHighest = 0.8;

double rigid_sliding_threshold_deg() {
  return std::atan(3.5 * kFriction * (1.0 + kNormalRestitution)) * kDegPerRad;
}
double rigid_tangential_restitution(double theta_deg) {
  return 1.0 - kFriction * (1.0 + kNormalRestitution) / std::tan(theta_deg * kRadPerDeg);
}
double rigid_rebound_angle_deg(double theta_deg) {
  return std::atan(
             (std::tan(theta_deg * kRadPerDeg) - 3.5 * kFriction * (1.0 + kNormalRestitution)) /
             kNormalRestitution) *
         kDegPerRad;
}

TEST(ChungOoiTest4, ObliqueImpactOnPlaneFollowsRigidBodyTheoryInGrossSliding) {
  const ScopedThreadCount serial(1);
  expect_near({"rigid-body sliding threshold", "deg", "benchmarks.md (Chung & Ooi 2011 test 4)"},
              rigid_sliding_threshold_deg(), 32.5, 0.05);
  for (const Material& m : {aluminium_oxide(), aluminium_alloy_test4()}) {
    const PairLaw law = make_pair_law(NormalLaw::hertz, RollingLaw::none, m, rigid_wall_of(m),
                                      PairProperties{kNormalRestitution, kFriction, 0.0, 0.0});
    for (int deg = 5; deg <= 85; deg += 5) {
      const double theta = deg;
      SCOPED_TRACE(m.name + ", incidence " + std::to_string(deg) + " deg");
      const Rebound r = impact_on_plane(m, law, theta);
      const bool sliding = theta > rigid_sliding_threshold_deg();
      const double et_ref = sliding ? rigid_tangential_restitution(theta) : 5.0 / 7.0;
      const double psi_ref = sliding ? rigid_rebound_angle_deg(theta) : 0.0;
      std::printf(
          "[chung-ooi 4] %-10s theta %2d  e_n %.4f  e_t %.4f (rigid %.4f, %+.2e)  psi %7.3f deg "
          "(rigid %6.3f)\n",
          m.name.c_str(), deg, r.normal_restitution, r.tangential_restitution, et_ref,
          r.tangential_restitution / et_ref - 1.0, r.rebound_angle_deg, psi_ref);
      const std::string at = m.name + " at " + std::to_string(deg) + " deg: ";
      const std::string rigid = "rigid-body impact theory (Chung & Ooi 2011 test 4)";
      expect_relative({at + "normal restitution e_n", "", "the input e_n"}, r.normal_restitution,
                      kNormalRestitution, kRestitutionTolerance);
      if (theta >= kFirstSlidingAngle_deg) {
        expect_relative({at + "tangential restitution e_t", "", rigid}, r.tangential_restitution,
                        et_ref, kRigidBodyTolerance);
        expect_relative({at + "rebound angle", "deg", rigid}, r.rebound_angle_deg, psi_ref,
                        kRigidBodyTolerance);
      }
      if (theta >= 10.0 && theta <= 20.0) {
        const std::string band =
            "scatter band of the codes in Chung & Ooi (2011); Kharaz et al. (2001) measured";
        expect_at_least({at + "e_t (sticking regime, lower bound)", "", band},
                        r.tangential_restitution, kStickingLowest, Bound::below);
        expect_at_most({at + "e_t (sticking regime, upper bound)", "", band},
                       r.tangential_restitution, kStickingHighest, Bound::below);
      }
      // Tangential compliance turns the contact point back: negative rebound angles (Maw, Barber
      // & Fawcett 1976; benchmarks.md), but no reversal beyond the incidence.
      if (theta >= 15.0 && theta < rigid_sliding_threshold_deg()) {
        const std::string maw = "Maw, Barber & Fawcett (1976): negative, no reversal";
        expect_at_most({at + "rebound angle (negative)", "deg", maw}, r.rebound_angle_deg, 0.0,
                       Bound::below);
        expect_at_least({at + "rebound angle (above -incidence)", "deg", maw}, r.rebound_angle_deg,
                        -theta, Bound::below);
      }
    }
  }
}

// The θ -> 0 end of test 4: with friction that never limits and no tangential damping, the
// contact point obeys the Hertz-Mindlin no-slip equations, integrated here with RK4 independently
// of the code: normal m δ'' = -(4/3) E* √R δ^{3/2}; tangential spring F = -k_t ξ with the Mindlin
// stiffness k_t = 8 G* √(R δ) (Mindlin 1949) on the contact point's displacement ξ, which lies at
// R - δ from the centre: ξ' = v + (R - δ) ω, m v' = F, I ω' = (R - δ) F. The result, the contact
// point's tangential velocity after / before, is close to +1 (the tangential spring completes
// about one period during the contact), which is why e_t at 5° lies far above the rigid 5/7.
struct NoSlipImpact {
  double mass_kg, radius_m, E_star_Pa, G_star_Pa, normal_speed_m_s;
};

double no_slip_contact_point_ratio(const NoSlipImpact& c) {
  const double m = c.mass_kg, R = c.radius_m, I = 0.4 * m * R * R;
  const double K = 4.0 / 3.0 * c.E_star_Pa * std::sqrt(R);
  const double t_c = hertz_impact(c.E_star_Pa, R, m, c.normal_speed_m_s).contact_time_s;
  const double h = t_c / 20000.0;
  // y = (δ, δ', v, ω, ξ), tangential quantities per unit incident tangential speed.
  using State = std::array<double, 5>;
  auto rhs = [&](const State& y) {
    const double d = std::max(y[0], 0.0);
    const double force = -8.0 * c.G_star_Pa * std::sqrt(R * d) * y[4];
    return State{y[1], -K * d * std::sqrt(d) / m, force / m, (R - d) * force / I,
                 y[2] + (R - d) * y[3]};
  };
  State y{0.0, c.normal_speed_m_s, 1.0, 0.0, 0.0};
  for (int step = 0; step < 1000000; ++step) {
    auto add = [&](const State& k, double f) {
      State r{};
      for (std::size_t i = 0; i < r.size(); ++i) r[i] = y[i] + f * k[i];
      return r;
    };
    const State k1 = rhs(y), k2 = rhs(add(k1, 0.5 * h)), k3 = rhs(add(k2, 0.5 * h)),
                k4 = rhs(add(k3, h));
    for (std::size_t i = 0; i < y.size(); ++i)
      y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    if (step > 10 && y[0] <= 0.0) break;
  }
  return y[2] + R * y[3];
}

// The equations are those the code integrates; velocity Verlet at t_c/200 against RK4 at
// t_c/20000 leaves O((dt/t_c)^2) ~ 1e-4. 0.2 % bounds that and still tells the lever arm R - δ
// from R (neglecting it shifts the result by 0.3 % and 1 % for these two materials).
constexpr double kNoSlipTolerance = 0.002;

TEST(ChungOoiTest4, NoSlipLimitFollowsHertzMindlinTheory) {
  const ScopedThreadCount serial(1);
  constexpr double kNeverLimiting = 1e3;
  constexpr double kIncidence_deg = 2.0;
  for (const Material& m : {aluminium_oxide(), aluminium_alloy_test4()}) {
    const Material plane = rigid_wall_of(m);
    const PairLaw law = make_pair_law(NormalLaw::hertz, RollingLaw::none, m, plane,
                                      PairProperties{1.0, kNeverLimiting, 0.0, 0.0}, 0.0, false);
    auto shear_modulus = [](const Material& x) {
      return x.youngs_modulus_Pa / (2.0 * (1.0 + x.poisson_ratio));
    };
    // 1/G* = (2 - ν1)/G1 + (2 - ν2)/G2 (Mindlin 1949).
    const double G_star = 1.0 / ((2.0 - m.poisson_ratio) / shear_modulus(m) +
                                 (2.0 - plane.poisson_ratio) / shear_modulus(plane));
    const double ref = no_slip_contact_point_ratio(
        {sphere_mass_kg(m, kSmallRadius_m), kSmallRadius_m, hertz_modulus_Pa(m, plane), G_star,
         kImpactSpeed_m_s * std::cos(kIncidence_deg * kRadPerDeg)});
    const Rebound r = impact_on_plane(m, law, kIncidence_deg);
    std::printf("[chung-ooi 4] %-10s no slip: v_c'/v_c %.5f (Hertz-Mindlin %.5f, %+.2e)\n",
                m.name.c_str(), r.contact_point_ratio, ref, r.contact_point_ratio / ref - 1.0);
    expect_relative({m.name + ": contact-point velocity ratio v_c'/v_c (no slip)", "",
                     "Hertz-Mindlin no-slip equations (Mindlin 1949), RK4"},
                    r.contact_point_ratio, ref, kNoSlipTolerance);
  }
}

}  // namespace
