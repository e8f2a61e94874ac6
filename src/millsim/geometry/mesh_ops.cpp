// Welding, cleaning, placement and measurement of triangle meshes.
#include "millsim/geometry/mesh_ops.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "millsim/core/error.hpp"

namespace millsim::geometry {

namespace {

// A triangle whose doubled area is below this fraction of its longest edge squared has collinear
// corners up to round-off (the relative height of the triangle is below ~1e-12).
constexpr double kCollinearRelTolerance = 1e-12;

// Cell coordinates beyond this magnitude would overflow the 64-bit cell key of the weld grid.
constexpr double kMaxCellCoordinate = 1e18;

struct CellKey {
  std::int64_t i;
  std::int64_t j;
  std::int64_t k;
  bool operator==(const CellKey&) const = default;
};

std::uint64_t hash(const CellKey& key) {
  // Large odd multipliers (Teschner et al. 2003, "Optimized spatial hashing") mixed with the
  // MurmurHash3 64-bit finaliser so that neighbouring cells land far apart in the table.
  auto h = static_cast<std::uint64_t>(key.i) * 73856093ULL;
  h ^= static_cast<std::uint64_t>(key.j) * 19349663ULL;
  h ^= static_cast<std::uint64_t>(key.k) * 83492791ULL;
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}

// Open-addressing hash table (linear probing, at most half full) from a cell to the first of the
// kept nodes in it; the others are chained through next_node. Flat arrays instead of
// std::unordered_map: no allocation per cell, and far fewer cache misses on meshes of millions
// of nodes.
class CellTable {
 public:
  CellTable() { rehash(kInitialCapacity); }

  // Head of the node list of a cell, -1 if the cell is empty.
  Index head(const CellKey& key) const {
    for (std::size_t s = hash(key) & mask_;; s = (s + 1) & mask_) {
      if (heads_[s] < 0) return -1;
      if (keys_[s] == key) return heads_[s];
    }
  }

  // Puts node at the front of the list of its cell.
  void push(const CellKey& key, Index node) {
    if (2 * (size_ + 1) > heads_.size()) rehash(2 * heads_.size());
    std::size_t s = hash(key) & mask_;
    while (heads_[s] >= 0 && !(keys_[s] == key)) s = (s + 1) & mask_;
    if (heads_[s] < 0) {
      keys_[s] = key;
      ++size_;
    }
    next_node_.resize(std::max(next_node_.size(), static_cast<std::size_t>(node) + 1), -1);
    next_node_[node] = heads_[s];
    heads_[s] = node;
  }

  Index next(Index node) const { return next_node_[node]; }

 private:
  static constexpr std::size_t kInitialCapacity = 1024;  // a power of two

  void rehash(std::size_t capacity) {
    std::vector<CellKey> old_keys = std::move(keys_);
    std::vector<Index> old_heads = std::move(heads_);
    keys_.assign(capacity, CellKey{});
    heads_.assign(capacity, -1);
    mask_ = capacity - 1;
    for (std::size_t o = 0; o < old_heads.size(); ++o) {
      if (old_heads[o] < 0) continue;
      std::size_t s = hash(old_keys[o]) & mask_;
      while (heads_[s] >= 0) s = (s + 1) & mask_;
      keys_[s] = old_keys[o];
      heads_[s] = old_heads[o];
    }
  }

