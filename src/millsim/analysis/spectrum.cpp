// Amplitude spectrum by Eigen's FFT (kissfft) with mean removal, window and coherent-gain scaling.
#include "millsim/analysis/spectrum.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <numeric>
#include <unsupported/Eigen/FFT>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"

namespace millsim::analysis {

namespace {

constexpr std::size_t kMinSamples = 4;

// Periodic (DFT-even) window: N points of a period-N taper, so its DFT is exactly three bins wide
// for Hann and an on-bin sinusoid sees the full coherent gain (Harris 1978).
std::vector<double> window_weights(Window window, std::size_t n) {
  std::vector<double> w(n, 1.0);
  if (window == Window::hann) {
    const double step_rad = 2.0 * kPi / static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) {
      w[i] = 0.5 * (1.0 - std::cos(step_rad * static_cast<double>(i)));
    }
  }
  return w;
}

}  // namespace

Spectrum amplitude_spectrum(const std::vector<double>& samples, double dt_s, Window window) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw Error(
        fmt::format("amplitude_spectrum: the sampling interval must be positive and "
                    "finite, got dt = {} s",
                    dt_s));
  }
  const std::size_t n = samples.size();
  if (n < kMinSamples) {
    throw Error(
        fmt::format("amplitude_spectrum: needs at least {} samples, got {}", kMinSamples, n));
  }
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw Error(fmt::format("amplitude_spectrum: {} samples are more than the FFT can take", n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(samples[i])) {
      throw Error(
          fmt::format("amplitude_spectrum: sample {} is {}, not a finite number", i, samples[i]));
    }
  }

  const double mean = std::accumulate(samples.begin(), samples.end(), 0.0) / static_cast<double>(n);
  const std::vector<double> w = window_weights(window, n);
  std::vector<double> tapered(n);
  for (std::size_t i = 0; i < n; ++i) tapered[i] = w[i] * (samples[i] - mean);
  const double weight_sum = std::accumulate(w.begin(), w.end(), 0.0);

  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);  // bins 0..⌊N/2⌋ only: the input is real
  std::vector<std::complex<double>> dft;
  fft.fwd(dft, tapered);

  const std::size_t bins = n / 2 + 1;
  const bool has_nyquist = n % 2 == 0;
  const double df_Hz = 1.0 / (static_cast<double>(n) * dt_s);
  Spectrum out;
  out.frequency_Hz.resize(bins);
  out.amplitude.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const bool single = k == 0 || (has_nyquist && k == bins - 1);  // bins without a mirror
    out.frequency_Hz[k] = static_cast<double>(k) * df_Hz;
    out.amplitude[k] = (single ? 1.0 : 2.0) * std::abs(dft[k]) / weight_sum;
  }
  return out;
}

}  // namespace millsim::analysis
