// Uniform cell grid over a fixed box: bins points by cell (counting sort) for neighbour search.
#pragma once

#include <vector>

#include "millsim/core/types.hpp"

namespace millsim::spatial {

class CellGrid {
 public:
  // The box [lower, upper] is divided into cells of edge at least min_cell_m. periodic_z: the
  // cells wrap along z (the box's z extent is the period; at least 3 cells along it).
  CellGrid(const Vec3& lower_m, const Vec3& upper_m, double min_cell_m, bool periodic_z = false);

  // Bins the points; returns the index of the first point found outside the box, or -1.
  Index build(const std::vector<Vec3>& points_m);

  std::array<int, 3> cell_of(const Vec3& p) const;
  bool contains(const Vec3& p) const;
  int linear(int ix, int iy, int iz) const { return (iz * dims_[1] + iy) * dims_[0] + ix; }
  const std::array<int, 3>& dims() const { return dims_; }

  // Points in cell c are sorted_[cell_start_[c] .. cell_start_[c+1]).
  const std::vector<Index>& cell_start() const { return cell_start_; }
  const std::vector<Index>& sorted() const { return sorted_; }

  // Calls f(j) for each point j in the 27 cells around cell (ix, iy, iz).
  template <class F>
  void for_each_near(const std::array<int, 3>& cell, const F& f) const {
    for (int dz = -1; dz <= 1; ++dz) {
      int z = cell[2] + dz;
      if (periodic_z_) z = (z + dims_[2]) % dims_[2];
      if (z < 0 || z >= dims_[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = cell[1] + dy;
        if (y < 0 || y >= dims_[1]) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cell[0] + dx;
          if (x < 0 || x >= dims_[0]) continue;
          const int c = linear(x, y, z);
          for (Index k = cell_start_[c]; k < cell_start_[c + 1]; ++k) f(sorted_[k]);
        }
      }
    }
  }

 private:
  Vec3 lower_;
  Vec3 cell_size_;
  bool periodic_z_ = false;
  std::array<int, 3> dims_{};
  std::vector<Index> cell_start_;
  std::vector<Index> sorted_;
  std::vector<int> cell_of_point_;
};

}  // namespace millsim::spatial
