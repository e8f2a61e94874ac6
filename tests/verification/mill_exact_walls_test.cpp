// The exact shell and end walls against their facets: a slice of the SALA mill run both ways
// from the same placed charge gives the same mean drive torque within its statistical error. The
// facets lie at most R(1 − cos(θ/2)) = 5.7 µm inside the circle (θ = 1°) and the contact law is
// the same, so the mean torque may differ only by the chaos of the charge: the gate is three
// standard errors of the difference, each from batch means over lifter passages (the torque's
// dominant period; batches that long are nearly independent).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "millsim/config/config.hpp"
#include "millsim/sim/scenario.hpp"
#include "millsim/sim/simulation.hpp"

namespace {

struct MeanTorque {
  double mean_Nm = 0.0;
  double standard_error_Nm = 0.0;
  int batches = 0;
};

constexpr double kWindowStart_s = 0.8;
constexpr double kWindowEnd_s = 2.6;

MeanTorque mean_torque(const std::string& wall_contact) {
  const auto cfg = millsim::config::load_config(
      std::filesystem::path(MILLSIM_SOURCE_DIR) / "cases/sala/dry.toml",
      {"mill.length_m=0.06", "drive.start_time_s=0.2", "drive.ramp_time_s=0.2",
       "contact.dt_fraction=0.15", "mill.wall_contact=\"" + wall_contact + "\""});
  const millsim::sim::Scenario scenario = millsim::sim::build_scenario(cfg);
  millsim::sim::Simulation sim(scenario);
  auto& dem = sim.mutable_dem();
  const auto& drive = sim.drive();
  const double dt = dem.dt_s();
  // One batch per lifter passage at the set speed.
  const double passage_s = 60.0 / (scenario.drive.speed_rpm * scenario.drum.lifters.count);
  const int batches = static_cast<int>((kWindowEnd_s - kWindowStart_s) / passage_s);
  std::vector<double> sum(static_cast<std::size_t>(batches), 0.0);
  std::vector<long> count(sum.size(), 0);
  dem.set_wall_motion(0.0, 0.0);
  dem.initialise();
  const auto steps = static_cast<long long>(kWindowStart_s / dt + batches * passage_s / dt);
  for (long long step = 1; step <= steps; ++step) {
    const double t = static_cast<double>(step) * dt;
    dem.step(drive.angle_at(t), drive.omega_at(t));
    if (t < kWindowStart_s) continue;
    const auto k = static_cast<std::size_t>((t - kWindowStart_s) / passage_s);
    if (k >= sum.size()) continue;
    sum[k] += dem.drive_torque_Nm();
    ++count[k];
  }
  MeanTorque out;
  out.batches = batches;
  std::vector<double> means;
  for (std::size_t k = 0; k < sum.size(); ++k)
    means.push_back(sum[k] / static_cast<double>(count[k]));
  for (double m : means) out.mean_Nm += m / static_cast<double>(batches);
  double var = 0.0;
  for (double m : means)
    var += (m - out.mean_Nm) * (m - out.mean_Nm) / static_cast<double>(batches - 1);
  out.standard_error_Nm = std::sqrt(var / static_cast<double>(batches));
  return out;
}

}  // namespace

TEST(MillExactWalls, MeanTorqueOfExactAndFacetedWallsAgreesWithinTheStatisticalError) {
  const MeanTorque exact = mean_torque("exact");
  const MeanTorque facets = mean_torque("facets");
  const double se = std::hypot(exact.standard_error_Nm, facets.standard_error_Nm);
  std::printf(
      "[exact walls] mean torque exact %.5f ± %.5f N m, facets %.5f ± %.5f N m (%d "
      "batches each); difference %.5f N m = %.2f standard errors\n",
      exact.mean_Nm, exact.standard_error_Nm, facets.mean_Nm, facets.standard_error_Nm,
      exact.batches, exact.mean_Nm - facets.mean_Nm, (exact.mean_Nm - facets.mean_Nm) / se);
  ASSERT_GE(exact.batches, 6);
  ASSERT_GT(exact.mean_Nm, 0.0) << "the charge must load the drive";
  // The standard error must be a real one: not zero, and small against the mean.
  ASSERT_GT(se, 0.0);
  ASSERT_LT(se, 0.1 * exact.mean_Nm);
  EXPECT_LT(std::abs(exact.mean_Nm - facets.mean_Nm), 3.0 * se);
}
