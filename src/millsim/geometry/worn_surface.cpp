// Worn liner surfaces: node normals and offsets, nodal depths, components and recession.
#include "millsim/geometry/worn_surface.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string_view>
#include <utility>

#include "millsim/core/error.hpp"
#include "millsim/geometry/lifter_shape.hpp"
#include "millsim/geometry/mesh_ops.hpp"

namespace millsim::geometry {

namespace {

// Directions of the normal matrix of a node's faces whose eigenvalue is below this fraction of
// the largest carry no face normal (the axis of a cylinder, the edge of a box): the offset has no
// component along them. Faces closer than ~0.01 degrees to parallel count as one plane.
constexpr double kRankTolerance = 1e-8;

// Angle of a triangle at its corner `corner`, atan2(|u x v|, u . v) (accurate at any angle).
double corner_angle_rad(const TriangleMesh& mesh, const Triangle& t, int corner) {
  const Vec3& p = mesh.nodes_m[t[corner]];
  const Vec3 u = mesh.nodes_m[t[(corner + 1) % 3]] - p;
  const Vec3 v = mesh.nodes_m[t[(corner + 2) % 3]] - p;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

// Calls f(node, unit normal, angle at the node) for each corner of each triangle of non-zero area.
template <typename F>
void for_each_corner(const TriangleMesh& mesh, F&& f) {
  for (const Triangle& t : mesh.triangles) {
    const Vec3 area = area_vector_m2(mesh, t);
    const double norm = area.norm();
    if (norm == 0.0) continue;
    for (int corner = 0; corner < 3; ++corner) {
      f(t[corner], Vec3(area / norm), corner_angle_rad(mesh, t, corner));
    }
  }
}

// Minimum-norm least-squares solution of a m = b, dropping the eigen-directions of a that no face
// normal spans (pseudo-inverse, as for the vertex of a quadric error metric, Garland & Heckbert
// 1997).
Vec3 solve_offset(const Mat3& a, const Vec3& b) {
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(a);
  const Vec3& lambda = eigen.eigenvalues();  // ascending
  Vec3 m = Vec3::Zero();
  for (int k = 0; k < 3; ++k) {
    if (lambda(k) <= kRankTolerance * lambda(2)) continue;
    const Vec3 e = eigen.eigenvectors().col(k);
    m += (e.dot(b) / lambda(k)) * e;
  }
  return m;
}

std::string str(double value) {
  return fmt::format("{}", value);
}

void check_depths(std::string_view name, std::span<const double> depth_m, std::size_t expected,
                  std::string_view per) {
  if (depth_m.size() != expected) {
    throw InputError(std::string(name), fmt::format("{} values", depth_m.size()),
                     fmt::format("one depth per {} of the mesh ({})", per, expected));
  }
  for (std::size_t i = 0; i < depth_m.size(); ++i) {
    if (!std::isfinite(depth_m[i]) || depth_m[i] < 0.0) {
      throw InputError(fmt::format("{}[{}]", name, i), str(depth_m[i]),
                       "a finite depth >= 0 m (wear only removes material)");
    }
  }
}

void check_shell_radius(double shell_radius_m) {
  if (!std::isfinite(shell_radius_m) || shell_radius_m <= 0.0) {
    throw InputError("shell_radius_m", str(shell_radius_m), "a finite radius > 0");
  }
}

void check_options(const RecedeOptions& options) {
  if (!(options.min_area_fraction >= 0.0 && options.min_area_fraction < 1.0)) {
    throw InputError("min_area_fraction", str(options.min_area_fraction), "a fraction in [0, 1)");
  }
  if (options.kind != WornMeshKind::lifter_bars) return;
  check_shell_radius(options.shell_radius_m);
  if (!std::isfinite(options.min_height_m) || options.min_height_m < 0.0) {
    throw InputError("min_height_m", str(options.min_height_m), "a finite height >= 0 m");
  }
}

struct Extract {
  TriangleMesh mesh;
  std::vector<Index> source_node;
};

Extract extract(const TriangleMesh& mesh, std::span<const Index> triangles) {
  Extract out;
  out.mesh.name = mesh.name;
  std::vector<Index> new_index(mesh.nodes_m.size(), -1);
  for (const Index t : triangles) {
    Triangle renumbered = mesh.triangles[t];
    for (Index& node : renumbered) {
      if (new_index[node] < 0) {
        new_index[node] = static_cast<Index>(out.mesh.nodes_m.size());
        out.mesh.nodes_m.push_back(mesh.nodes_m[node]);
        out.source_node.push_back(node);
      }
      node = new_index[node];
    }
    out.mesh.triangles.push_back(renumbered);
  }
  return out;
}

// Inversion test of one triangle of non-zero area before the step.
bool is_inverted(const Vec3& before, const Vec3& after, double min_area_fraction) {
  return after.dot(before) <= 0.0 || after.norm() < min_area_fraction * before.norm();
}

// Why a receded bar is worn through, or empty when it is not.
std::string worn_through_reason(const TriangleMesh& before, const TriangleMesh& after,
                                std::span<const Index> component, const RecedeOptions& options,
                                std::size_t& checked) {
  std::string reason;
  for (const Index t : component) {
    const Vec3 old_area = area_vector_m2(before, before.triangles[t]);
    if (old_area.squaredNorm() == 0.0) continue;
    ++checked;
    if (reason.empty() && is_inverted(old_area, area_vector_m2(after, after.triangles[t]),
                                      options.min_area_fraction)) {
      reason = fmt::format("triangle {} turned over or collapsed", t);
    }
  }
  if (!reason.empty()) return reason;
  const double height_m = lifter_shape(submesh(after, component), options.shell_radius_m).height_m;
  if (height_m > options.min_height_m) return reason;
  return fmt::format("height {:.6g} m is at or below min_height_m = {:.6g} m", height_m,
                     options.min_height_m);
}

}  // namespace

std::vector<Vec3> node_normals(const TriangleMesh& mesh) {
  validate(mesh);
  std::vector<Vec3> normals(mesh.nodes_m.size(), Vec3::Zero());
  for_each_corner(
      mesh, [&](Index node, const Vec3& n, double angle_rad) { normals[node] += angle_rad * n; });
  for (Vec3& n : normals) {
    if (n.squaredNorm() > 0.0) n.normalize();
  }
  return normals;
}

std::vector<Vec3> node_offset_vectors(const TriangleMesh& mesh) {
  validate(mesh);
  // Normal equations of sum_f w_f (n_f . m - 1)^2 with the corner angles w_f as weights.
  std::vector<Mat3> a(mesh.nodes_m.size(), Mat3::Zero());
  std::vector<Vec3> b(mesh.nodes_m.size(), Vec3::Zero());
  for_each_corner(mesh, [&](Index node, const Vec3& n, double angle_rad) {
    a[node] += angle_rad * n * n.transpose();
    b[node] += angle_rad * n;
  });
  std::vector<Vec3> offsets(mesh.nodes_m.size());
  for (std::size_t i = 0; i < offsets.size(); ++i) offsets[i] = solve_offset(a[i], b[i]);
  return offsets;
}

std::vector<double> node_depths(const TriangleMesh& mesh,
                                std::span<const double> triangle_depth_m) {
  validate(mesh);
  check_depths("triangle_depth_m", triangle_depth_m, mesh.triangles.size(), "triangle");
  std::vector<double> weighted(mesh.nodes_m.size(), 0.0);
  std::vector<double> area(mesh.nodes_m.size(), 0.0);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const double area_m2 = area_vector_m2(mesh, mesh.triangles[t]).norm();
    for (const Index node : mesh.triangles[t]) {
      weighted[node] += area_m2 * triangle_depth_m[t];
      area[node] += area_m2;
    }
  }
  for (std::size_t n = 0; n < weighted.size(); ++n) {
    weighted[n] = area[n] > 0.0 ? weighted[n] / area[n] : 0.0;
  }
  return weighted;
}

std::vector<std::vector<Index>> triangle_components(const TriangleMesh& mesh) {
  validate(mesh);
  // Union-find over the nodes with path halving (Tarjan & van Leeuwen 1984).
  std::vector<Index> parent(mesh.nodes_m.size());
  std::iota(parent.begin(), parent.end(), Index{0});
  const auto root = [&](Index i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const Triangle& t : mesh.triangles) {
    parent[root(t[1])] = root(t[0]);
    parent[root(t[2])] = root(t[0]);
  }
  std::vector<Index> component_of_root(mesh.nodes_m.size(), -1);
  std::vector<std::vector<Index>> components;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    Index& c = component_of_root[root(mesh.triangles[t][0])];
    if (c < 0) {
      c = static_cast<Index>(components.size());
      components.emplace_back();
    }
    components[c].push_back(static_cast<Index>(t));
  }
  return components;
}