  std::vector<CellKey> keys_;
  std::vector<Index> heads_;  // -1 marks an empty slot
  std::vector<Index> next_node_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

std::int64_t cell_of(double x_m, double inverse_cell_m) {
  const double c = std::floor(x_m * inverse_cell_m);
  if (!(std::abs(c) < kMaxCellCoordinate)) {
    throw Error(
        fmt::format("weld: coordinate {} m is too large (or not finite) for a weld tolerance "
                    "of {} m",
                    x_m, 1.0 / inverse_cell_m));
  }
  return static_cast<std::int64_t>(c);
}

// The bit pattern of each coordinate as the "cell": only identical coordinates share one.
// Adding +0.0 turns -0.0 into +0.0 so that the two zeros weld.
CellKey exact_key(const Vec3& p) {
  return {std::bit_cast<std::int64_t>(p.x() + 0.0), std::bit_cast<std::int64_t>(p.y() + 0.0),
          std::bit_cast<std::int64_t>(p.z() + 0.0)};
}

// Maps every node to its representative, the first kept node within the tolerance, and fills
// `kept` with the representatives in first-occurrence order.
std::vector<Index> weld_map(const std::vector<Vec3>& nodes, double tolerance_m,
                            std::vector<Vec3>& kept) {
  // Cells one tolerance wide: two nodes within the tolerance are at most one cell apart on each
  // axis, so searching the 27 surrounding cells (the node's own first) finds every candidate.
  const bool exact = tolerance_m == 0.0;
  const double inverse_cell_m = exact ? 0.0 : 1.0 / tolerance_m;
  const double tolerance2_m2 = tolerance_m * tolerance_m;
  constexpr std::array<std::int64_t, 3> kOffsets = {0, -1, 1};
  const std::size_t reach = exact ? 1 : kOffsets.size();
  CellTable table;
  std::vector<Index> map(nodes.size());
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const Vec3& p = nodes[n];
    const CellKey home =
        exact ? exact_key(p)
              : CellKey{cell_of(p.x(), inverse_cell_m), cell_of(p.y(), inverse_cell_m),
                        cell_of(p.z(), inverse_cell_m)};
    Index found = -1;
    for (std::size_t a = 0; a < reach && found < 0; ++a) {
      for (std::size_t b = 0; b < reach && found < 0; ++b) {
        for (std::size_t c = 0; c < reach && found < 0; ++c) {
          const CellKey cell{home.i + kOffsets[a], home.j + kOffsets[b], home.k + kOffsets[c]};
          for (Index m = table.head(cell); m >= 0; m = table.next(m)) {
            if ((kept[m] - p).squaredNorm() <= tolerance2_m2) {
              found = m;
              break;
            }
          }
        }
      }
    }
    if (found < 0) {
      found = static_cast<Index>(kept.size());
      kept.push_back(p);
      table.push(home, found);
    }
    map[n] = found;
  }
  return map;
}

}  // namespace

Vec3 area_vector_m2(const TriangleMesh& mesh, const Triangle& triangle) {
  const Vec3& a = mesh.nodes_m[triangle[0]];
  const Vec3& b = mesh.nodes_m[triangle[1]];
  const Vec3& c = mesh.nodes_m[triangle[2]];
  return 0.5 * (b - a).cross(c - a);
}

double surface_area_m2(const TriangleMesh& mesh) {
  double area_m2 = 0.0;
  for (const Triangle& t : mesh.triangles) area_m2 += area_vector_m2(mesh, t).norm();
  return area_m2;
}

std::size_t weld_nodes(TriangleMesh& mesh, double tolerance_m) {
  if (!std::isfinite(tolerance_m) || tolerance_m < 0.0) {
    throw Error(fmt::format("weld: tolerance {} m must be finite and >= 0", tolerance_m));
  }
  if (mesh.nodes_m.size() > static_cast<std::size_t>(std::numeric_limits<Index>::max())) {
    throw Error(fmt::format("weld: mesh '{}' has {} nodes, more than a 32-bit index can address",
                            mesh.name, mesh.nodes_m.size()));
  }
  std::vector<Vec3> kept;
  kept.reserve(mesh.nodes_m.size());
  const std::vector<Index> map = weld_map(mesh.nodes_m, tolerance_m, kept);
  for (Triangle& t : mesh.triangles) {
    for (Index& v : t) v = map[v];
  }
  const std::size_t removed = mesh.nodes_m.size() - kept.size();
  mesh.nodes_m = std::move(kept);
  return removed;
}

std::size_t remove_degenerate_triangles(TriangleMesh& mesh) {
  const std::size_t before = mesh.triangles.size();
  std::erase_if(mesh.triangles, [&mesh](const Triangle& t) {
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) return true;
    const Vec3& a = mesh.nodes_m[t[0]];
    const Vec3& b = mesh.nodes_m[t[1]];
    const Vec3& c = mesh.nodes_m[t[2]];
    const double longest2_m2 =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    const double doubled_area_m2 = (b - a).cross(c - a).norm();
    return !(doubled_area_m2 > kCollinearRelTolerance * longest2_m2);
  });
  const std::size_t removed = before - mesh.triangles.size();
  if (removed > 0) remove_unused_nodes(mesh);
  return removed;
}

void remove_unused_nodes(TriangleMesh& mesh) {
  std::vector<Index> map(mesh.nodes_m.size(), -1);
  std::vector<Vec3> kept;
  kept.reserve(mesh.nodes_m.size());
  for (Triangle& t : mesh.triangles) {
    for (Index& v : t) {
      if (map[v] < 0) {
        map[v] = static_cast<Index>(kept.size());
        kept.push_back(mesh.nodes_m[v]);
      }
      v = map[v];
    }
  }
  mesh.nodes_m = std::move(kept);
}

void transform(TriangleMesh& mesh, double scale, const Vec3& offset_m) {
  if (!std::isfinite(scale) || scale <= 0.0) {
    throw Error(
        fmt::format("transform of mesh '{}': scale {} must be finite and > 0", mesh.name, scale));
  }
  if (!offset_m.allFinite()) {
    throw Error(fmt::format("transform of mesh '{}': offset is not finite", mesh.name));
  }
  for (Vec3& p : mesh.nodes_m) p = scale * p + offset_m;
}

void append(TriangleMesh& into, const TriangleMesh& from) {
  const auto base = static_cast<Index>(into.nodes_m.size());
  into.nodes_m.insert(into.nodes_m.end(), from.nodes_m.begin(), from.nodes_m.end());
  into.triangles.reserve(into.triangles.size() + from.triangles.size());
  for (const Triangle& t : from.triangles) {
    into.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
}

void validate(const TriangleMesh& mesh) {
  const auto node_count = static_cast<Index>(mesh.nodes_m.size());
  for (std::size_t n = 0; n < mesh.nodes_m.size(); ++n) {
    if (!mesh.nodes_m[n].allFinite()) {
      throw Error(fmt::format("mesh '{}': node {} is not finite", mesh.name, n));
    }
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (const Index v : mesh.triangles[t]) {
      if (v < 0 || v >= node_count) {
        throw Error(
            fmt::format("mesh '{}': triangle {} references node {} but the mesh has {} "
                        "nodes",
                        mesh.name, t, v, node_count));
      }
    }
  }
}

}  // namespace millsim::geometry
