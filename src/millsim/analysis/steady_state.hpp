// Where a series becomes stationary, and the standard error of its mean: what a mean torque needs
// to be quoted with (torque meter, studies).
#pragma once

#include <cstddef>
#include <span>

namespace millsim::analysis {

// MSER-5 (White 1997, Simulation 69:323; White, Cobb & Spratt 2000): the series in batches of 5,
// the truncation d (in batches) that minimises the marginal standard error
// MSER(d) = Σ_{i≥d} (b_i − b̄_d)² / (n − d)², searched over the first half. Returns the index of
// the first sample to keep (a multiple of 5; 0 for a series shorter than two batches).
std::size_t mser5_truncation(std::span<const double> x);

// Standard error of the mean of x by the means of consecutive batches of `batch` samples (whole
// batches only, from the start): s_b / √k over the k batch means. NaN for fewer than two batches.
// Batches much longer than the series' correlation time make the means nearly independent.
double batch_means_standard_error(std::span<const double> x, std::size_t batch);

}  // namespace millsim::analysis