TriangleMesh submesh(const TriangleMesh& mesh, std::span<const Index> triangles) {
  validate(mesh);
  for (const Index t : triangles) {
    if (t < 0 || static_cast<std::size_t>(t) >= mesh.triangles.size()) {
      throw InputError("triangles", std::to_string(t),
                       fmt::format("a triangle of mesh '{}' (0 to {})", mesh.name,
                                   static_cast<long long>(mesh.triangles.size()) - 1));
    }
  }
  return extract(mesh, triangles).mesh;
}

WornSurface recede(const TriangleMesh& mesh, std::span<const double> node_depth_m,
                   const RecedeOptions& options) {
  check_depths("node_depth_m", node_depth_m, mesh.nodes_m.size(), "node");
  check_options(options);
  const std::vector<Vec3> offsets = node_offset_vectors(mesh);
  WornSurface worn;
  TriangleMesh moved = mesh;
  for (std::size_t n = 0; n < moved.nodes_m.size(); ++n) {
    const Vec3 move_m = -node_depth_m[n] * offsets[n];
    moved.nodes_m[n] += move_m;
    worn.max_node_move_m = std::max(worn.max_node_move_m, move_m.norm());
  }

  if (options.kind == WornMeshKind::liner) {
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const Vec3 before = area_vector_m2(mesh, mesh.triangles[t]);
      if (before.squaredNorm() == 0.0) continue;
      ++worn.triangles_checked;
      if (!is_inverted(before, area_vector_m2(moved, moved.triangles[t]),
                       options.min_area_fraction)) {
        continue;
      }
      const Triangle& tri = mesh.triangles[t];
      throw Error(fmt::format(
          "wear of mesh '{}': triangle {} (nodes {}, {}, {}) turns over or collapses: the wear "
          "step is too large for the mesh (largest node move {:.4g} m); take smaller wear steps "
          "or a finer mesh",
          mesh.name, t, tri[0], tri[1], tri[2], worn.max_node_move_m));
    }
    worn.source_node.resize(moved.nodes_m.size());
    std::iota(worn.source_node.begin(), worn.source_node.end(), Index{0});
    worn.mesh = std::move(moved);
    return worn;
  }

  const std::vector<std::vector<Index>> components = triangle_components(mesh);
  std::vector<char> keep(mesh.triangles.size(), 1);
  for (std::size_t c = 0; c < components.size(); ++c) {
    std::string reason =
        worn_through_reason(mesh, moved, components[c], options, worn.triangles_checked);
    if (reason.empty()) continue;
    for (const Index t : components[c]) keep[t] = 0;
    worn.removed.push_back({c, std::move(reason)});
  }
  std::vector<Index> kept;
  for (std::size_t t = 0; t < keep.size(); ++t) {
    if (keep[t]) kept.push_back(static_cast<Index>(t));
  }
  Extract out = extract(moved, kept);
  worn.mesh = std::move(out.mesh);
  worn.source_node = std::move(out.source_node);
  return worn;
}

}  // namespace millsim::geometry
