#include "millsim/spatial/cell_grid.hpp"

#include <algorithm>
#include <cmath>

#include "millsim/core/error.hpp"

namespace millsim::spatial {

namespace {
constexpr long kMaxCells = 50'000'000;  // refuse grids that would not fit in memory
}

CellGrid::CellGrid(const Vec3& lower_m, const Vec3& upper_m, double min_cell_m, bool periodic_z)
    : lower_(lower_m), periodic_z_(periodic_z) {
  if (!(min_cell_m > 0.0)) throw Error("cell grid: cell size must be positive");
  long total = 1;
  for (int d = 0; d < 3; ++d) {
    const double extent = upper_m[d] - lower_m[d];
    if (!(extent > 0.0)) throw Error("cell grid: empty box");
    dims_[d] = std::max(1, static_cast<int>(std::floor(extent / min_cell_m)));
    cell_size_[d] = extent / dims_[d];
    total *= dims_[d];
  }
  // Fewer would visit a cell twice from its neighbours and list its pairs twice.
  if (periodic_z && dims_[2] < 3)
    throw Error("cell grid: a periodic length of at least 3 cells is needed, " +
                std::to_string(3.0 * min_cell_m) + " m");
  if (total > kMaxCells)
    throw Error("cell grid: " + std::to_string(total) +
                " cells needed; the particles are too small for the domain");
  cell_start_.assign(static_cast<std::size_t>(total) + 1, 0);
}

std::array<int, 3> CellGrid::cell_of(const Vec3& p) const {
  std::array<int, 3> c{};
  for (int d = 0; d < 3; ++d)
    c[d] = std::clamp(static_cast<int>(std::floor((p[d] - lower_[d]) / cell_size_[d])), 0,
                      dims_[d] - 1);
  return c;
}

bool CellGrid::contains(const Vec3& p) const {
  for (int d = 0; d < 3; ++d) {
    const double u = (p[d] - lower_[d]) / cell_size_[d];
    if (!(u >= 0.0 && u <= dims_[d])) return false;  // also false for NaN
  }
  return true;
}

Index CellGrid::build(const std::vector<Vec3>& points_m) {
  const std::size_t n = points_m.size();
  Index outside = -1;
  cell_of_point_.resize(n);
  std::fill(cell_start_.begin(), cell_start_.end(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (outside < 0 && !contains(points_m[i])) outside = static_cast<Index>(i);
    const auto c = cell_of(points_m[i]);
    const int lin = linear(c[0], c[1], c[2]);
    cell_of_point_[i] = lin;
    ++cell_start_[lin + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  sorted_.resize(n);
  std::vector<Index> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[fill[cell_of_point_[i]]++] = static_cast<Index>(i);
  return outside;
}

}  // namespace millsim::spatial
