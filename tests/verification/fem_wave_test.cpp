// Longitudinal wave in a slender bar: the arrival of a smooth pulse at two stations gives the bar
// velocity c = sqrt(E / rho) (5172 m/s for steel, ../shared/reference/benchmarks.md) within 1 %
// (the accuracy asked of the FE verification). The bar is 1 m long with a 5 mm square section, far
// thinner than the pulse (about 100 mm), so the lateral inertia correction (Rayleigh, ~ nu^2 pi^2
// (r / lambda)^2) is below 0.1 %.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/fem_box.hpp"
#include "../support/record_check.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/fem/system.hpp"

namespace millsim {
namespace {

using test::expect_relative;

double measured_bar_speed(fem::HexFormulation formulation) {
  const double L = 1.0, a = 0.005, E = 210e9, rho = 7850.0;
  const int n = 200;
  test::Box box = test::box_mesh(n, 1, 1, Vec3(L, a, a));
  fem::Material steel;
  steel.youngs_modulus_Pa = E;
  steel.poisson_ratio = 0.3;
  steel.density_kg_m3 = rho;
  fem::FeSettings settings;
  settings.hex = formulation;
  settings.gravity_m_s2 = Vec3::Zero();
  fem::FeSystem fe(box.mesh, steel, steel, settings);
  const double dt = fe.stable_dt_s();
  const double c_bar = std::sqrt(E / rho);
  std::printf("dt = %.4g s = %.3f h / c_p\n", dt, dt / ((L / n) / steel.wave_speed_m_s()));
  // Load: a sin^2 pulse of 40 elements' transit time on the end x = 0, pushing into the bar.
  const double pulse_s = 40.0 * (L / n) / c_bar;
  const std::vector<Index> end = test::nodes_on_plane(box.mesh, 0, 0.0);
  const double x1 = 0.3, x2 = 0.7;
  const std::vector<Index> s1 = test::nodes_on_plane(box.mesh, 0, x1);
  const std::vector<Index> s2 = test::nodes_on_plane(box.mesh, 0, x2);
  auto station_velocity = [&](const std::vector<Index>& nodes) {
    double v = 0.0;
    for (Index i : nodes) v += fe.velocities_m_s()[i].x();
    return v / static_cast<double>(nodes.size());
  };
  // Peak time of a velocity history sampled at t_k = (k + 1/2) dt, refined by a parabola through
  // the largest sample and its neighbours.
  auto peak_time = [&](const std::vector<double>& v) {
    std::size_t k = 1;
    for (std::size_t i = 1; i + 1 < v.size(); ++i)
      if (v[i] > v[k]) k = i;
    const double denom = v[k - 1] - 2.0 * v[k] + v[k + 1];
    const double shift = denom != 0.0 ? 0.5 * (v[k - 1] - v[k + 1]) / denom : 0.0;
    return (static_cast<double>(k) + 0.5 + shift) * dt;
  };
  std::vector<double> v1, v2;
  const long long steps = static_cast<long long>(0.9 * L / c_bar / dt);
  for (long long s = 0; s < steps; ++s) {
    const double t = static_cast<double>(s) * dt;
    const double load = t < pulse_s ? 1000.0 * std::pow(std::sin(kPi * t / pulse_s), 2) : 0.0;
    for (Index i : end) fe.applied_load_N[i] = Vec3(load / static_cast<double>(end.size()), 0, 0);
    fe.step(dt, 0.0, 0.0);
    v1.push_back(station_velocity(s1));
    v2.push_back(station_velocity(s2));
  }
  return (x2 - x1) / (peak_time(v2) - peak_time(v1));
}

TEST(FemWave, BarVelocityOnePointHex) {
  const double c = measured_bar_speed(fem::HexFormulation::reduced);
  const double c_ref = std::sqrt(210e9 / 7850.0);
  std::printf("bar wave, one-point hex: c = %.1f m/s (sqrt(E/rho) = %.1f)\n", c, c_ref);
  expect_relative({"one-point hex: bar wave speed", "m/s", "c = sqrt(E / rho) (benchmarks.md)"}, c,
                  c_ref, 0.01);
}

TEST(FemWave, BarVelocityFullyIntegratedHex) {
  const double c = measured_bar_speed(fem::HexFormulation::full);
  const double c_ref = std::sqrt(210e9 / 7850.0);
  std::printf("bar wave, 2x2x2 hex: c = %.1f m/s (sqrt(E/rho) = %.1f)\n", c, c_ref);
  expect_relative({"2x2x2 hex: bar wave speed", "m/s", "c = sqrt(E / rho) (benchmarks.md)"}, c,
                  c_ref, 0.01);
}

}  // namespace
}  // namespace millsim
