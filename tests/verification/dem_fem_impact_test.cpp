// Balls on an FE structure (DEM–FEM coupling): a steel ball dropped on a thick FE steel block
// against Hertz theory, momentum conservation of ball plus block, multi-rate against lock-step
// stepping, and a ball resting on a supported FE plate whose static reaction is its weight.
//
// Hertz (Johnson 1985, eqs. 11.23-11.24) for a sphere of radius R on a flat body, reduced mass
// m* = m M / (m + M), E* = [(1 - ν1²)/E1 + (1 - ν2²)/E2]⁻¹, impact speed v:
//   δ_max = (15 m* v² / (16 E* √R))^(2/5),  F_max = 4/3 E* √R δ_max^(3/2),
//   t_c = 2.868 (m*² / (R E*² v))^(1/5).
// The contact law carries the local (Hertz) compliance of both bodies; the FE block adds its
// structural compliance, which for an element size h much larger than the contact radius
// a = √(R δ_max) (0.5 mm here) is of order F/(E h), a few per cent of δ_max at h = 10 mm and less
// for coarser meshes (docs/theory.md sec. 12 gives the study). Waves radiated into the block take
// O((v/c)^(3/5)) of the energy (Hunter 1957), < 1 % at 1 m/s. Hence the 5 % asked of the
// DEM–FEM coupling.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "../support/fem_box.hpp"
#include "../support/record_check.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/coupling/dem_fem.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/fem/system.hpp"
#include "../support/dem_fem_pair.hpp"

