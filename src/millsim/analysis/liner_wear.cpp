#include "millsim/analysis/liner_wear.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/spatial/closest_point.hpp"

namespace millsim::analysis {

namespace {

// Reach and cell of the grids that find the triangle under an exact-surface contact point: the
// facets of a 1° shell lie within 6 µm of the cylinder, so a millimetre always finds one.
constexpr double kLocateReach_m = 1e-3;
constexpr double kLocateCell_m = 0.01;
// Facets within this fraction of the shell radius count as shell (worn shell facets recede by
// different depths), so a lifter bar must stand higher than this above the shell to count.
constexpr double kShellBand = 0.01;

double triangle_area(const geometry::TriangleMesh& m, const geometry::Triangle& t) {
  return 0.5 * (m.nodes_m[t[1]] - m.nodes_m[t[0]]).cross(m.nodes_m[t[2]] - m.nodes_m[t[0]]).norm();
}

Vec3 centroid(const geometry::TriangleMesh& m, const geometry::Triangle& t) {
  return (m.nodes_m[t[0]] + m.nodes_m[t[1]] + m.nodes_m[t[2]]) / 3.0;
}

// Union-find root with path halving.
Index root(std::vector<Index>& parent, Index i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

std::vector<int> lifter_of_triangles(const geometry::TriangleMesh& mesh,
                                     bool whole_mesh_is_lifters) {
  const std::size_t nt = mesh.triangles.size();
  std::vector<Index> parent(mesh.nodes_m.size());
  std::iota(parent.begin(), parent.end(), Index{0});
  for (const auto& tri : mesh.triangles)
    for (int k = 1; k < 3; ++k) parent[root(parent, tri[0])] = root(parent, tri[k]);
  // A liner of separate parts (the parametric shell and bars, and what wear-cycle writes): the
  // part of the largest area is the shell, every other a bar. Worn shell facets tilt, so the
  // parts, not the facets' directions, tell shell from bar.
  std::vector<double> part_area(mesh.nodes_m.size(), 0.0);
  for (const auto& tri : mesh.triangles)
    part_area[root(parent, tri[0])] += triangle_area(mesh, tri);
  const auto shell_root =
      static_cast<Index>(std::max_element(part_area.begin(), part_area.end()) - part_area.begin());
  std::size_t parts = 0;
  for (std::size_t n = 0; n < part_area.size(); ++n)
    if (part_area[n] > 0.0) ++parts;
  std::vector<bool> lifter(nt, true);
  if (!whole_mesh_is_lifters && parts > 1) {
    for (std::size_t t = 0; t < nt; ++t)
      lifter[t] = root(parent, mesh.triangles[t][0]) != shell_root;
  } else if (!whole_mesh_is_lifters) {
    // One welded liner (a CAD file): shell facets face the axis (normal within 5° of −r̂) at the
    // shell's radius, within 1 % of the outermost such facet.
    const auto facing_axis = [&](std::size_t t, double& radius) {
      const Vec3 c = centroid(mesh, mesh.triangles[t]);
      const auto& tri = mesh.triangles[t];
      const Vec3 n = (mesh.nodes_m[tri[1]] - mesh.nodes_m[tri[0]])
                         .cross(mesh.nodes_m[tri[2]] - mesh.nodes_m[tri[0]])
                         .normalized();
      radius = std::hypot(c.x(), c.y());
      return radius > 0.0 &&
             -(n.x() * c.x() + n.y() * c.y()) / radius > std::cos(5.0 * kPi / 180.0);
    };
    double r_shell = 0.0, radius = 0.0;
    for (std::size_t t = 0; t < nt; ++t)
      if (facing_axis(t, radius)) r_shell = std::max(r_shell, radius);
    for (std::size_t t = 0; t < nt; ++t)
      lifter[t] = !(facing_axis(t, radius) && radius > (1.0 - kShellBand) * r_shell);
  }
  // Connected parts: lifter triangles that share a node are one bar.
  std::iota(parent.begin(), parent.end(), Index{0});
  for (std::size_t t = 0; t < nt; ++t)
    if (lifter[t])
      for (int k = 1; k < 3; ++k)
        parent[root(parent, mesh.triangles[t][0])] = root(parent, mesh.triangles[t][k]);
  // Number the bars by the angle of their centre (area-weighted centroid) from +x.
  std::vector<Index> roots;
  std::vector<Vec3> centre;
  std::vector<int> part(nt, -1);
  for (std::size_t t = 0; t < nt; ++t) {
    if (!lifter[t]) continue;
    const Index r = root(parent, mesh.triangles[t][0]);
    const auto it = std::find(roots.begin(), roots.end(), r);
    part[t] = static_cast<int>(it - roots.begin());
    if (it == roots.end()) {
      roots.push_back(r);
      centre.push_back(Vec3::Zero());
    }
    centre[part[t]] += triangle_area(mesh, mesh.triangles[t]) * centroid(mesh, mesh.triangles[t]);
  }
  std::vector<int> order(roots.size());
  std::iota(order.begin(), order.end(), 0);
  const auto angle = [&](int k) {
    // A bar centred on +x may come out a hair below it: it is still the first.
    const double a = std::atan2(centre[k].y(), centre[k].x());
    return a < -1e-9 ? a + 2.0 * kPi : a;
  };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return angle(a) < angle(b); });
  std::vector<int> rank(roots.size());
  for (std::size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<int>(i);
  for (int& p : part)
    if (p >= 0) p = rank[p];
  return part;
}

LinerWear::LinerWear(std::vector<geometry::TriangleMesh> meshes,
                     const std::vector<std::string>& lifter_surfaces, double density_kg_m3)
    : meshes_(std::move(meshes)), density_kg_m3_(density_kg_m3) {
  for (const geometry::TriangleMesh& m : meshes_) {
    volume_.emplace_back(m.triangles.size(), 0.0);
    std::vector<double> area;
    for (const auto& t : m.triangles) area.push_back(triangle_area(m, t));
    area_.push_back(std::move(area));
    const bool lifters = m.name == "lifters";
    const bool liner =
        std::find(lifter_surfaces.begin(), lifter_surfaces.end(), m.name) != lifter_surfaces.end();
    lifter_.push_back(lifters || liner ? lifter_of_triangles(m, lifters)
                                       : std::vector<int>(m.triangles.size(), -1));
    const auto& l = lifter_.back();
    lifter_count_.push_back(l.empty() ? 0 : *std::max_element(l.begin(), l.end()) + 1);
    grids_.emplace_back(std::vector<const geometry::TriangleMesh*>{&m}, kLocateReach_m,
                        kLocateCell_m);
  }
}

Index LinerWear::nearest_triangle(std::size_t s, const Vec3& p) const {
  const geometry::TriangleMesh& m = meshes_[s];
  Index best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  const auto consider = [&](Index t) {
    const auto& tri = m.triangles[t];
    const double d2 = (spatial::closest_point_on_triangle(p, m.nodes_m[tri[0]], m.nodes_m[tri[1]],
                                                          m.nodes_m[tri[2]])
                           .point -
                       p)
                          .squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = t;
    }
  };
  const auto [first, last] = grids_[s].candidates(p);
  for (const spatial::TriangleRef* r = first; r != last; ++r) consider(r->triangle);
  if (best < 0)  // beyond the grid's reach (a contact on a surface meshed coarsely): all of them
    for (std::size_t t = 0; t < m.triangles.size(); ++t) consider(static_cast<Index>(t));
  return best;
}

void LinerWear::add(std::span<const dem::WallWear> contacts, Index surface_offset) {
  for (const dem::WallWear& w : contacts) {
    const std::size_t s = static_cast<std::size_t>(w.surface + surface_offset);
    if (s >= meshes_.size() || meshes_[s].triangles.empty()) continue;
    const Index t = w.triangle >= 0 ? w.triangle : nearest_triangle(s, w.point_body);
    volume_[s][static_cast<std::size_t>(t)] += w.volume_m3;
  }
}

std::vector<double> LinerWear::triangle_depth_m(std::size_t s) const {
  std::vector<double> d(volume_[s].size(), 0.0);
  for (std::size_t t = 0; t < d.size(); ++t)
    if (area_[s][t] > 0.0) d[t] = volume_[s][t] / area_[s][t];
  return d;
}

std::vector<double> LinerWear::node_depth_m(std::size_t s) const {
  const geometry::TriangleMesh& m = meshes_[s];
  std::vector<double> volume(m.nodes_m.size(), 0.0), area(m.nodes_m.size(), 0.0);
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (Index n : m.triangles[t]) {
      volume[n] += volume_[s][t];  // area × depth of the triangle
      area[n] += area_[s][t];
    }
  for (std::size_t n = 0; n < volume.size(); ++n)
    volume[n] = area[n] > 0.0 ? volume[n] / area[n] : 0.0;
  return volume;
}

std::vector<WearRegion> LinerWear::regions() const {
  std::vector<WearRegion> out;
  const auto finish = [&](WearRegion& r) {
    r.mass_kg = r.volume_m3 * density_kg_m3_;
    r.mean_depth_m = r.area_m2 > 0.0 ? r.volume_m3 / r.area_m2 : 0.0;
    if (window_s_ > 0.0) {
      r.volume_rate_m3_s = r.volume_m3 / window_s_;
      r.max_depth_rate_mm_per_1000h = r.max_depth_m / window_s_ * kThousandHours_s * 1e3;
    }
    out.push_back(r);
  };
  for (std::size_t s = 0; s < meshes_.size(); ++s) {
    std::vector<WearRegion> parts(static_cast<std::size_t>(1 + lifter_count_[s]));
    for (std::size_t k = 0; k < parts.size(); ++k) {
      parts[k].surface = meshes_[s].name;
      parts[k].lifter = static_cast<int>(k) - 1;
    }
    const auto book = [&](WearRegion& r, std::size_t t) {
      ++r.triangles;
      r.area_m2 += area_[s][t];
      r.volume_m3 += volume_[s][t];
      if (area_[s][t] > 0.0) r.max_depth_m = std::max(r.max_depth_m, volume_[s][t] / area_[s][t]);
    };
    for (std::size_t t = 0; t < volume_[s].size(); ++t) {
      book(parts[0], t);
      if (lifter_[s][t] >= 0) book(parts[static_cast<std::size_t>(lifter_[s][t] + 1)], t);
    }
    for (WearRegion& r : parts) finish(r);
  }
  return out;
}

double LinerWear::total_volume_m3() const {
  double v = 0.0;
  for (const auto& s : volume_)
    for (double x : s) v += x;
  return v;
}

void LinerWear::restore(State s) {
  if (s.volume_m3.size() != volume_.size())
    throw Error(fmt::format("wear state: {} surfaces, the mill has {}", s.volume_m3.size(),
                            volume_.size()));
  for (std::size_t k = 0; k < volume_.size(); ++k)
    if (s.volume_m3[k].size() != volume_[k].size())
      throw Error(fmt::format("wear state: surface {} has {} triangles, the mill's has {}", k,
                              s.volume_m3[k].size(), volume_[k].size()));
  volume_ = std::move(s.volume_m3);
  window_s_ = s.window_s;
}

std::string wear_regions_csv(const LinerWear& wear) {
  std::string out =
      "surface,lifter,triangles,area_m2,volume_m3,mass_kg,mean_depth_m,max_depth_m,"
      "volume_rate_m3_s,max_depth_rate_mm_per_1000h\n";
  for (const WearRegion& r : wear.regions())
    out += fmt::format("{},{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", r.surface,
                       r.lifter, r.triangles, r.area_m2, r.volume_m3, r.mass_kg, r.mean_depth_m,
                       r.max_depth_m, r.volume_rate_m3_s, r.max_depth_rate_mm_per_1000h);
  return out;
}

std::string wear_map_csv(const LinerWear& w) {
  std::string out = "surface,lifter,triangle,x_m,y_m,z_m,nx,ny,nz,area_m2,volume_m3,depth_m\n";
  for (std::size_t s = 0; s < w.meshes().size(); ++s) {
    const geometry::TriangleMesh& m = w.meshes()[s];
    const std::vector<double> depth = w.triangle_depth_m(s);
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const auto& tri = m.triangles[t];
      const Vec3 c = (m.nodes_m[tri[0]] + m.nodes_m[tri[1]] + m.nodes_m[tri[2]]) / 3.0;
      const Vec3 n = (m.nodes_m[tri[1]] - m.nodes_m[tri[0]])
                         .cross(m.nodes_m[tri[2]] - m.nodes_m[tri[0]])
                         .normalized();
      out +=
          fmt::format("{},{},{},{:.9g},{:.9g},{:.9g},{:.6f},{:.6f},{:.6f},{:.9g},{:.9g},{:.9g}\n",
                      m.name, w.triangle_lifter(s)[t], t, c.x(), c.y(), c.z(), n.x(), n.y(), n.z(),
                      w.triangle_area_m2(s, t), w.triangle_volume_m3(s)[t], depth[t]);
    }
  }
  return out;
}

}  // namespace millsim::analysis
