// Triangles binned into a uniform grid, each cell listing every triangle that comes within a
// given reach of it, so that a sphere of radius <= reach needs to look at one cell only.
#pragma once

#include <cstdint>
#include <vector>

#include "millsim/core/types.hpp"
#include "millsim/geometry/surface.hpp"

namespace millsim::spatial {

struct TriangleRef {
  Index surface;   // which mesh
  Index triangle;  // triangle within that mesh
};

class TriangleGrid {
 public:
  TriangleGrid() = default;
  // meshes: in the frame the grid lives in (the body frame of a rigid wall).
  TriangleGrid(const std::vector<const geometry::TriangleMesh*>& meshes, double reach_m,
               double cell_m);

  // Triangles that may lie within `reach` of point p (empty outside the grid).
  std::pair<const TriangleRef*, const TriangleRef*> candidates(const Vec3& p) const;
  // The same as a range [first, last) of entries, whose planes are stored alongside in the same
  // order, so that a plane-distance rejection scans contiguous memory.
  std::pair<std::size_t, std::size_t> candidate_range(const Vec3& p) const;
  const TriangleRef& ref(std::size_t k) const { return refs_[k]; }
  // Unit normal (x, y, z) and offset w of the entry's triangle plane: distance = n·p − w.
  const Eigen::Vector4d& plane(std::size_t k) const { return planes_[k]; }
  std::size_t cell_count() const { return start_.empty() ? 0 : start_.size() - 1; }

 private:
  Vec3 lower_ = Vec3::Zero();
  double cell_m_ = 1.0;
  std::array<int, 3> dims_{};
  std::vector<Index> start_;
  // One bit per cell, set where the cell lists a triangle: most cells of a mill's grid are empty,
  // and this small map answers for them without a load from the much larger start_.
  std::vector<std::uint64_t> occupied_;
  std::vector<TriangleRef> refs_;
  std::vector<Eigen::Vector4d> planes_;
};

}  // namespace millsim::spatial
