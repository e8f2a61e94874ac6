// Cell binning of fluid and boundary particles for the SPH neighbour lists, with periodic axes.
#pragma once

#include <array>
#include <vector>

#include "millsim/core/types.hpp"

namespace millsim::sph {

class CellBins {
 public:
  CellBins() = default;
  // Cells of edge >= cell_m over [lower, upper]; a periodic axis wraps (at least 3 cells).
  CellBins(const Vec3& lower_m, const Vec3& upper_m, double cell_m, std::array<bool, 3> periodic,
           int dimension);

  // Bins the points of two sets (index j < first.size() is first[j], else second[j − size]);
  // returns the index of the first point outside the box, or -1.
  Index build(const std::vector<Vec3>& first, const std::vector<Vec3>& second);

  // The order of the points of `first` sorted by cell (valid after build()).
  std::vector<Index> first_in_cell_order() const;

  // x_a − x_b, by the nearest periodic image.
  Vec3 separation(const Vec3& a, const Vec3& b) const {
    Vec3 r = a - b;
    if (any_periodic_)
      for (int d = 0; d < 3; ++d)
        if (periodic_[d]) r[d] -= period_[d] * std::round(r[d] / period_[d]);
    return r;
  }
  // Wraps a position into the box along the periodic axes.
  void wrap(Vec3& p) const {
    if (!any_periodic_) return;
    for (int d = 0; d < 3; ++d)
      if (periodic_[d]) p[d] -= period_[d] * std::floor((p[d] - lower_[d]) / period_[d]);
  }

  // Calls f(j) for every binned point j in the cells around p's cell.
  template <class F>
  void for_each_near(const Vec3& p, const F& f) const {
    for_each_near_point(p, [&](Index j, const Vec3&) { f(j); });
  }
  // As for_each_near, with the point's position as binned, f(j, x_j): read in cell order, so a
  // scan of a set that is not itself sorted by cell (the boundary particles) reads memory in
  // sequence.
  // Cells numbered below first_cell are skipped: a half list over points binned in cell order
  // (first_in_cell_order) wants only partners of higher index, and every point of a lower cell
  // has a lower index.
  template <class F>
  void for_each_near_point(const Vec3& p, const F& f, int first_cell = 0) const {
    std::array<int, 3> c = cell_of(p);
    const int zr = dims_[2] > 1 ? 1 : 0;
    for (int dz = -zr; dz <= zr; ++dz) {
      int z = c[2] + dz;
      if (!wrap_index(z, 2)) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        int y = c[1] + dy;
        if (!wrap_index(y, 1)) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          int x = c[0] + dx;
          if (!wrap_index(x, 0)) continue;
          const int cell = (z * dims_[1] + y) * dims_[0] + x;
          if (cell < first_cell) continue;
          for (Index k = start_[cell]; k < start_[cell + 1]; ++k)
            f(sorted_[k], sorted_position_[k]);
        }
      }
    }
  }
  int cell_index(const Vec3& p) const {
    const std::array<int, 3> c = cell_of(p);
    return (c[2] * dims_[1] + c[1]) * dims_[0] + c[0];
  }
  // A periodic axis takes any coordinate, by its image in the box (a moving wall's boundary
  // particles follow their wall across the seam unwrapped).
  std::array<int, 3> cell_of(const Vec3& p) const {
    std::array<int, 3> c{};
    for (int d = 0; d < 3; ++d) {
      int v = static_cast<int>(std::floor((p[d] - lower_[d]) * inverse_cell_[d]));
      if (periodic_[d])
        c[d] = ((v % dims_[d]) + dims_[d]) % dims_[d];
      else
        c[d] = v < 0 ? 0 : (v >= dims_[d] ? dims_[d] - 1 : v);
    }
    return c;
  }

 private:
  bool wrap_index(int& v, int d) const {
    if (v >= 0 && v < dims_[d]) return true;
    if (!periodic_[d]) return false;
    v = (v + dims_[d]) % dims_[d];
    return true;
  }
  bool inside(const Vec3& p) const;

  Vec3 lower_ = Vec3::Zero(), upper_ = Vec3::Zero(), period_ = Vec3::Zero();
  Vec3 inverse_cell_ = Vec3::Ones();
  std::array<int, 3> dims_{1, 1, 1};
  std::array<bool, 3> periodic_{false, false, false};
  bool any_periodic_ = false;
  std::size_t first_count_ = 0;
  std::vector<Index> start_, sorted_;
  std::vector<Vec3> sorted_position_;  // the position of sorted_[k]
  std::vector<int> cell_;
};

}  // namespace millsim::sph
