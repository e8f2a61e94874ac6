// Single-sided amplitude spectrum of a uniformly sampled real signal (torque, probe pressure,
// structure acceleration): which frequencies a signal holds and with what amplitude.
#pragma once

#include <vector>

namespace millsim::analysis {

// The taper applied before the transform. Both are DFT-even ("periodic") forms, so an on-bin
// sinusoid reads its exact amplitude after the coherent-gain correction.
enum class Window {
  // w_n = 1: no amplitude error on a bin, worst leakage off it (3.92 dB scalloping loss).
  rectangular,
  // w_n = ½(1 − cos(2πn/N)), n = 0..N−1: coherent gain ½, scalloping loss at most 1.42 dB
  // (a reading ≥ 8/(3π) ≈ 0.849 of the true amplitude) and fast-decaying side lobes
  // (Harris 1978, Table I).
  hann,
};

struct Spectrum {
  std::vector<double> frequency_Hz;  // f_k = k/(N·dt), k = 0..⌊N/2⌋
  std::vector<double> amplitude;     // peak amplitude, in the signal's unit
};

// Removes the mean, applies the window, takes the DFT X_k = Σ w_n x_n e^{−2πikn/N} (Eigen's FFT
// module, kissfft back end) and scales it to peak amplitude with the coherent-gain correction
// a_k = 2|X_k|/Σw_n (Heinzel, Rüdiger & Schilling 2002), so that A·sin(2πft) with f on a bin reads
// A there. The DC bin and, for even N, the Nyquist bin k = N/2 have no mirror image and are not
// doubled: a_k = |X_k|/Σw_n. With the rectangular window Parseval's theorem then reads
// variance = a_0² + Σ a_k²/2 + a_{N/2}² (inner bins halved).
// Any N ≥ 4 works; lengths with large prime factors are slower (kissfft is mixed-radix).
// Throws millsim::Error for dt_s ≤ 0 or not finite, fewer than 4 samples, or a sample that is not
// finite (naming its index).
Spectrum amplitude_spectrum(const std::vector<double>& samples, double dt_s,
                            Window window = Window::hann);

}  // namespace millsim::analysis
