// amplitude_spectrum against analytic references: on-bin sinusoids read their amplitude exactly,
// an off-bin one reads the Hann window's known scalloping response, white noise satisfies
// Parseval's theorem, and the scaling matches the DFT's definition summed directly.
#include "millsim/analysis/spectrum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <random>
#include <vector>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"

namespace {

using millsim::kPi;
using millsim::analysis::amplitude_spectrum;
using millsim::analysis::Spectrum;
using millsim::analysis::Window;

constexpr double kDt_s = 0.01;  // 100 Hz, the SALA sampling rate
constexpr double kTight = 1e-9;

// N samples of offset + Σ A_i sin(2π f_i t + φ_i), with f_i = bins_i/(N·dt).
struct Tone {
  double bins;  // frequency in bins (whole number: on a bin)
  double amplitude;
  double phase_rad = 0.0;
};
std::vector<double> tones(std::size_t n, const std::vector<Tone>& parts, double offset = 0.0) {
  std::vector<double> x(n, offset);
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& p : parts) {
      x[i] += p.amplitude *
              std::sin(2.0 * kPi * p.bins * static_cast<double>(i) / static_cast<double>(n) +
                       p.phase_rad);
    }
  }
  return x;
}

double variance(const std::vector<double>& x) {
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double sum = 0.0;
  for (double v : x) sum += (v - mean) * (v - mean);
  return sum / static_cast<double>(x.size());
}

TEST(Spectrum, FrequencyAxisIsBinsOverRecordLength) {
  for (std::size_t n : {8u, 9u, 1000u}) {
    const Spectrum s = amplitude_spectrum(std::vector<double>(n, 1.0), kDt_s);
    ASSERT_EQ(s.frequency_Hz.size(), n / 2 + 1);
    ASSERT_EQ(s.amplitude.size(), n / 2 + 1);
    for (std::size_t k = 0; k < s.frequency_Hz.size(); ++k) {
      EXPECT_NEAR(s.frequency_Hz[k], static_cast<double>(k) / (static_cast<double>(n) * kDt_s),
                  kTight);
    }
  }
}

TEST(Spectrum, TwoOnBinSinusoidsReadTheirAmplitudes) {
  const std::size_t n = 1000;  // 10 s at 100 Hz: 0.1 Hz bins
  const std::vector<double> x = tones(n, {{50.0, 3.0, 0.3}, {137.0, 0.5, 1.1}});
  for (Window window : {Window::rectangular, Window::hann}) {
    const Spectrum s = amplitude_spectrum(x, kDt_s, window);
    EXPECT_NEAR(s.frequency_Hz[50], 5.0, kTight);
    EXPECT_NEAR(s.frequency_Hz[137], 13.7, kTight);
    EXPECT_NEAR(s.amplitude[50], 3.0, kTight);
    EXPECT_NEAR(s.amplitude[137], 0.5, kTight);
    // Everywhere else: nothing (rectangular), or for Hann only the two neighbours of each tone,
    // at half the coherent gain, A/2 (its DFT is the bins −½, 1, −½ of ½).
    for (std::size_t k = 0; k < s.amplitude.size(); ++k) {
      double expected = 0.0;
      if (k == 50 || k == 137) continue;
      if (window == Window::hann && (k == 49 || k == 51)) expected = 1.5;
      if (window == Window::hann && (k == 136 || k == 138)) expected = 0.25;
      EXPECT_NEAR(s.amplitude[k], expected, kTight) << "bin " << k;
    }
  }
}

TEST(Spectrum, ConstantOffsetIsRemoved) {
  const std::vector<double> x = tones(512, {{20.0, 1.0}}, 250.0);
  for (Window window : {Window::rectangular, Window::hann}) {
    const Spectrum s = amplitude_spectrum(x, kDt_s, window);
    EXPECT_NEAR(s.amplitude[0], 0.0, kTight);
    EXPECT_NEAR(s.amplitude[20], 1.0, kTight);
  }
}

TEST(Spectrum, NyquistAndOddLengthLastBinsAreScaledRight) {
  // cos(πn) = (−1)^n is the Nyquist tone: it has no mirror bin, so it is not doubled.
  std::vector<double> alternating(64);
  for (std::size_t i = 0; i < alternating.size(); ++i) alternating[i] = i % 2 == 0 ? 2.0 : -2.0;
  const Spectrum nyquist = amplitude_spectrum(alternating, kDt_s, Window::rectangular);
  EXPECT_NEAR(nyquist.amplitude.back(), 2.0, kTight);
  EXPECT_NEAR(nyquist.frequency_Hz.back(), 0.5 / kDt_s, kTight);

  // With odd N the last bin, ⌊N/2⌋, is an ordinary one with a mirror: doubled.
  const std::size_t n = 63;
  const Spectrum odd = amplitude_spectrum(tones(n, {{31.0, 0.7, 0.4}}), kDt_s, Window::rectangular);
  EXPECT_NEAR(odd.amplitude.back(), 0.7, kTight);
}

