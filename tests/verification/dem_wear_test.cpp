// Wear of a wall by balls against the laws' own statements (benchmarks.md, wear):
//  - Archard (1953): a ball sliding at constant speed v on a plane under its weight m g wears
//    V = k m g v t / H. Frictionless, the ball keeps its speed; resting at the Hertz equilibrium
//    overlap, its load is m g to round-off, so V holds to 1e-9.
//  - Finnie (1960): one impact at speed v and angle α from the surface wears
//    V = (c/p) m v² f(α), f = sin 2α − 3 sin²α (tan α ≤ 1/3), cos²α / 3 above; largest at
//    α = ½ atan(2/3) ≈ 16.85°. Without gravity the ball meets the plane at its launch velocity,
//    so V holds to round-off.
//  - Mesh independence: the shell of a SALA mill slice faceted at 1° and at 2.5° wears the same
//    volume within the statistical error (three standard errors of the difference of batch
//    means over lifter passages, as the exact-walls test gates the torque).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../support/record_check.hpp"
#include "dem_impact.hpp"
#include "millsim/analysis/liner_wear.hpp"
#include "millsim/config/config.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/dem/wear.hpp"
#include "millsim/sim/scenario.hpp"
#include "millsim/sim/simulation.hpp"

namespace millsim::dem::testing {
namespace {

constexpr double kRadius_m = 0.01;
constexpr double kHardness_Pa = 5.0e9;
constexpr double kArchardK = 1.0e-4;
constexpr double kFinnieK_per_Pa = 6.0e-11;

Material steel() {
  return material("steel", 2.0e11, 0.30, 7800.0);
}

// Finnie's angle function written out again, so that the reference does not borrow the code.
double finnie_f(double alpha) {
  const double s = std::sin(alpha), c = std::cos(alpha);
  return std::tan(alpha) <= 1.0 / 3.0 ? std::sin(2.0 * alpha) - 3.0 * s * s : c * c / 3.0;
}

DemSystem ball_on_floor(const Balls& balls, const PairLaw& law, DemSettings settings) {
  return DemSystem(balls, law, law, {floor_plane(0.2)}, settings);
}

TEST(DemWear, ArchardVolumeOfASlidingBallUnderItsWeight) {
  const ScopedThreadCount serial(1);
  const Material m = steel();
  const PairLaw law =
      make_pair_law(NormalLaw::hertz, RollingLaw::none, m, m, PairProperties{0.5, 0.0, 0.0, 0.0});
  const double mass = sphere_mass_kg(m, kRadius_m);
  const double g = 9.80665;
  // Hertz equilibrium against the plane: m g = (4/3) E* √R δ^(3/2) (Johnson 1985, eq. 4.23).
  const double E_star = hertz_modulus_Pa(m, m);
  const double overlap =
      std::pow(3.0 * mass * g / (4.0 * E_star * std::sqrt(kRadius_m)), 2.0 / 3.0);
  const double speed = 0.2;
  Balls balls;
  balls.add(Vec3(0.0, kRadius_m - overlap, 0.0), kRadius_m, m.density_kg_m3, Vec3(speed, 0.0, 0.0));
  DemSettings settings = settings_without_gravity(1e-6, 0.5);
  settings.gravity_m_s2 = Vec3(0.0, -g, 0.0);
  settings.wear = {WearModel::archard, kArchardK, kHardness_Pa, 0.0, FinnieForm::impact};
  DemSystem system = ball_on_floor(balls, law, settings);
  system.initialise();
  analysis::LinerWear map(system.walls_body_frame(), {}, 7800.0);
  constexpr long kSteps = 20000;
  double volume = 0.0;
  for (long step = 1; step <= kSteps; ++step) {
    system.step(0.0, 0.0);
    for (const WallWear& w : system.wall_wear()) volume += w.volume_m3;
    map.add(system.wall_wear());
  }
  const double distance = speed * static_cast<double>(kSteps) * settings.dt_s;
  const double expected = kArchardK * mass * g * distance / kHardness_Pa;
  std::printf("[archard] slid %.4f m under %.5f N: V %.9e m³, expected %.9e (%+.2e)\n", distance,
              mass * g, volume, expected, volume / expected - 1.0);
  const std::string source = "Archard (1953), V = k F_n s / H";
  millsim::test::expect_relative({"worn volume of the sliding ball", "m³", source}, volume,
                                 expected, 1e-9);
  millsim::test::expect_relative({"worn volume booked on the plane's triangles", "m³", source},
                                 map.total_volume_m3(), expected, 1e-9);
}

// The volume one impact at speed v and angle α (deg, from the plane) wears off the floor.
double finnie_impact_volume(double alpha_deg, double speed) {
  const Material m = steel();
  const PairLaw law =
      make_pair_law(NormalLaw::hertz, RollingLaw::none, m, m, PairProperties{0.5, 0.3, 0.0, 0.0});
  const double alpha = alpha_deg * kPi / 180.0;
  const double dt = 2e-7;
  const Vec3 v(speed * std::cos(alpha), -speed * std::sin(alpha), 0.0);
  const double gap = -v.y() * 2.5 * dt;  // first touch at the third step
  Balls balls;
  balls.add(Vec3(0.0, kRadius_m + gap, 0.0), kRadius_m, m.density_kg_m3, v);
  DemSettings settings = settings_without_gravity(dt, 0.5);
  settings.wear = {WearModel::finnie, 0.0, 0.0, kFinnieK_per_Pa, FinnieForm::impact};
  DemSystem system = ball_on_floor(balls, law, settings);
  system.initialise();
  double volume = 0.0;
  for (int step = 0; step < 400; ++step) {
    system.step(0.0, 0.0);
    for (const WallWear& w : system.wall_wear()) volume += w.volume_m3;
  }
  return volume;
}

TEST(DemWear, FinnieVolumeOfOneImpactOverIncidenceAngles) {
  const ScopedThreadCount serial(1);
  const double speed = 2.0;
  const double mass = sphere_mass_kg(steel(), kRadius_m);
  const double scale = kFinnieK_per_Pa * mass * speed * speed;
  const std::string source = "Finnie (1960), V = (c/p) m v² f(α)";
  for (double alpha : {10.0, 16.845, 18.435, 30.0, 45.0, 60.0, 80.0, 90.0}) {
    const double volume = finnie_impact_volume(alpha, speed);
    const double expected = scale * finnie_f(alpha * kPi / 180.0);
    std::printf("[finnie] α %6.3f°: V %.9e m³, expected %.9e\n", alpha, volume, expected);
    // At 90° f vanishes: the gate is then absolute, round-off against the scale.
    millsim::test::expect_near(
        {"Finnie volume at " + std::to_string(alpha).substr(0, 6) + "°", "m³", source}, volume,
        expected, 1e-12 * scale);
  }
  // The angle of largest erosion, over 0.05° steps from 15° to 19°.
  double best_alpha = 0.0, best = 0.0;
  for (double alpha = 15.0; alpha <= 19.0 + 1e-9; alpha += 0.05) {
    const double volume = finnie_impact_volume(alpha, speed);
    if (volume > best) {
      best = volume;
      best_alpha = alpha;
    }
  }
  const double expected_alpha = 0.5 * std::atan(2.0 / 3.0) * 180.0 / kPi;
  std::printf("[finnie] largest erosion at %.2f° (Finnie: %.3f°)\n", best_alpha, expected_alpha);
  millsim::test::expect_near({"angle of largest erosion", "deg", source}, best_alpha,
                             expected_alpha, 0.05);
  millsim::test::expect_relative({"largest erosion, (√13 − 3)/2 of (c/p) m v²", "m³", source},
                                 best / scale, 0.5 * (std::sqrt(13.0) - 3.0), 1e-4);
}

// Shell wear volume of a SALA mill slice with its shell faceted at facet_deg: the mean per lifter
// passage and its standard error over the batches of the window.
struct ShellWear {
  double mean_m3 = 0.0, standard_error_m3 = 0.0;
  int batches = 0;
};

constexpr double kWindowStart_s = 0.8;
constexpr double kWindowEnd_s = 2.6;

ShellWear shell_wear(double facet_deg) {
  const auto cfg = millsim::config::load_config(
      std::filesystem::path(MILLSIM_SOURCE_DIR) / "cases/sala/dry.toml",
      {"mill.length_m=0.06", "drive.start_time_s=0.2", "drive.ramp_time_s=0.2",
       "contact.dt_fraction=0.15", "mill.wall_contact=\"facets\"",
       "mill.facet_angle_deg=" + std::to_string(facet_deg), "wear.model=\"archard\""});
  const millsim::sim::Scenario scenario = millsim::sim::build_scenario(cfg);
  millsim::sim::Simulation sim(scenario);
  auto& dem = sim.mutable_dem();
  const auto& drive = sim.drive();
  const double dt = dem.dt_s();
  std::size_t shell = 0;
  while (dem.walls_body_frame()[shell].name != "shell") ++shell;
  const double passage_s = 60.0 / (scenario.drive.speed_rpm * scenario.drum.lifters.count);
  const int batches = static_cast<int>((kWindowEnd_s - kWindowStart_s) / passage_s);
  std::vector<double> volume(static_cast<std::size_t>(batches), 0.0);
  dem.set_wall_motion(0.0, 0.0);
  dem.initialise();
  const auto steps = static_cast<long long>(kWindowStart_s / dt + batches * passage_s / dt);
  for (long long step = 1; step <= steps; ++step) {
    const double t = static_cast<double>(step) * dt;
    dem.step(drive.angle_at(t), drive.omega_at(t));
    if (t < kWindowStart_s) continue;
    const auto k = static_cast<std::size_t>((t - kWindowStart_s) / passage_s);
    if (k >= volume.size()) continue;
    for (const WallWear& w : dem.wall_wear())
      if (static_cast<std::size_t>(w.surface) == shell) volume[k] += w.volume_m3;
  }
  ShellWear out;
  out.batches = batches;
  for (double v : volume) out.mean_m3 += v / static_cast<double>(batches);
  double var = 0.0;
  for (double v : volume) var += (v - out.mean_m3) * (v - out.mean_m3) / (batches - 1.0);
  out.standard_error_m3 = std::sqrt(var / static_cast<double>(batches));
  return out;
}

TEST(DemWear, ShellWearDoesNotDependOnTheFacetAngle) {
  const ShellWear fine = shell_wear(1.0), coarse = shell_wear(2.5);
  const double se = std::hypot(fine.standard_error_m3, coarse.standard_error_m3);
  std::printf(
      "[wear mesh] shell wear per lifter passage: 1° %.4e ± %.2e m³, 2.5° %.4e ± %.2e m³ "
      "(%d batches); difference = %.2f standard errors\n",
      fine.mean_m3, fine.standard_error_m3, coarse.mean_m3, coarse.standard_error_m3, fine.batches,
      (fine.mean_m3 - coarse.mean_m3) / se);
  ASSERT_GE(fine.batches, 6);
  ASSERT_GT(fine.mean_m3, 0.0) << "the charge must wear the shell";
  ASSERT_GT(se, 0.0);
  ASSERT_LT(se, 0.2 * fine.mean_m3) << "the statistical error must be a real one";
  millsim::test::expect_near({"shell wear per lifter passage, 1° against 2.5° facets", "m³",
                              "three standard errors of the difference"},
                             fine.mean_m3, coarse.mean_m3, 3.0 * se);
}

}  // namespace
}  // namespace millsim::dem::testing
