#include "millsim/sim/charge_sizes.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"

namespace millsim::sim {

namespace {

double drum_volume_m3(const Scenario& s) {
  const double r = s.mill_radius_m();
  return kPi * r * r * s.drum.length_m;
}

// Largest double below 2^63, so that llround of anything smaller fits a long long.
constexpr double kMaxCountAsDouble = 9.2e18;
// Intervals of the tabulated number distribution of a by-mass form: the trapezoid rule's relative
// error in its moments is below 1e-7 for the exponents of the schema.
constexpr int kTableIntervals = 4096;

bool by_mass(const ChargeSpec& c) {
  return c.distribution == SizeDistribution::gaudin_schuhmann ||
         c.distribution == SizeDistribution::rosin_rammler;
}

// The mass density dF/dd of a by-mass form, up to a constant: Gaudin–Schuhmann F = (d/b)^m,
// Rosin–Rammler F = 1 − exp(−(d/d63)^n).
double mass_density(const ChargeSpec& c, double d) {
  const double m = c.size_exponent;
  if (c.distribution == SizeDistribution::gaudin_schuhmann) return std::pow(d, m - 1.0);
  const double x = d / c.rosin_rammler_size_m;
  return std::pow(x, m - 1.0) * std::exp(-std::pow(x, m));
}

// The number distribution of a by-mass form on [diameter_min, diameter_max]: the number density
// is the mass density over the ball mass, ∝ f_M(d)/d³, integrated into the cumulative fraction.
struct NumberTable {
  std::vector<double> d_m, cdf;  // cdf[i]: number fraction of balls smaller than d_m[i]
  double mean_d3_m3 = 0.0, mean_d_m = 0.0;
};

NumberTable number_table(const ChargeSpec& c) {
  NumberTable t;
  const double a = c.diameter_min_m, b = c.diameter_max_m;
  const auto density = [&](double d) { return mass_density(c, d) / (d * d * d); };
  double number = 0.0, mass = 0.0, length = 0.0;
  t.d_m.push_back(a);
  t.cdf.push_back(0.0);
  const double h = (b - a) / kTableIntervals;
  for (int i = 1; i <= kTableIntervals; ++i) {
    const double d0 = a + (i - 1) * h, d1 = a + i * h;
    number += 0.5 * h * (density(d0) + density(d1));
    mass += 0.5 * h * (mass_density(c, d0) + mass_density(c, d1));
    length += 0.5 * h * (d0 * density(d0) + d1 * density(d1));
    t.d_m.push_back(d1);
    t.cdf.push_back(number);
  }
  for (double& f : t.cdf) f /= number;
  t.mean_d3_m3 = mass / number;  // E_N[d³] = ∫ f_M / ∫ f_M d⁻³
  t.mean_d_m = length / number;
  return t;
}

// The diameter below which the number fraction u of the balls lies.
double quantile(const NumberTable& t, double u) {
  const auto it = std::lower_bound(t.cdf.begin(), t.cdf.end(), u);
  if (it == t.cdf.begin()) return t.d_m.front();
  if (it == t.cdf.end()) return t.d_m.back();
  const std::size_t i = static_cast<std::size_t>(it - t.cdf.begin());
  const double f = (u - t.cdf[i - 1]) / (t.cdf[i] - t.cdf[i - 1]);
  return t.d_m[i - 1] + f * (t.d_m[i] - t.d_m[i - 1]);
}

bool single_size(const ChargeSpec& c) {
  return !(c.diameter_max_m > c.diameter_min_m);
}

// E[d³] of the size distribution (number-weighted); a list is counted elsewhere.
double mean_cubed_diameter(const ChargeSpec& c) {
  if (c.distribution == SizeDistribution::mono) return std::pow(c.diameter_m, 3);
  if (single_size(c)) return std::pow(c.diameter_min_m, 3);
  if (c.distribution == SizeDistribution::uniform) {
    const double a = c.diameter_min_m, b = c.diameter_max_m;
    return (std::pow(b, 4) - std::pow(a, 4)) / (4.0 * (b - a));
  }
  return number_table(c).mean_d3_m3;
}

// Balls of each size of a list by mass: the filling's ball volume shared by mass.
std::vector<double> list_counts(const Scenario& s) {
  const ChargeSpec& c = s.charge;
  std::vector<double> n;
  if (c.mass_fractions.empty()) {
    for (long long k : c.counts) n.push_back(static_cast<double>(k));
    return n;
  }
  const double solid_m3 = c.filling_fraction * (1.0 - c.bed_porosity) * drum_volume_m3(s);
  for (std::size_t i = 0; i < c.sizes_m.size(); ++i)
    n.push_back(solid_m3 * c.mass_fractions[i] / (kPi / 6.0 * std::pow(c.sizes_m[i], 3)));
  return n;
}

long long rounded(double n) {
  // Beyond the range of long long (balls of a nanometre): saturate instead of overflowing.
  if (!(n < kMaxCountAsDouble)) return std::numeric_limits<long long>::max();
  return static_cast<long long>(std::llround(n));
}

}  // namespace

std::string count_key(const ChargeSpec& c) {
  return c.distribution == SizeDistribution::list && c.mass_fractions.empty()
             ? "charge.counts"
             : "charge.filling_fraction";
}
std::string count_value(const ChargeSpec& c) {
  return count_key(c) == "charge.counts" ? fmt::format("[{}]", fmt::join(c.counts, ", "))
                                         : fmt::format("{:g}", c.filling_fraction);
}

double ball_count_estimate(const Scenario& s) {
  const auto& c = s.charge;
  if (c.distribution == SizeDistribution::list) {
    double n = 0.0;
    for (double k : list_counts(s)) n += k;
    return n;
  }
  const double v_ball = kPi / 6.0 * mean_cubed_diameter(c);
  return c.filling_fraction * (1.0 - c.bed_porosity) * drum_volume_m3(s) / v_ball;
}

long long ball_count_for_filling(const Scenario& s) {
  if (s.charge.distribution != SizeDistribution::list) return rounded(ball_count_estimate(s));
  long long n = 0;
  for (double k : list_counts(s)) {
    const long long r = rounded(k);
    if (r > std::numeric_limits<long long>::max() - n) return std::numeric_limits<long long>::max();
    n += r;
  }
  return n;
}

double charge_solid_volume_m3(const Scenario& s) {
  const auto& c = s.charge;
  if (c.distribution != SizeDistribution::list)
    return c.filling_fraction * (1.0 - c.bed_porosity) * drum_volume_m3(s);
  const std::vector<double> n = list_counts(s);
  double v = 0.0;
  for (std::size_t i = 0; i < n.size(); ++i) v += n[i] * kPi / 6.0 * std::pow(c.sizes_m[i], 3);
  return v;
}

double mean_diameter_m(const Scenario& s) {
  const auto& c = s.charge;
  switch (c.distribution) {
    case SizeDistribution::mono:
      return c.diameter_m;
    case SizeDistribution::uniform:
      return 0.5 * (c.diameter_min_m + c.diameter_max_m);
    case SizeDistribution::list: {
      const std::vector<double> n = list_counts(s);
      double total = 0.0, sum = 0.0;
      for (std::size_t i = 0; i < n.size(); ++i) {
        total += n[i];
        sum += n[i] * c.sizes_m[i];
      }
      return total > 0.0 ? sum / total : c.sizes_m.front();
    }
    case SizeDistribution::gaudin_schuhmann:
    case SizeDistribution::rosin_rammler:
      return single_size(c) ? c.diameter_min_m : number_table(c).mean_d_m;
  }
  return c.diameter_m;
}

std::vector<double> ball_diameters(const Scenario& s) {
  const auto& c = s.charge;
  const long long n = ball_count_for_filling(s);
  if (n < 1)
    throw InputError(count_key(c), count_value(c), "a filling that holds at least one ball");
  if (n > c.max_balls)
    throw InputError(count_key(c), count_value(c),
                     fmt::format("a charge of at most charge.max_balls = {} balls ({} requested)",
                                 c.max_balls, n));
  std::vector<double> d;
  d.reserve(static_cast<std::size_t>(n));
  if (c.distribution == SizeDistribution::list) {
    const std::vector<double> counts = list_counts(s);
    for (std::size_t i = 0; i < c.sizes_m.size(); ++i)
      d.insert(d.end(), static_cast<std::size_t>(rounded(counts[i])), c.sizes_m[i]);
  } else if (c.distribution == SizeDistribution::uniform) {
    std::mt19937_64 rng(s.seed);
    std::uniform_real_distribution<double> u(c.diameter_min_m, c.diameter_max_m);
    for (long long i = 0; i < n; ++i) d.push_back(u(rng));
  } else if (by_mass(c)) {
    // Equally spaced quantiles of the number distribution, then shuffled: the sizes follow the
    // distribution exactly (to 1/N), in no order of size.
    if (single_size(c)) {
      d.assign(static_cast<std::size_t>(n), c.diameter_min_m);
    } else {
      const NumberTable t = number_table(c);
      for (long long i = 0; i < n; ++i)
        d.push_back(quantile(t, (static_cast<double>(i) + 0.5) / static_cast<double>(n)));
      std::mt19937_64 rng(s.seed);
      std::shuffle(d.begin(), d.end(), rng);
    }
  } else {
    d.assign(static_cast<std::size_t>(n), c.diameter_m);
  }
  return d;
}

}  // namespace millsim::sim
