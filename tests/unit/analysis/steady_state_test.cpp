// The steady-state estimators against synthetic series of known transient and variance.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "millsim/analysis/steady_state.hpp"

namespace millsim::analysis {
namespace {

// AR(1) noise x_i = φ x_{i-1} + e_i of innovation σ_e: variance σ_e²/(1 − φ²); the variance of
// the mean of n samples tends to σ_e²/(1 − φ)² / n (Box & Jenkins, the long-run variance).
std::vector<double> ar1(std::size_t n, double phi, double sigma_e, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> e(0.0, sigma_e);
  std::vector<double> x(n);
  double v = e(rng) / std::sqrt(1.0 - phi * phi);  // started in its stationary distribution
  for (double& xi : x) {
    v = phi * v + e(rng);
    xi = v;
  }
  return x;
}

TEST(SteadyState, Mser5FindsTheEndOfAKnownTransient) {
  // A level of 20 reached after an exponential start from 0 (time constant 100 samples), on
  // AR(1) noise of standard deviation ~1: the transient is below 1 % of the level (0.2, a fifth
  // of the noise) after 460 samples. MSER-5 truncates where the bias stops paying for the
  // samples it removes: between the end of the steep part and the 1 % point.
  std::vector<double> x = ar1(4000, 0.5, 0.866, 7);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] += 20.0 * (1.0 - std::exp(-static_cast<double>(i) / 100.0));
  const std::size_t d = mser5_truncation(x);
  EXPECT_GE(d, 200U);
  EXPECT_LE(d, 700U);
  EXPECT_EQ(d % 5, 0U);
  // A stationary series is not truncated beyond its noise: a few batches at most.
  EXPECT_LE(mser5_truncation(ar1(4000, 0.5, 0.866, 8)), 200U);
}

TEST(SteadyState, BatchMeansRecoverTheStandardErrorOfAnAr1Mean) {
  // φ = 0.5, σ_e = 1: the standard error of the mean of n samples is 1/(1 − φ)/√n = 2/√n. With
  // batches of 200 (the correlation time is 1/ln 2 ≈ 1.4 samples) over 100 000 samples, the
  // estimate from 500 batches is within 3/√(2·499) ≈ 9.5 % of it (3 standard deviations of a
  // variance estimate's square root); over several seeds it must hold every time.
  const std::size_t n = 100000;
  const double expected = 2.0 / std::sqrt(static_cast<double>(n));
  for (unsigned seed : {1U, 2U, 3U, 4U, 5U}) {
    const double se = batch_means_standard_error(ar1(n, 0.5, 1.0, seed), 200);
    EXPECT_NEAR(se / expected, 1.0, 0.095) << "seed " << seed;
  }
  // Batches of one sample ignore the correlation: they underestimate it by √3 (φ = 0.5).
  const double naive = batch_means_standard_error(ar1(n, 0.5, 1.0, 1), 1);
  EXPECT_NEAR(naive / expected, 1.0 / std::sqrt(3.0), 0.05);
  EXPECT_TRUE(std::isnan(batch_means_standard_error(std::vector<double>(10, 1.0), 6)));
}

}  // namespace
}  // namespace millsim::analysis