// Hann response to a tone δ bins from the bin read, for N ≫ 1: |W(δ)|/W(0) = |sinc δ / (1 − δ²)|
// (Harris 1978), 8/(3π) ≈ 0.849 (−1.42 dB) at δ = ½, the worst case.
double hann_response(double offset_bins) {
  if (offset_bins == 0.0) return 1.0;
  const double x = kPi * offset_bins;
  return std::abs(std::sin(x) / x / (1.0 - offset_bins * offset_bins));
}

TEST(Spectrum, OffBinSinusoidWithHannLosesAtMostTheScallopingLoss) {
  const std::size_t n = 4096;
  const double amplitude = 2.0;
  const double worst_ratio = 8.0 / (3.0 * kPi);
  for (double offset : {0.1, 0.25, 0.4, 0.5}) {
    const double bins = 400.0 + offset;
    const Spectrum s = amplitude_spectrum(tones(n, {{bins, amplitude, 0.2}}), kDt_s);
    const double reading = s.amplitude[400];  // nearest bin (either one at δ = ½)
    EXPECT_GE(reading, worst_ratio * amplitude * (1.0 - 1e-4)) << "offset " << offset;
    EXPECT_LE(reading, amplitude) << "offset " << offset;
    // Finite N and the mirror image at −f shift the large-N response by O(1/N).
    EXPECT_NEAR(reading / amplitude, hann_response(offset), 1e-4) << "offset " << offset;
  }
}

TEST(Spectrum, WhiteNoiseSatisfiesParsevalWithRectangularWindow) {
  std::mt19937 rng(20240611);
  std::normal_distribution<double> noise(0.4, 1.5);
  for (std::size_t n : {1024u, 1001u}) {
    std::vector<double> x(n);
    for (double& v : x) v = noise(rng);
    const Spectrum s = amplitude_spectrum(x, kDt_s, Window::rectangular);
    // Inner bins hold a_k²/2 (a sinusoid's mean square); DC and, for even N, Nyquist hold a_k².
    double power = s.amplitude[0] * s.amplitude[0];
    for (std::size_t k = 1; k < s.amplitude.size(); ++k) {
      const bool nyquist = n % 2 == 0 && k == s.amplitude.size() - 1;
      power += s.amplitude[k] * s.amplitude[k] * (nyquist ? 1.0 : 0.5);
    }
    EXPECT_NEAR(power / variance(x), 1.0, kTight) << "N = " << n;
  }
}

TEST(Spectrum, MatchesTheDirectlySummedDft) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const std::size_t n = 90;  // not a power of two: kissfft's mixed radices 2, 3, 5
  std::vector<double> x(n);
  for (double& v : x) v = uniform(rng);
  double mean = 0.0;
  for (double v : x) mean += v / static_cast<double>(n);

  const Spectrum s = amplitude_spectrum(x, kDt_s, Window::hann);
  double weight_sum = 0.0;
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i) {
    w[i] = 0.5 * (1.0 - std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(n)));
    weight_sum += w[i];
  }
  for (std::size_t k = 0; k <= n / 2; ++k) {
    std::complex<double> sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      sum += w[i] * (x[i] - mean) *
             std::polar(1.0, -2.0 * kPi * static_cast<double>(k * i) / static_cast<double>(n));
    }
    const double scale = (k == 0 || k == n / 2) ? 1.0 : 2.0;
    EXPECT_NEAR(s.amplitude[k], scale * std::abs(sum) / weight_sum, kTight) << "bin " << k;
  }
}

TEST(Spectrum, BadInputThrows) {
  const std::vector<double> x(16, 1.0);
  EXPECT_THROW(amplitude_spectrum(x, 0.0), millsim::Error);
  EXPECT_THROW(amplitude_spectrum(x, -0.01), millsim::Error);
  EXPECT_THROW(amplitude_spectrum(x, std::numeric_limits<double>::quiet_NaN()), millsim::Error);
  EXPECT_THROW(amplitude_spectrum(x, std::numeric_limits<double>::infinity()), millsim::Error);
  EXPECT_THROW(amplitude_spectrum(std::vector<double>(3, 1.0), kDt_s), millsim::Error);
  EXPECT_THROW(amplitude_spectrum({}, kDt_s), millsim::Error);
  std::vector<double> with_nan = x;
  with_nan[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(amplitude_spectrum(with_nan, kDt_s), millsim::Error);
  EXPECT_NO_THROW(amplitude_spectrum(std::vector<double>(4, 1.0), kDt_s));
}

}  // namespace
