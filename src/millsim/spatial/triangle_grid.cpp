#include "millsim/spatial/triangle_grid.hpp"

#include <algorithm>
#include <cmath>

#include "millsim/core/error.hpp"

namespace millsim::spatial {

namespace {
constexpr long kMaxCells = 20'000'000;
constexpr long kMaxRefs = 200'000'000;
}  // namespace

TriangleGrid::TriangleGrid(const std::vector<const geometry::TriangleMesh*>& meshes, double reach_m,
                           double cell_m)
    : cell_m_(cell_m) {
  if (!(cell_m > 0.0) || !(reach_m >= 0.0)) throw Error("triangle grid: bad cell size or reach");
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max());
  Vec3 hi = Vec3::Constant(std::numeric_limits<double>::lowest());
  for (const auto* m : meshes)
    for (const Vec3& p : m->nodes_m) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  if (lo[0] > hi[0]) return;  // no triangles at all
  lo -= Vec3::Constant(reach_m + cell_m);
  hi += Vec3::Constant(reach_m + cell_m);
  lower_ = lo;
  long total = 1;
  for (int d = 0; d < 3; ++d) {
    dims_[d] = std::max(1, static_cast<int>(std::ceil((hi[d] - lo[d]) / cell_m)));
    total *= dims_[d];
  }
  if (total > kMaxCells) throw Error("triangle grid: too many cells for the wall geometry");

  // Pass 1 counts, pass 2 fills: each triangle goes to every cell its inflated box touches.
  auto cell_range = [&](const Vec3& a, const Vec3& b, const Vec3& c, std::array<int, 3>& from,
                        std::array<int, 3>& to) {
    const Vec3 tlo = a.cwiseMin(b).cwiseMin(c) - Vec3::Constant(reach_m);
    const Vec3 thi = a.cwiseMax(b).cwiseMax(c) + Vec3::Constant(reach_m);
    for (int d = 0; d < 3; ++d) {
      from[d] =
          std::clamp(static_cast<int>(std::floor((tlo[d] - lower_[d]) / cell_m_)), 0, dims_[d] - 1);
      to[d] =
          std::clamp(static_cast<int>(std::floor((thi[d] - lower_[d]) / cell_m_)), 0, dims_[d] - 1);
    }
  };
  std::vector<Index> count(static_cast<std::size_t>(total) + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Index> fill;
    if (pass == 1) {
      for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
      if (count.back() > kMaxRefs) throw Error("triangle grid: wall mesh too fine for the grid");
      refs_.resize(static_cast<std::size_t>(count.back()));
      fill.assign(count.begin(), count.end() - 1);
    }
    for (std::size_t s = 0; s < meshes.size(); ++s) {
      const auto& m = *meshes[s];
      for (std::size_t t = 0; t < m.triangles.size(); ++t) {
        const auto& tri = m.triangles[t];
        std::array<int, 3> from{}, to{};
        cell_range(m.nodes_m[tri[0]], m.nodes_m[tri[1]], m.nodes_m[tri[2]], from, to);
        for (int z = from[2]; z <= to[2]; ++z)
          for (int y = from[1]; y <= to[1]; ++y)
            for (int x = from[0]; x <= to[0]; ++x) {
              const int lin = (z * dims_[1] + y) * dims_[0] + x;
              if (pass == 0)
                ++count[lin + 1];
              else
                refs_[fill[lin]++] = {static_cast<Index>(s), static_cast<Index>(t)};
            }
      }
    }
  }
  start_ = std::move(count);
  occupied_.assign(static_cast<std::size_t>(total + 63) / 64, 0);
  for (long c = 0; c < total; ++c)
    if (start_[static_cast<std::size_t>(c) + 1] > start_[static_cast<std::size_t>(c)])
      occupied_[static_cast<std::size_t>(c) >> 6] |= std::uint64_t{1} << (c & 63);
  planes_.resize(refs_.size());
  for (std::size_t k = 0; k < refs_.size(); ++k) {
    const auto& m = *meshes[refs_[k].surface];
    const auto& tri = m.triangles[refs_[k].triangle];
    Vec3 n = (m.nodes_m[tri[1]] - m.nodes_m[tri[0]]).cross(m.nodes_m[tri[2]] - m.nodes_m[tri[0]]);
    const double len = n.norm();
    n = len > 0.0 ? Vec3(n / len) : Vec3(Vec3::Zero());
    planes_[k] = Eigen::Vector4d(n.x(), n.y(), n.z(), n.dot(m.nodes_m[tri[0]]));
  }
}

std::pair<std::size_t, std::size_t> TriangleGrid::candidate_range(const Vec3& p) const {
  const auto [first, last] = candidates(p);
  if (first == nullptr) return {0, 0};
  return {static_cast<std::size_t>(first - refs_.data()),
          static_cast<std::size_t>(last - refs_.data())};
}

std::pair<const TriangleRef*, const TriangleRef*> TriangleGrid::candidates(const Vec3& p) const {
  if (start_.empty()) return {nullptr, nullptr};
  std::array<int, 3> c{};
  for (int d = 0; d < 3; ++d) {
    const double u = std::floor((p[d] - lower_[d]) / cell_m_);
    if (!(u >= 0.0 && u < dims_[d])) return {nullptr, nullptr};
    c[d] = static_cast<int>(u);
  }
  const int lin = (c[2] * dims_[1] + c[1]) * dims_[0] + c[0];
  if (((occupied_[static_cast<std::size_t>(lin) >> 6] >> (lin & 63)) & 1U) == 0)
    return {nullptr, nullptr};  // an empty cell
  const TriangleRef* base = refs_.data();
  return {base + start_[lin], base + start_[lin + 1]};
}

}  // namespace millsim::spatial
