// SPH smoothing kernels of compact support 2h, in 2-D and 3-D: Wendland C2 and the cubic spline.
// Each gives W(r) and the gradient factor F(r) = W'(r)/r, so that ∇_a W_ab = F (x_a − x_b).
#pragma once

#include <string>

#include "millsim/core/constants.hpp"

namespace millsim::sph {

enum class KernelType { wendland_c2, cubic_spline };

// Wendland (1995) C2 function, normalised as in Dehnen & Aly (2012), Table 1:
// W = α_d (1 − q/2)⁴ (2q + 1) for q = r/h < 2, α_2 = 7/(4π h²), α_3 = 21/(16π h³).
// Free of the pairing instability at any neighbour number (Dehnen & Aly 2012, §3).
struct WendlandC2 {
  double h = 0.0, inv_h = 0.0, alpha = 0.0, grad_alpha = 0.0;
  WendlandC2(double h_m, int dimension)
      : h(h_m),
        inv_h(1.0 / h_m),
        alpha(dimension == 2 ? 7.0 / (4.0 * kPi * h_m * h_m)
                             : 21.0 / (16.0 * kPi * h_m * h_m * h_m)),
        grad_alpha(-5.0 * alpha / (h_m * h_m)) {}
  double support() const { return 2.0 * h; }
  double value(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    const double t2 = t * t;
    return alpha * t2 * t2 * (2.0 * q + 1.0);
  }
  // W'(r)/r = −5 α_d / h² (1 − q/2)³.
  double gradient_factor(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return grad_alpha * t * t * t;
  }
};

// Cubic B-spline (Monaghan & Lattanzio 1985; Monaghan 1992, eq. 2.6): W = σ_d w(q),
// w = 1 − 1.5q² + 0.75q³ (q < 1), 0.25(2 − q)³ (1 ≤ q < 2); σ_2 = 10/(7π h²), σ_3 = 1/(π h³).
struct CubicSpline {
  double h = 0.0, inv_h = 0.0, sigma = 0.0, grad_sigma = 0.0;
  CubicSpline(double h_m, int dimension)
      : h(h_m),
        inv_h(1.0 / h_m),
        sigma(dimension == 2 ? 10.0 / (7.0 * kPi * h_m * h_m) : 1.0 / (kPi * h_m * h_m * h_m)),
        grad_sigma(sigma / (h_m * h_m)) {}
  double support() const { return 2.0 * h; }
  double value(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    if (q < 1.0) return sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    const double t = 2.0 - q;
    return sigma * 0.25 * t * t * t;
  }
  // W'(r)/r = σ/h² (dw/dq)/q.
  double gradient_factor(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    if (q < 1.0) return grad_sigma * (-3.0 + 2.25 * q);
    const double t = 2.0 - q;
    return grad_sigma * (-0.75 * t * t / q);
  }
};

// Calls f(kernel) with the concrete kernel type, so that loops are compiled once per kernel.
template <class F>
decltype(auto) with_kernel(KernelType type, double h_m, int dimension, const F& f) {
  if (type == KernelType::cubic_spline) return f(CubicSpline(h_m, dimension));
  return f(WendlandC2(h_m, dimension));
}

inline std::string kernel_name(KernelType type) {
  return type == KernelType::cubic_spline ? "cubic_spline" : "wendland_c2";
}

}  // namespace millsim::sph
