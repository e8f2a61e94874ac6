// Slabs along the mill axis (z): rank r owns the centres z in [cut[r-1], cut[r]), the first and
// the last slab open to -∞ and +∞ (docs/parallel.md: the charge moves in the cross-section, so axial
// slabs balance well).
#pragma once

#include <fmt/format.h>
#include <algorithm>
#include <limits>
#include <vector>

#include "millsim/core/error.hpp"

namespace millsim {

class Slabs {
 public:
  Slabs() = default;  // one slab: everything on rank 0
  explicit Slabs(std::vector<double> cuts_m) : cuts_(std::move(cuts_m)) {
    for (std::size_t k = 1; k < cuts_.size(); ++k)
      if (!(cuts_[k] > cuts_[k - 1]))
        throw Error(fmt::format("slab cuts must increase: cut {} at {} m, cut {} at {} m", k - 1,
                                cuts_[k - 1], k, cuts_[k]));
  }
  // `ranks` slabs of equal length over [z_min, z_max].
  static Slabs uniform(double z_min_m, double z_max_m, int ranks) {
    std::vector<double> cuts;
    for (int r = 1; r < ranks; ++r) cuts.push_back(z_min_m + (z_max_m - z_min_m) * r / ranks);
    return Slabs(std::move(cuts));
  }

  int ranks() const { return static_cast<int>(cuts_.size()) + 1; }
  const std::vector<double>& cuts_m() const { return cuts_; }
  int owner(double z_m) const {
    return static_cast<int>(std::upper_bound(cuts_.begin(), cuts_.end(), z_m) - cuts_.begin());
  }
  double lower_m(int r) const {
    return r == 0 ? -std::numeric_limits<double>::infinity() : cuts_[r - 1];
  }
  double upper_m(int r) const {
    return r == ranks() - 1 ? std::numeric_limits<double>::infinity() : cuts_[r];
  }
  // Distance along z from z to slab r (0 inside it).
  double distance_m(int r, double z_m) const {
    if (z_m < lower_m(r)) return lower_m(r) - z_m;
    if (z_m >= upper_m(r)) return z_m - upper_m(r);
    return 0.0;
  }

 private:
  std::vector<double> cuts_;
};

}  // namespace millsim
