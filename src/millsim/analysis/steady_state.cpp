#include "millsim/analysis/steady_state.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace millsim::analysis {

namespace {

constexpr std::size_t kMserBatch = 5;

std::vector<double> batch_means(std::span<const double> x, std::size_t batch) {
  std::vector<double> means;
  for (std::size_t k = 0; (k + 1) * batch <= x.size(); ++k) {
    double sum = 0.0;
    for (std::size_t i = k * batch; i < (k + 1) * batch; ++i) sum += x[i];
    means.push_back(sum / static_cast<double>(batch));
  }
  return means;
}

}  // namespace

std::size_t mser5_truncation(std::span<const double> x) {
  const std::vector<double> b = batch_means(x, kMserBatch);
  const std::size_t n = b.size();
  if (n < 2) return 0;
  // Sums over b[d..n) from the end, so that every d costs O(1).
  std::vector<double> sum(n + 1, 0.0), sum2(n + 1, 0.0);
  for (std::size_t i = n; i-- > 0;) {
    sum[i] = sum[i + 1] + b[i];
    sum2[i] = sum2[i + 1] + b[i] * b[i];
  }
  std::size_t best = 0;
  double best_mser = std::numeric_limits<double>::infinity();
  for (std::size_t d = 0; d <= n / 2; ++d) {
    const auto m = static_cast<double>(n - d);
    const double ss = std::max(0.0, sum2[d] - sum[d] * sum[d] / m);  // Σ (b − b̄)²
    const double mser = ss / (m * m);
    if (mser < best_mser) {
      best_mser = mser;
      best = d;
    }
  }
  return best * kMserBatch;
}

double batch_means_standard_error(std::span<const double> x, std::size_t batch) {
  if (batch == 0) return std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> b = batch_means(x, batch);
  const std::size_t k = b.size();
  if (k < 2) return std::numeric_limits<double>::quiet_NaN();
  double mean = 0.0;
  for (double v : b) mean += v / static_cast<double>(k);
  double var = 0.0;
  for (double v : b) var += (v - mean) * (v - mean) / static_cast<double>(k - 1);
  return std::sqrt(var / static_cast<double>(k));
}

}  // namespace millsim::analysis
