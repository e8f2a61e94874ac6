#include "millsim/sph/neighbours.hpp"

#include <fmt/format.h>
#include <cmath>

#include "millsim/core/error.hpp"

namespace millsim::sph {

namespace {
constexpr long long kMaxCells = 50'000'000;
}

CellBins::CellBins(const Vec3& lower_m, const Vec3& upper_m, double cell_m,
                   std::array<bool, 3> periodic, int dimension)
    : lower_(lower_m), upper_(upper_m), period_(upper_m - lower_m), periodic_(periodic) {
  if (!(cell_m > 0.0)) throw Error("SPH cell bins: cell size must be positive");
  long long total = 1;
  for (int d = 0; d < 3; ++d) {
    if (!(upper_[d] > lower_[d])) throw Error("SPH cell bins: empty domain box");
    if (dimension == 2 && d == 2) {
      dims_[d] = 1;
      periodic_[d] = false;
    } else {
      // On a periodic axis the cells tile the period exactly.
      dims_[d] = std::max(1, static_cast<int>(std::floor(period_[d] / cell_m)));
      if (periodic_[d] && dims_[d] < 3)
        throw Error(
            fmt::format("SPH: the periodic length {} m along axis {} must be at least "
                        "three kernel supports ({} m)",
                        period_[d], d, 3.0 * cell_m));
    }
    inverse_cell_[d] = dims_[d] / period_[d];
    total *= dims_[d];
    any_periodic_ = any_periodic_ || periodic_[d];
  }
  if (total > kMaxCells)
    throw Error(
        fmt::format("SPH: {} neighbour cells for the domain box; the box is too large for "
                    "the particle spacing",
                    total));
  start_.assign(static_cast<std::size_t>(total) + 1, 0);
}

bool CellBins::inside(const Vec3& p) const {
  for (int d = 0; d < 3; ++d) {
    if (periodic_[d] || (dims_[d] == 1 && d == 2)) continue;
    if (!(p[d] >= lower_[d] && p[d] <= upper_[d])) return false;
  }
  return true;
}

Index CellBins::build(const std::vector<Vec3>& first, const std::vector<Vec3>& second) {
  first_count_ = first.size();
  const std::size_t n = first.size() + second.size();
  cell_.resize(n);
  std::fill(start_.begin(), start_.end(), 0);
  Index outside = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = i < first.size() ? first[i] : second[i - first.size()];
    if (outside < 0 && !inside(p)) outside = static_cast<Index>(i);
    const auto c = cell_of(p);
    cell_[i] = (c[2] * dims_[1] + c[1]) * dims_[0] + c[0];
    ++start_[cell_[i] + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  sorted_.resize(n);
  std::vector<Index> fill(start_.begin(), start_.end() - 1);
  sorted_position_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Index k = fill[cell_[i]]++;
    sorted_[k] = static_cast<Index>(i);
    sorted_position_[k] = i < first.size() ? first[i] : second[i - first.size()];
  }
  return outside;
}

std::vector<Index> CellBins::first_in_cell_order() const {
  std::vector<Index> order;
  order.reserve(first_count_);
  for (Index j : sorted_)
    if (static_cast<std::size_t>(j) < first_count_) order.push_back(j);
  return order;
}

}  // namespace millsim::sph
