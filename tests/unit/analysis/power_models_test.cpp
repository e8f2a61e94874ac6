// Mill power models against what is known without running them: the published critical-speed
// rule and the SALA charge assumed in cases/sala/dry.toml, published correlations evaluated by hand where they
// simplify, each model's geometry in limits that can be integrated by hand, and the trends the
// models are known to show (docs/theory.md sec. 16 lists the sources).
#include "millsim/analysis/power_models.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"

namespace {

using millsim::kDegPerRad;
using millsim::kPi;
using millsim::kRadPerDeg;
using millsim::kStandardGravity_m_s2;
using millsim::analysis::bond_rowland;
using millsim::analysis::charge_density_kg_m3;
using millsim::analysis::critical_speed_rad_s;
using millsim::analysis::hogg_fuerstenau;
using millsim::analysis::MillPowerInput;
using millsim::analysis::morrell_c_model;
using millsim::analysis::morrell_charge_ends;
using millsim::analysis::morrell_cylinder_power;
using millsim::analysis::MorrellCylinder;

constexpr double kG = kStandardGravity_m_s2;

// The SALA laboratory mill of the SALA reference case, docs/validation.md with its assumed dry charge: 20 mm steel balls at 30 %
// bed filling and 0.4 bed porosity.
MillPowerInput sala(double speed_fraction, double filling = 0.30) {
  MillPowerInput in;
  in.mill_diameter_m = 0.300;
  in.mill_length_m = 0.450;
  in.filling_fraction = filling;
  in.bed_porosity = 0.4;
  in.ball_density_kg_m3 = 7800.0;
  in.critical_speed_fraction = speed_fraction;
  return in;
}

double rpm(double omega_rad_s) {
  return omega_rad_s * 60.0 / (2.0 * kPi);
}

// Composite Simpson rule on [a, b] with n (even) intervals.
double simpson(const std::function<double(double)>& f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * f(a + i * h);
  return sum * h / 3.0;
}

// ---------------------------------------------------------------------------------------------
// Inputs shared by the models

TEST(PowerModels, CriticalSpeedIsTheDesignRule) {
  // N_c = 42.3/√D rpm (the SALA reference case, docs/validation.md; the constant is given to three figures, ±0.12 %), and the
  // SALA mill's 77 rpm.
  const double n_c_rpm = rpm(critical_speed_rad_s(0.300));
  EXPECT_NEAR(n_c_rpm, 42.3 / std::sqrt(0.300), 0.0012 * n_c_rpm);
  EXPECT_NEAR(n_c_rpm, 77.0, 0.5);
}

TEST(PowerModels, SalaChargeMassIsTheBallCount) {
  // 1367 balls of 20 mm steel (the assumed charge: ≈ 1370 at 30 % filling and 0.4 porosity). The count is
  // a whole number of balls, so the two masses agree to about one ball in 1367 (0.1 %).
  const double ball_mass_kg = 7800.0 * kPi / 6.0 * std::pow(0.020, 3);
  const double count_mass_kg = 1367.0 * ball_mass_kg;
  const auto hf = hogg_fuerstenau(sala(0.75), 35.0);
  EXPECT_NEAR(hf.charge_mass_kg, count_mass_kg, 1e-3 * count_mass_kg);
  const auto bond = bond_rowland(sala(0.75));
  EXPECT_NEAR(bond.ball_mass_kg, count_mass_kg, 1e-3 * count_mass_kg);
  EXPECT_DOUBLE_EQ(charge_density_kg_m3(sala(0.75)), 7800.0 * 0.6);
}

// ---------------------------------------------------------------------------------------------
// Morrell's C-model

TEST(PowerModels, MorrellEndsAtLowSpeedAreTheCorrelationsByHand) {
  // At J = 0.3, φ = 0.5 the centrifuging term e^(-19.42 (0.35·3.064 − 0.5)) = 1.5e-5 vanishes:
  // θ_T = 2.5307·0.9796 + π/2 = 4.049870 rad (232.04°, i.e. 37.96° before 6 o'clock), and
  // θ_S = π/2 − 2.479074·[(0.3386 + 0.05205) + (1.54 − 1.28365)·0.3] = 0.411692 rad (23.59°
  // above the horizontal, 113.59° from 6 o'clock). Morrell (1996, part 2).
  const auto ends = morrell_charge_ends(0.30, 0.50);
  EXPECT_NEAR(ends.toe_deg, 4.049870 * kDegPerRad - 270.0, 0.01);
  EXPECT_NEAR(ends.shoulder_deg, 0.411692 * kDegPerRad + 90.0, 0.01);
}

TEST(PowerModels, MorrellChargeCentrifugesAboveTheCriticalFraction) {
  // φ_c = 0.35 (3.364 − J) = 1.0724 at J = 0.3: at and above it toe and shoulder meet at the top.
  const auto ends = morrell_charge_ends(0.30, 1.08);
  EXPECT_NEAR(ends.toe_deg, -180.0, 1e-9);
  EXPECT_NEAR(ends.shoulder_deg, 180.0, 1e-9);
}

TEST(PowerModels, MorrellShoulderRisesWithSpeedWhileTheToeStays) {
  // Morrell (1996, part 2) and the measurements of Liddell & Moys (1988): the shoulder climbs
  // with speed, the toe barely moves below ≈ 85 % of critical.
  const auto slow = morrell_charge_ends(0.30, 0.50);
  double previous = slow.shoulder_deg;
  for (double phi = 0.55; phi <= 0.951; phi += 0.05) {
    const auto ends = morrell_charge_ends(0.30, phi);
    EXPECT_GT(ends.shoulder_deg, previous) << "phi = " << phi;
    previous = ends.shoulder_deg;
    if (phi <= 0.801) {
      EXPECT_NEAR(ends.toe_deg, slow.toe_deg, 2.0) << "phi = " << phi;
    }
  }
}

TEST(PowerModels, MorrellTermsReduceToTheRigidSectorWithoutAnInnerSurface) {
  // With r_i = 0 the speed is v = ωr throughout: the lifting term is ω times the gravity torque
  // of a full sector from toe to shoulder, ρ g L r_m³/3 (cos ψ_T − cos ψ_S); the kinetic term is
  // ∫ ½ ρ L (ωr)³ dr = ρ L ω³ r_m⁴ / 8; the pool term is the lifting term with ρ_p and the pool.
  MorrellCylinder c;
  c.radius_m = 0.15;
  c.length_m = 0.45;
  c.rotation_rev_s = 1.0;
  c.inner_radius_m = 0.0;
  c.zero_velocity_ratio = 0.85;  // irrelevant when r_i = 0
  c.charge_density_kg_m3 = 4680.0;
  c.slurry_density_kg_m3 = 1500.0;
  c.toe_deg = -40.0;
  c.shoulder_deg = 130.0;
  c.slurry_toe_deg = -70.0;
  const auto t = morrell_cylinder_power(c);
  const double omega = 2.0 * kPi * c.rotation_rev_s;
  const double moment = kG * c.length_m * std::pow(c.radius_m, 3) / 3.0;
  const double cos_toe = std::cos(-40.0 * kRadPerDeg);
  EXPECT_NEAR(t.potential_W, omega * 4680.0 * moment * (cos_toe - std::cos(130.0 * kRadPerDeg)),
              1e-9);
  EXPECT_NEAR(t.pool_W, omega * 1500.0 * moment * (std::cos(-70.0 * kRadPerDeg) - cos_toe), 1e-9);
  EXPECT_LT(t.pool_W, 0.0);  // a pool above the toe leans against the rotation
  EXPECT_NEAR(t.kinetic_W, 4680.0 * c.length_m * std::pow(omega, 3) * std::pow(0.15, 4) / 8.0,
              1e-9);
}

TEST(PowerModels, MorrellClosedFormIsItsVelocityProfileIntegral) {
  // Morrell (1996, part 1): v(r) = 2π N r_m (r − z r_i)/(r_m − z r_i) on [r_i, r_m]; power to lift
  // = ρ_c g L (sin θ_S − sin θ_T) ∫ v r dr, kinetic = ½ ρ_c L ∫ v³ dr. Integrated numerically here.
  MorrellCylinder c;
  c.radius_m = 0.15;
  c.length_m = 0.45;
  c.rotation_rev_s = 0.965;
  c.inner_radius_m = 0.104;
  c.zero_velocity_ratio = 0.8507;
  c.charge_density_kg_m3 = 4680.0;
  c.toe_deg = -38.2;
  c.shoulder_deg = 137.3;
  c.slurry_toe_deg = c.toe_deg;
  const auto t = morrell_cylinder_power(c);
  const double rm = c.radius_m;
  const double zri = c.zero_velocity_ratio * c.inner_radius_m;
  const auto v = [&](double r) {
    return 2.0 * kPi * c.rotation_rev_s * rm * (r - zri) / (rm - zri);
  };
  const double drop = std::cos(c.toe_deg * kRadPerDeg) - std::cos(c.shoulder_deg * kRadPerDeg);
  const double lift = c.charge_density_kg_m3 * kG * c.length_m * drop *
                      simpson([&](double r) { return v(r) * r; }, c.inner_radius_m, rm, 2000);
  const double kinetic =
      0.5 * c.charge_density_kg_m3 * c.length_m *
      simpson([&](double r) { return std::pow(v(r), 3); }, c.inner_radius_m, rm, 2000);
  EXPECT_NEAR(t.potential_W, lift, 1e-9 * lift);
  EXPECT_NEAR(t.kinetic_W, kinetic, 1e-9 * kinetic);
  EXPECT_DOUBLE_EQ(t.pool_W, 0.0);
}

TEST(PowerModels, MorrellChargeRestsInContactAtVeryLowSpeed) {
  // t_c grows as 1/N while the fall time t_f does not: β → 1, and r_i tends to the radius of a
  // charge spread over the whole sector, r_m √(1 − 2πJ/(ψ_S − ψ_T)). The ends are given: at such
  // speeds the correlations' sector is narrower than the bed at rest.
  auto in = sala(0.005);
  in.toe_deg = -40.0;
  in.shoulder_deg = 140.0;  // a half turn: 2πJ/π = 0.6
  const auto r = morrell_c_model(in);
  EXPECT_GT(r.in_charge_fraction, 0.998);
  EXPECT_LT(r.in_charge_fraction, 1.0);
  EXPECT_NEAR(r.inner_radius_m, 0.15 * std::sqrt(1.0 - 0.6), 1e-3 * 0.15);
  EXPECT_NEAR(r.mean_radius_m, 0.075 * (1.0 + std::sqrt(1.0 - 0.6)), 1e-12);
  EXPECT_NEAR(r.zero_velocity_ratio, std::pow(0.7, 0.4532), 1e-12);
}

TEST(PowerModels, MorrellNetPowerRisesWithSpeedAndPeaksNearNinetyPercent) {
  // Morrell (1996); Napier-Munn et al. (1996) ch. 6: net power grows almost in proportion to
  // speed at normal speeds, flattens, and falls once the charge starts to centrifuge; for ball
  // mills the maximum lies at 80–95 % of critical.
  double best_phi = 0.0;
  double best_W = 0.0;
  double previous_W = 0.0;
  for (int i = 50; i <= 100; ++i) {
    const double phi = 0.01 * i;
    const double p = morrell_c_model(sala(phi)).net_W;
    if (phi <= 0.85) {
      EXPECT_GT(p, previous_W) << "phi = " << phi;
    }
    if (p > best_W) {
      best_W = p;
      best_phi = phi;
    }
    previous_W = p;
  }
  EXPECT_GE(best_phi, 0.80);
  EXPECT_LE(best_phi, 0.95);
  // Flattening: the relative gain from 80 to 90 % is less than half that from 50 to 60 %.
  const auto net = [](double phi) { return morrell_c_model(sala(phi)).net_W; };
  EXPECT_LT(net(0.90) / net(0.80) - 1.0, 0.5 * (net(0.60) / net(0.50) - 1.0));
}

TEST(PowerModels, MorrellPowerAgainstFillingPeaksNearHalfFull) {
  // Power against ball load peaks at J ≈ 0.4–0.55 (Morrell 1996, part 2; the same maximum as
  // Bond's V_p (3.2 − 3 V_p) at 0.53 and the half-filled segment of Hogg & Fuerstenau).
  double best_j = 0.0;
  double best_W = 0.0;
  for (int i = 10; i <= 70; ++i) {
    const double j = 0.01 * i;
    const double p = morrell_c_model(sala(0.75, j)).net_W;
    if (p > best_W) {
      best_W = p;
      best_j = j;
    }
  }
  EXPECT_GE(best_j, 0.40);
  EXPECT_LE(best_j, 0.55);
}

TEST(PowerModels, MorrellSlurryInTheVoidsScalesWithTheChargeDensity) {
  // Without a pool every term is proportional to ρ_c, and the charge shape does not depend on
  // it: water filling the voids (U = 1) raises the power by (4680 + 0.4·1000)/4680.
  auto wet = sala(0.75);
  wet.slurry_density_kg_m3 = 1000.0;
  wet.interstitial_filling = 1.0;
  const auto dry_r = morrell_c_model(sala(0.75));
  const auto wet_r = morrell_c_model(wet);
  EXPECT_DOUBLE_EQ(wet_r.charge_density_kg_m3, 5080.0);
  EXPECT_NEAR(wet_r.charge_motion_W / dry_r.charge_motion_W, 5080.0 / 4680.0, 1e-12);
  EXPECT_DOUBLE_EQ(wet_r.terms.pool_W, 0.0);
  EXPECT_DOUBLE_EQ(wet_r.slurry_toe_deg, wet_r.toe_deg);
}

TEST(PowerModels, MorrellPoolAtTheTrunnionLevelTurnsTheMillForward) {
  // Overflow discharge with a trunnion of half the mill radius: the pool stands r_m/2 below the
  // axis and meets the shell at asin(1/2) − 90° = −60° (Morrell's θ_TO = π + asin(r_t/r_m)).
  // Its term is the lifting term with ρ_p and (cos ψ_TO − cos ψ_T) for (cos ψ_T − cos ψ_S).
  auto in = sala(0.75);
  in.slurry_density_kg_m3 = 1400.0;
  in.interstitial_filling = 1.0;
  in.trunnion_radius_m = 0.075;
  const auto r = morrell_c_model(in);
  EXPECT_NEAR(r.slurry_toe_deg, -60.0, 1e-9);
  EXPECT_LT(r.terms.pool_W, 0.0);
  const double toe = r.toe_deg * kRadPerDeg;
  const double expected_ratio =
      1400.0 * (std::cos(-60.0 * kRadPerDeg) - std::cos(toe)) /
      (r.charge_density_kg_m3 * (std::cos(toe) - std::cos(r.shoulder_deg * kRadPerDeg)));
  EXPECT_NEAR(r.terms.pool_W / r.terms.potential_W, expected_ratio, 1e-12);
  EXPECT_DOUBLE_EQ(r.net_W, 1.26 * (r.terms.potential_W + r.terms.pool_W + r.terms.kinetic_W));

  // A level below the charge toe lies inside the charge: no pool.
  auto low = in;
  low.trunnion_radius_m.reset();
  low.slurry_toe_deg = -20.0;
  const auto no_pool = morrell_c_model(low);
  EXPECT_DOUBLE_EQ(no_pool.terms.pool_W, 0.0);
  EXPECT_DOUBLE_EQ(no_pool.slurry_toe_deg, no_pool.toe_deg);
}

TEST(PowerModels, MorrellUsesGivenChargeEnds) {
  auto in = sala(0.75);
  in.toe_deg = -45.0;
  in.shoulder_deg = 140.0;
  const auto r = morrell_c_model(in);
  EXPECT_DOUBLE_EQ(r.toe_deg, -45.0);
  EXPECT_DOUBLE_EQ(r.shoulder_deg, 140.0);
  // t_f from the mean radius and the drop between the ends, by hand.
  const double drop = std::cos(-45.0 * kRadPerDeg) - std::cos(140.0 * kRadPerDeg);
  EXPECT_NEAR(r.flight_time_s, std::sqrt(2.0 * r.mean_radius_m * drop / kG), 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Hogg & Fuerstenau

TEST(PowerModels, HoggFuerstenauHalfFullMillIsTheHalfDisc) {
  // J = 0.5: the segment is a half disc, centroid 4R/(3π) from the axis, torque
  // M g r_c sin α = ρ π R² L/2 · g · 4R/(3π) · sin α = (2/3) ρ g L R³ sin α; α = 30° halves it.
  auto in = sala(0.75, 0.5);
  const auto r = hogg_fuerstenau(in, 30.0);
  const double rho = 4680.0;
  const double radius = 0.15;
  EXPECT_NEAR(r.segment_half_angle_deg, 90.0, 1e-9);
  EXPECT_NEAR(r.centroid_radius_m, 4.0 * radius / (3.0 * kPi), 1e-12);
  const double torque = rho * kG * 0.45 * std::pow(radius, 3) / 3.0;
  EXPECT_NEAR(r.torque_Nm, torque, 1e-9 * torque);
  EXPECT_NEAR(r.net_W, 0.75 * critical_speed_rad_s(0.300) * torque, 1e-9 * r.net_W);
}

TEST(PowerModels, HoggFuerstenauSegmentGeometryAtSixtyDegrees) {
  // A segment of half-angle 60° holds J = (2π/3 − sin 120°)/(2π) of the disc; its first moment
  // about the centre is (2/3)(R sin 60°)³ per unit length.
  const double j = (2.0 * kPi / 3.0 - std::sin(120.0 * kRadPerDeg)) / (2.0 * kPi);
  const auto r = hogg_fuerstenau(sala(0.75, j), 40.0);
  EXPECT_NEAR(r.segment_half_angle_deg, 60.0, 1e-9);
  const double c = 0.15 * std::sin(60.0 * kRadPerDeg);
  EXPECT_NEAR(r.centroid_radius_m, (2.0 / 3.0) * c * c * c / (kPi * 0.15 * 0.15 * j), 1e-12);
}

TEST(PowerModels, HoggFuerstenauScalesAsDiameterToTheTwoAndAHalf) {
  // At a fixed fraction of critical speed, filling and α, P = ω M g r_c sin α ∝ D^(-1/2)·D²·D,
  // the D^2.5 L law of Hogg & Fuerstenau (1972) and of Bond; and P ∝ sin α.
  auto big = sala(0.75);
  big.mill_diameter_m = 4.0 * 0.300;
  const double small_W = hogg_fuerstenau(sala(0.75), 35.0).net_W;
  EXPECT_NEAR(hogg_fuerstenau(big, 35.0).net_W / small_W, 32.0, 1e-9);
  EXPECT_NEAR(hogg_fuerstenau(sala(0.75), 90.0).net_W / small_W, 1.0 / std::sin(35.0 * kRadPerDeg),
              1e-12);
}

TEST(PowerModels, HoggFuerstenauPowerAgainstFillingPeaksAtHalfFull) {
  // sin³θ, with 2θ − sin 2θ = 2πJ, is largest at θ = 90°: J = 0.5.
  double best_j = 0.0;
  double best_W = 0.0;
  for (int i = 5; i <= 95; ++i) {
    const double p = hogg_fuerstenau(sala(0.75, 0.01 * i), 35.0).net_W;
    if (p > best_W) {
      best_W = p;
      best_j = 0.01 * i;
    }
  }
  EXPECT_NEAR(best_j, 0.50, 1e-9);
}

TEST(PowerModels, HoggFuerstenauDefaultAngleIsTheToeShoulderChord) {
  // The chord from −40° to +130° (from 6 o'clock) is inclined at (−40 + 130)/2 = 45°.
  auto in = sala(0.75);
  in.toe_deg = -40.0;
  in.shoulder_deg = 130.0;
  const auto chord = hogg_fuerstenau(in);
  EXPECT_NEAR(chord.repose_angle_deg, 45.0, 1e-12);
  EXPECT_NEAR(chord.torque_Nm, hogg_fuerstenau(in, 45.0).torque_Nm, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Bond / Rowland

TEST(PowerModels, RowlandAtOneMetreAndNinetyPercentByHand) {
  // D = 1 m removes D^0.3 and C_s = 0.9 makes 2^(9 − 10 C_s) = 1:
  // kW_b = 4.879 · (3.2 − 1.2) · 0.9 · (1 − 0.1) = 7.90398 kW/t (Rowland 1982).
  MillPowerInput in = sala(0.90, 0.40);
  in.mill_diameter_m = 1.0;
  in.mill_length_m = 1.5;
  const auto r = bond_rowland(in);
  EXPECT_NEAR(r.specific_power_W_kg, 4.879 * 2.0 * 0.9 * 0.9, 1e-12);
  EXPECT_DOUBLE_EQ(r.ball_size_factor_W_kg, 0.0);
  const double mass_kg = 4680.0 * 0.40 * 0.25 * kPi * 1.0 * 1.5;
  EXPECT_NEAR(r.net_W, r.specific_power_W_kg * mass_kg, 1e-9 * r.net_W);
}

TEST(PowerModels, RowlandPeaksAtFiftyThreePercentLoadAndNinetyFourPercentSpeed) {
  // Mill power ∝ V_p (3.2 − 3 V_p): largest at V_p = 3.2/6 = 0.533 (Bond's "about 50 %"). The
  // speed factor C_s (1 − 0.1·2^(10 C_s − 9)) is largest where 0.1·2^(10 C_s − 9)(1 + 10 C_s ln 2)
  // = 1, which by hand is C_s = 0.941.
  double best_v = 0.0;
  double best_W = 0.0;
  for (int i = 100; i <= 900; ++i) {
    const double p = bond_rowland(sala(0.75, 0.001 * i)).net_W;
    if (p > best_W) {
      best_W = p;
      best_v = 0.001 * i;
    }
  }
  EXPECT_NEAR(best_v, 3.2 / 6.0, 0.001);
  double best_c = 0.0;
  best_W = 0.0;
  for (int i = 500; i <= 1100; ++i) {
    const double p = bond_rowland(sala(0.001 * i)).net_W;
    if (p > best_W) {
      best_W = p;
      best_c = 0.001 * i;
    }
  }
  EXPECT_NEAR(best_c, 0.941, 0.002);
}

TEST(PowerModels, RowlandBallSizeFactorAboveThreePointThreeMetres) {
  // S_s = 1.102 (B − 12.5 D)/50.8 kW/t: 60 mm balls in a 4 m mill give 1.102 · 10/50.8.
  MillPowerInput in = sala(0.75, 0.40);
  in.mill_diameter_m = 4.0;
  in.mill_length_m = 6.0;
  EXPECT_THROW(bond_rowland(in), millsim::InputError);  // the factor needs the ball size
  in.ball_diameter_m = 0.060;
  const auto r = bond_rowland(in);
  EXPECT_NEAR(r.ball_size_factor_W_kg, 1.102 * 10.0 / 50.8, 1e-12);
  in.mill_diameter_m = 3.2;  // below 3.3 m the factor is not applied
  EXPECT_DOUBLE_EQ(bond_rowland(in).ball_size_factor_W_kg, 0.0);
}

// ---------------------------------------------------------------------------------------------
// Bad input

// Every model rejects the input with a millsim::InputError that names the field.
void expect_rejected(const MillPowerInput& in, const std::string& key) {
  const std::function<void()> calls[] = {
      [&] { morrell_c_model(in); }, [&] { hogg_fuerstenau(in, 35.0); }, [&] { bond_rowland(in); }};
  for (const auto& call : calls) {
    try {
      call();
      ADD_FAILURE() << "no error for " << key;
    } catch (const millsim::InputError& e) {
      EXPECT_EQ(e.key(), key);
      EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos) << e.what();
    }
  }
}

TEST(PowerModels, RejectsBadInputNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double j : {0.0, 1.0, -0.2, 1.3, nan}) {
    auto in = sala(0.75);
    in.filling_fraction = j;
    expect_rejected(in, "filling_fraction");
  }
  for (const double d : {-0.3, 0.0, nan}) {
    auto in = sala(0.75);
    in.mill_diameter_m = d;
    expect_rejected(in, "mill_diameter_m");
  }
  for (const double phi : {0.0, -0.5, nan}) {
    auto in = sala(phi);
    expect_rejected(in, "critical_speed_fraction");
  }
  auto in = sala(0.75);
  in.mill_length_m = -1.0;
  expect_rejected(in, "mill_length_m");
  in = sala(0.75);
  in.bed_porosity = 1.0;
  expect_rejected(in, "bed_porosity");
  in = sala(0.75);
  in.interstitial_filling = 1.5;
  expect_rejected(in, "interstitial_filling");
  in = sala(0.75);
  in.interstitial_filling = 1.0;  // slurry without a density
  expect_rejected(in, "slurry_density_kg_m3");
  in = sala(0.75);
  in.toe_deg = -40.0;  // a toe without a shoulder
  expect_rejected(in, "shoulder_deg");
  in.shoulder_deg = 30.0;  // a shoulder below the toe
  expect_rejected(in, "shoulder_deg");
  in = sala(0.75);
  in.trunnion_radius_m = 0.2;  // wider than the mill
  in.slurry_density_kg_m3 = 1000.0;
  expect_rejected(in, "trunnion_radius_m");

  EXPECT_THROW(critical_speed_rad_s(-1.0), millsim::InputError);
  EXPECT_THROW(morrell_charge_ends(1.2, 0.75), millsim::InputError);
  EXPECT_THROW(morrell_c_model(sala(0.75), 0.0), millsim::InputError);   // k
  EXPECT_THROW(hogg_fuerstenau(sala(0.75), 95.0), millsim::InputError);  // α
  // Morrell's correlations give too narrow a sector for a high filling at low speed.
  EXPECT_THROW(morrell_c_model(sala(0.50, 0.60)), millsim::InputError);
}

}  // namespace
