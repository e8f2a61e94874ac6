// Slabs along the mill axis (z): rank r owns the centres z in [cut[r-1], cut[r]), the first and
// the last slab open to -∞ and +∞ (docs/parallel.md: the charge moves in the cross-section, so
// axial slabs balance well).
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
  // `ranks` slabs of equal length over [z_min, z_max]. periodic: the axis is periodic over
  // [z_min, z_max), the first and the last slab neighbours across the seam.
  static Slabs uniform(double z_min_m, double z_max_m, int ranks, bool periodic = false) {
    std::vector<double> cuts;
    for (int r = 1; r < ranks; ++r) cuts.push_back(z_min_m + (z_max_m - z_min_m) * r / ranks);
    Slabs slabs(std::move(cuts));
    if (periodic) {
      slabs.z_min_ = z_min_m;
      slabs.period_ = z_max_m - z_min_m;
    }
    return slabs;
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
  // Distance along z from z to slab r (0 inside it); on a periodic axis, of z's nearest image,
  // the first slab starting at z_min and the last ending a period later.
  double distance_m(int r, double z_m) const {
    if (!(period_ > 0.0)) return open_distance(lower_m(r), upper_m(r), z_m);
    const double lo = r == 0 ? z_min_ : cuts_[r - 1];
    const double hi = r == ranks() - 1 ? z_min_ + period_ : cuts_[r];
    return std::min({open_distance(lo, hi, z_m), open_distance(lo, hi, z_m - period_),
                     open_distance(lo, hi, z_m + period_)});
  }
  double period_m() const { return period_; }  // 0: not periodic

 private:
  static double open_distance(double lo, double hi, double z_m) {
    if (z_m < lo) return lo - z_m;
    if (z_m >= hi) return z_m - hi;
    return 0.0;
  }

  std::vector<double> cuts_;
  double z_min_ = 0.0, period_ = 0.0;
};

}  // namespace millsim