namespace millsim {
namespace {

using test::Bound;
using test::expect_at_most;
using test::expect_relative;

constexpr double kE_Pa = 200e9, kNu = 0.3, kRho = 7800.0;
constexpr double kRadius_m = 0.01;
constexpr double kSpeed_m_s = 1.0;

fem::Material fe_steel() {
  fem::Material m;
  m.youngs_modulus_Pa = kE_Pa;
  m.poisson_ratio = kNu;
  m.density_kg_m3 = kRho;
  return m;
}

dem::Material dem_steel() {
  dem::Material m;
  m.name = "steel";
  m.youngs_modulus_Pa = kE_Pa;
  m.poisson_ratio = kNu;
  m.density_kg_m3 = kRho;
  return m;
}

dem::PairLaw steel_law(double restitution) {
  dem::PairProperties props;
  props.restitution = restitution;
  props.sliding_friction = 0.3;
  return dem::make_pair_law(dem::NormalLaw::hertz, dem::RollingLaw::none, dem_steel(), dem_steel(),
                            props);
}

struct Impact {
  double peak_force_N = 0.0;
  double contact_time_s = 0.0;
  Vec3 momentum_before = Vec3::Zero(), momentum_after = Vec3::Zero();
  double ball_mass_kg = 0.0, block_mass_kg = 0.0;
  int substeps = 0;
  double dt_dem_s = 0.0, dt_fe_s = 0.0;
};

// A free steel block of side 2 a and height a (a = 50 mm) meshed with n x n x n/2 hexahedra, hit
// at the centre of its top face. dt_dem_s: the DEM step; the structure sub-steps within it
// (lockstep: the DEM takes the structure's step instead).
Impact drop_on_block(int n, double dt_dem_s, bool lockstep) {
  const double a = 0.05;
  test::Box box = test::box_mesh(n, n, n / 2, Vec3(2 * a, 2 * a, a), Vec3(-a, -a, -a));
  fem::FeSettings fs;
  fs.gravity_m_s2 = Vec3::Zero();
  fem::FeSystem fe(box.mesh, fe_steel(), fe_steel(), fs);
  fe.initialise(0.0, 0.0);

  Impact r;
  r.dt_fe_s = fe.stable_dt_s();
  double dt = dt_dem_s;
  if (lockstep) dt = std::min(dt, r.dt_fe_s);
  r.substeps = std::max(1, static_cast<int>(std::ceil(dt / r.dt_fe_s - 1e-9)));
  r.dt_dem_s = dt;

  dem::Balls balls;
  // Just above the top face, moving down.
  balls.add(Vec3(0.0, 0.0, kRadius_m + 1e-6), kRadius_m, kRho, Vec3(0.0, 0.0, -kSpeed_m_s));
  dem::DemSettings ds;
  ds.gravity_m_s2 = Vec3::Zero();
  ds.dt_s = dt;
  ds.domain_lower_m = Vec3::Constant(-0.2);
  ds.domain_upper_m = Vec3::Constant(0.2);
  const dem::PairLaw law = steel_law(1.0);
  dem::DemSystem dem(std::move(balls), law, law, {}, ds);
  coupling::DemFemContact contact(law, fe.contact_surface(), 1, kRadius_m);
  test::DemFemPair stepper(dem, fe, contact);
  stepper.initialise();

  auto momentum = [&] {
    Vec3 p = dem.balls().mass_kg[0] * dem.balls().velocity_m_s[0];
    for (std::size_t i = 0; i < fe.node_count(); ++i)
      p += fe.nodal_mass_kg()[i] * fe.velocities_m_s()[i];
    return p;
  };
  r.ball_mass_kg = dem.balls().mass_kg[0];
  r.block_mass_kg = fe.total_mass_kg();
  r.momentum_before = momentum();
  bool touched = false;
  double t = 0.0;
  int contact_steps = 0;
  while (t < 1e-3) {
    stepper.step();
    t += dt;
    const double f = contact.force_on_surface_N().norm();
    if (f > 0.0) {
      touched = true;
      ++contact_steps;
      r.peak_force_N = std::max(r.peak_force_N, f);
    } else if (touched) {
      break;
    }
  }
  r.contact_time_s = contact_steps * dt;
  r.momentum_after = momentum();
  return r;
}

struct Hertz {
  double peak_force_N, contact_time_s;
};

Hertz hertz(double m_eff) {
  const double E_star = 1.0 / (2.0 * (1.0 - kNu * kNu) / kE_Pa);
  const double sqrtR = std::sqrt(kRadius_m);
  const double v = kSpeed_m_s;
  const double delta = std::pow(15.0 * m_eff * v * v / (16.0 * E_star * sqrtR), 0.4);
  return {4.0 / 3.0 * E_star * sqrtR * std::pow(delta, 1.5),
          2.868 * std::pow(m_eff * m_eff / (kRadius_m * E_star * E_star * v), 0.2)};
}

TEST(DemFemImpact, BallOnThickSteelBlockFollowsHertz) {
  // Mesh study h = 20, 10, 5 mm (n = 5, 10, 20); the DEM step is t_c / 200. The method holds
  // where the elements are much larger than the contact radius (a = 0.5 mm): within 5 % of Hertz
  // at h = 20 and 10 mm (40 a and 20 a). Finer meshes begin to resolve the local deformation that
  // the Hertz law already contains, so the contact softens monotonically with refinement.
  double previous_peak = std::numeric_limits<double>::infinity();
  for (int n : {5, 10, 20}) {
    const Impact imp = drop_on_block(n, 0.35e-6, false);
    const double m_eff =
        imp.ball_mass_kg * imp.block_mass_kg / (imp.ball_mass_kg + imp.block_mass_kg);
    const Hertz h = hertz(m_eff);
    const double ef = imp.peak_force_N / h.peak_force_N - 1.0;
    const double et = imp.contact_time_s / h.contact_time_s - 1.0;
    std::printf(
        "h = %.1f mm: F_max %.1f N (Hertz %.1f, %+.2f %%), t_c %.2f us (Hertz %.2f, %+.2f %%), "
        "%d sub-steps of %.3g s\n",
        100.0 / n, imp.peak_force_N, h.peak_force_N, 100 * ef, imp.contact_time_s * 1e6,
        h.contact_time_s * 1e6, 100 * et, imp.substeps, imp.dt_fe_s);
    const std::string at = "h = " + std::to_string(100 / n) + " mm: ";
    const std::string hertz_source = "Hertz impact theory (Johnson 1985, eqs. 11.23-11.24)";
    if (n <= 10) {
      expect_relative({at + "peak force F_max", "N", hertz_source}, imp.peak_force_N,
                      h.peak_force_N, 0.05, Bound::below);
      expect_relative({at + "contact time t_c", "s", hertz_source}, imp.contact_time_s,
                      h.contact_time_s, 0.05, Bound::below);
    }
    expect_at_most({at + "F_max below Hertz (the structure only adds compliance)", "N",
                    "sanity: Hertz F_max as bound"},
                   imp.peak_force_N, h.peak_force_N, Bound::below);
    expect_at_most({at + "F_max below that of the coarser mesh", "N", "sanity: monotone softening"},
                   imp.peak_force_N, previous_peak, Bound::below);
    previous_peak = imp.peak_force_N;
    // Action equals minus reaction and the held loads give the same impulse: momentum is
    // conserved to round-off (relative to the ball's initial momentum).
    const double p0 = imp.ball_mass_kg * kSpeed_m_s;
    expect_at_most({at + "momentum change of ball and block", "kg m/s",
                    "momentum conservation (round-off bound 1e-9 p0)"},
                   (imp.momentum_after - imp.momentum_before).norm(), 1e-9 * p0, Bound::below);
  }
}

TEST(DemFemImpact, MultirateMatchesLockstep) {
  // DEM step t_c / 40 with the structure sub-stepping (h = 5 mm), against lock-step at the
  // structure's step: peak force within 1 %, the accuracy asked of the DEM–FEM coupling.
  const Impact multi = drop_on_block(20, 1.8e-6, false);
  const Impact lock = drop_on_block(20, 1.8e-6, true);
  std::printf("multirate: %d sub-steps, F_max %.2f N; lockstep: dt %.3g s, F_max %.2f N\n",
              multi.substeps, multi.peak_force_N, lock.dt_dem_s, lock.peak_force_N);
  ASSERT_GE(multi.substeps, 2);
  ASSERT_EQ(lock.substeps, 1);
  expect_relative({"multi-rate peak force", "N", "lock-step stepping at the structure's step"},
                  multi.peak_force_N, lock.peak_force_N, 0.01, Bound::below);
}

TEST(DemFemStatic, BallRestingOnPlateWeighsItsWeight) {
  // A steel ball on a 100 x 100 x 20 mm steel plate whose bottom face is held (driven at rest).
  // Ball and plate settle under gravity (contact damping e = 0.3, mass damping of the plate);
  // then the contact force equals m g, and the support reaction the weights of both.
  const double a = 0.05, thickness = 0.02;
  test::Box box =
      test::box_mesh(10, 10, 2, Vec3(2 * a, 2 * a, thickness), Vec3(-a, -a, -thickness));
  box.mesh.face_sets[fem::kDrivenSet] = box.mesh.face_sets["z0"];
  const Vec3 g(0.0, 0.0, -kStandardGravity_m_s2);
  fem::FeSettings fs;
  fs.gravity_m_s2 = g;
  fs.mass_damping_1_s = 2000.0;
  fem::FeSystem fe(box.mesh, fe_steel(), fe_steel(), fs);
  fe.initialise(0.0, 0.0);

  dem::Balls balls;
  balls.add(Vec3(0.003, -0.002, kRadius_m), kRadius_m, kRho);
  dem::DemSettings ds;
  ds.gravity_m_s2 = g;
  ds.dt_s = 1e-6;
  ds.domain_lower_m = Vec3::Constant(-0.2);
  ds.domain_upper_m = Vec3::Constant(0.2);
  const dem::PairLaw law = steel_law(0.3);
  dem::DemSystem dem(std::move(balls), law, law, {}, ds);
  coupling::DemFemContact contact(law, fe.contact_surface(), 1, kRadius_m);
  test::DemFemPair stepper(dem, fe, contact);
  stepper.initialise();
  double t = 0.0;
  while (t < 0.03) {
    stepper.step();
    t += ds.dt_s;
  }
  const double weight = dem.balls().mass_kg[0] * kStandardGravity_m_s2;
  const double contact_force = -contact.force_on_surface_N().z();
  const double support = fe.drive_force_N().z();  // the shell pushes the plate up
  const double plate_weight = fe.total_mass_kg() * kStandardGravity_m_s2;
  std::printf("ball weight %.6f N, contact %.6f N, support - plate weight %.6f N, |v| %.3g m/s\n",
              weight, contact_force, support - plate_weight, dem.balls().velocity_m_s[0].norm());
  expect_relative({"static contact force of a resting ball", "N", "the ball's weight m g"},
                  contact_force, weight, 0.005, Bound::below);
  expect_relative({"support reaction less the plate's weight", "N", "the ball's weight m g"},
                  support - plate_weight, weight, 0.005, Bound::below);
}

}  // namespace
}  // namespace millsim
