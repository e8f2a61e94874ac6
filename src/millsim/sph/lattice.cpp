#include "millsim/sph/lattice.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>

#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/spatial/closest_point.hpp"
#include "millsim/spatial/triangle_grid.hpp"

namespace millsim::sph {

namespace {

constexpr long long kMaxLatticePoints = 400'000'000;
// Distances equal within this fraction of dp are ties between triangles sharing an edge or vertex.
constexpr double kTieFraction = 1e-9;

// A lattice point in front of the nearest surface (signed distance > 0) is fluid, however close:
// the points are a spacing apart whatever their class, so the fluid and the boundary particles
// meet as the lattice does and the wall Adami's condition sees lies half way, on the surface.
// Leaving a gap there would hole the fluid along a curved wall (docs/theory.md sec. 13).
enum class Class : std::uint8_t { far, front, solid };

struct Nearest {
  double signed_distance = std::numeric_limits<double>::infinity();
  Index surface = -1, triangle = -1;
};

}  // namespace

namespace {

// The lattice's box: its lower corner, point counts along each axis and spacing.
struct Box {
  Vec3 lo;
  std::array<long long, 3> n{};
  double dp = 0.0;
  int dimension = 3;
  double plane_z = 0.0;  // the points' z in 2-D

  long long total() const { return n[0] * n[1] * n[2]; }
  std::array<long long, 3> ijk(long long idx) const {
    return {idx % n[0], (idx / n[0]) % n[1], idx / (n[0] * n[1])};
  }
  long long index(const std::array<long long, 3>& c) const {
    return (c[2] * n[1] + c[1]) * n[0] + c[0];
  }
  Vec3 point(long long idx) const {
    const auto c = ijk(idx);
    Vec3 p(lo[0] + (static_cast<double>(c[0]) + 0.5) * dp,
           lo[1] + (static_cast<double>(c[1]) + 0.5) * dp,
           lo[2] + (static_cast<double>(c[2]) + 0.5) * dp);
    if (dimension == 2) p[2] = plane_z;
    return p;
  }
  // The point whose cell holds p, or -1 outside the box.
  long long index_of(const Vec3& p) const {
    std::array<long long, 3> c{};
    for (int d = 0; d < 3; ++d) {
      c[d] = static_cast<long long>(std::floor((p[d] - lo[d]) / dp));
      if (dimension == 2 && d == 2) c[d] = 0;
      if (c[d] < 0 || c[d] >= n[d]) return -1;
    }
    return index(c);
  }
};

// The box: the given one, or the surfaces' bounding box with a margin of whole spacings (so that
// walls on the box faces lie half a spacing from the nearest lattice points).
Box lattice_box(const std::vector<const geometry::Surface*>& surfaces, const LatticeSpec& spec) {
  const double dp = spec.dp_m;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max());
  Vec3 hi = Vec3::Constant(std::numeric_limits<double>::lowest());
  for (const auto* surface : surfaces)
    for (const Vec3& p : surface->nodes_m) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  const double margin = std::ceil((spec.wall_depth_m + dp) / dp - 1e-9) * dp;
  for (int d = 0; d < 3; ++d) {
    if (spec.lower_m[d] <= spec.upper_m[d]) {
      lo[d] = spec.lower_m[d];
      hi[d] = spec.upper_m[d];
    } else {
      if (lo[d] > hi[d]) throw Error("SPH lattice: no surfaces and no lattice box");
      lo[d] -= margin;
      hi[d] += margin;
    }
  }
  Box box;
  box.lo = lo;
  box.dp = dp;
  box.dimension = spec.dimension;
  box.plane_z = spec.seed_m[2];
  for (int d = 0; d < 3; ++d) {
    const double cells = (hi[d] - lo[d]) / dp;
    if (spec.periodic[d]) {
      box.n[d] = std::llround(cells);
      if (std::abs(cells - static_cast<double>(box.n[d])) > 1e-6 * cells)
        throw Error(
            fmt::format("SPH lattice: periodic length {} m along axis {} is not a "
                        "multiple of the spacing {} m",
                        hi[d] - lo[d], d, dp));
    } else {
      box.n[d] = std::max(1LL, static_cast<long long>(std::floor(cells)));
    }
  }
  if (spec.dimension == 2) box.n[2] = 1;
  if (box.total() > kMaxLatticePoints)
    throw Error(
        fmt::format("SPH lattice: {} lattice points at dp = {} m is too many", box.total(), dp));
  return box;
}

// Each point's nearest surface within the wall depth + dp, and its class from the signed distance.
void classify(const std::vector<const geometry::Surface*>& surfaces, const LatticeSpec& spec,
              const Box& box, std::vector<Class>& cls, std::vector<Nearest>& nearest) {
  std::vector<geometry::TriangleMesh> meshes(surfaces.size());
  std::vector<const geometry::TriangleMesh*> mesh_ptrs;
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    meshes[s].name = surfaces[s]->name;
    meshes[s].nodes_m = surfaces[s]->nodes_m;
    meshes[s].triangles = surfaces[s]->triangles;
    mesh_ptrs.push_back(&meshes[s]);
  }
  const double reach = spec.wall_depth_m + box.dp;
  spatial::TriangleGrid grid;
  if (!mesh_ptrs.empty()) grid = spatial::TriangleGrid(mesh_ptrs, reach, std::max(reach, box.dp));
  const double tie = kTieFraction * box.dp;
  const auto total = static_cast<std::size_t>(box.total());
  cls.assign(total, Class::far);
  nearest.assign(total, Nearest{});
  parallel_for(total, [&](std::size_t idx) {
    const Vec3 p = box.point(static_cast<long long>(idx));
    std::vector<spatial::SignedDistance> best(surfaces.size());
    if (!mesh_ptrs.empty()) {
      const auto [first, last] = grid.candidates(p);
      for (const auto* r = first; r != last; ++r) {
        const auto& m = meshes[r->surface];
        const auto& t = m.triangles[r->triangle];
        best[r->surface].add(p, r->triangle, m.nodes_m[t[0]], m.nodes_m[t[1]], m.nodes_m[t[2]],
                             tie);
      }
    }
    Nearest nr;
    for (std::size_t s = 0; s < best.size(); ++s) {
      if (best[s].triangle < 0 || best[s].distance > reach) continue;
      const double sd = best[s].value();
      if (sd < nr.signed_distance) nr = Nearest{sd, static_cast<Index>(s), best[s].triangle};
    }
    nearest[idx] = nr;
    if (nr.surface < 0) {
      cls[idx] = Class::far;
    } else if (nr.signed_distance <= 0.0) {
      cls[idx] = Class::solid;
    } else {
      cls[idx] = Class::front;
    }
  });
}

// The fluid region: flooded from the seed through every point not behind a surface.
std::vector<std::uint8_t> flood_fluid(const LatticeSpec& spec, const Box& box,
                                      const std::vector<Class>& cls) {
  const long long seed = box.index_of(spec.seed_m);
  if (seed < 0 || cls[seed] == Class::solid)
    throw Error(
        fmt::format("SPH lattice: the seed point ({:.4g}, {:.4g}, {:.4g}) m is not inside "
                    "the fluid region enclosed by the walls",
                    spec.seed_m[0], spec.seed_m[1], spec.seed_m[2]));
  std::vector<std::uint8_t> reached(static_cast<std::size_t>(box.total()), 0);
  std::deque<long long> queue{seed};
  reached[seed] = 1;
  const auto& n = box.n;
  while (!queue.empty()) {
    const long long idx = queue.front();
    queue.pop_front();
    const auto ijk = box.ijk(idx);
    for (int d = 0; d < spec.dimension; ++d) {
      for (int step = -1; step <= 1; step += 2) {
        auto nb = ijk;
        nb[d] += step;
        if (nb[d] < 0 || nb[d] >= n[d]) {
          if (!spec.periodic[d])
            throw Error(fmt::format(
                "SPH lattice: the fluid region is not closed: it reaches the edge of the "
                "lattice box along axis {} (check that the walls enclose the seed point)",
                d));
          nb[d] = (nb[d] + n[d]) % n[d];
        }
        const long long j = box.index(nb);
        if (reached[j] || cls[j] == Class::solid) continue;
        reached[j] = 1;
        queue.push_back(j);
      }
    }
  }
  return reached;
}

// A wall point attached to its nearest triangle: barycentric coordinates of its projection onto
// the triangle's plane, and its offset along the normal.
void attach(const geometry::Surface& s, const Nearest& nr, const Vec3& p, double cell_volume,
            WallParticles& walls) {
  const auto& t = s.triangles[nr.triangle];
  const Vec3& a = s.nodes_m[t[0]];
  const Vec3 e1 = s.nodes_m[t[1]] - a, e2 = s.nodes_m[t[2]] - a;
  const Vec3 normal = e1.cross(e2).normalized();
  const double offset = (p - a).dot(normal);
  const Vec3 r = p - offset * normal - a;
  const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2);
  const double r1 = r.dot(e1), r2 = r.dot(e2);
  const double det = d11 * d22 - d12 * d12;
  const double l1 = (d22 * r1 - d12 * r2) / det;
  const double l2 = (d11 * r2 - d12 * r1) / det;
  walls.add(nr.surface, nr.triangle, {1.0 - l1 - l2, l1, l2}, offset, cell_volume, p);
}

}  // namespace

Lattice build_lattice(const std::vector<const geometry::Surface*>& surfaces,
                      const LatticeSpec& spec) {
  const double dp = spec.dp_m;
  if (!(dp > 0.0) || !std::isfinite(dp)) throw Error("SPH lattice: spacing must be positive");
  if (!(spec.wall_depth_m >= 0.0)) throw Error("SPH lattice: wall depth must be >= 0");
  if (spec.dimension != 2 && spec.dimension != 3) throw Error("SPH lattice: dimension 2 or 3");
  const Box box = lattice_box(surfaces, spec);
  std::vector<Class> cls;
  std::vector<Nearest> nearest;
  classify(surfaces, spec, box, cls, nearest);
  const std::vector<std::uint8_t> reached = flood_fluid(spec, box, cls);

  Lattice out;
  out.cell_volume = spec.dimension == 2 ? dp * dp : dp * dp * dp;
  for (long long idx = 0; idx < box.total(); ++idx) {
    const Vec3 p = box.point(idx);
    if (reached[idx]) {
      out.fluid_points_m.push_back(p);  // reached points are never solid
      continue;
    }
    const Nearest& nr = nearest[idx];
    if (cls[idx] != Class::solid || -nr.signed_distance > spec.wall_depth_m) continue;
    attach(*surfaces[nr.surface], nr, p, out.cell_volume, out.walls);
  }
  return out;
}

std::vector<Vec3> fill_to_volume(const std::vector<Vec3>& points_m, double cell_volume,
                                 double volume, const Vec3& gravity_m_s2) {
  const double count_d = std::round(volume / cell_volume);
  if (!(count_d >= 1.0))
    throw Error(fmt::format("SPH fill: a volume of {:.4g} m³ holds no particle of {:.4g} m³",
                            volume, cell_volume));
  const auto count = static_cast<std::size_t>(count_d);
  if (count > points_m.size())
    throw Error(
        fmt::format("SPH fill: the volume {:.4g} m³ is more than the fluid region "
                    "holds ({:.4g} m³)",
                    volume, static_cast<double>(points_m.size()) * cell_volume));
  const Vec3 down = gravity_m_s2.norm() > 0.0 ? gravity_m_s2.normalized() : Vec3(0.0, -1.0, 0.0);
  std::vector<std::size_t> order(points_m.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  // Lowest first; within a lattice level in lattice order, so the fill is reproducible.
  auto depth = [&](std::size_t i) { return points_m[i].dot(down); };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return depth(a) > depth(b); });
  // The level the count ends in is filled partly: its points are taken evenly spread over it (in
  // lattice order, every M/K-th of its M points for the K still wanted), not the first K of
  // them, which would leave a step of one spacing in the free surface for the liquid to slosh
  // from.
  // Points of one level have the same depth to round-off; levels lie a spacing apart.
  const double level_tolerance = 1e-9;  // m
  std::size_t first = count, last = count;
  while (first > 0 &&
         std::abs(depth(order[first - 1]) - depth(order[count - 1])) <= level_tolerance)
    --first;
  if (count < order.size())
    while (last < order.size() &&
           std::abs(depth(order[last]) - depth(order[count - 1])) <= level_tolerance)
      ++last;
  std::vector<std::size_t> chosen(order.begin(),
                                  order.begin() + static_cast<std::ptrdiff_t>(first));
  const std::size_t level = last - first, wanted = count - first;
  for (std::size_t m = 0; m < level; ++m)
    if ((m + 1) * wanted / level > m * wanted / level) chosen.push_back(order[first + m]);
  order = std::move(chosen);
  std::sort(order.begin(), order.end());
  std::vector<Vec3> out;
  out.reserve(count);
  for (std::size_t i : order) out.push_back(points_m[i]);
  return out;
}

std::vector<Vec3> points_in_box(const std::vector<Vec3>& points_m, const Vec3& lower_m,
                                const Vec3& upper_m) {
  std::vector<Vec3> out;
  for (const Vec3& p : points_m)
    if ((p.array() >= lower_m.array()).all() && (p.array() <= upper_m.array()).all())
      out.push_back(p);
  return out;
}

}  // namespace millsim::sph

namespace millsim::sph {

Fluid fluid_at_rest(const std::vector<Vec3>& points_m, double cell_volume, const Tait& eos,
                    const Vec3& gravity_m_s2, double dp_m) {
  Fluid fluid;
  const double g = gravity_m_s2.norm();
  const Vec3 up = g > 0.0 ? Vec3(-gravity_m_s2 / g) : Vec3(0.0, 1.0, 0.0);
  double top = std::numeric_limits<double>::lowest();
  for (const Vec3& p : points_m) top = std::max(top, p.dot(up));
  const double surface = top + 0.5 * dp_m;
  for (const Vec3& p : points_m) {
    const double pressure = eos.background_Pa + eos.rho0_kg_m3 * g * (surface - p.dot(up));
    const double rho = eos.density(pressure);
    fluid.add(p, Vec3::Zero(), rho, rho * cell_volume);
  }
  return fluid;
}

Fluid fluid_uniform(const std::vector<Vec3>& points_m, double cell_volume, double rho0_kg_m3) {
  Fluid f;
  for (const Vec3& p : points_m) f.add(p, Vec3::Zero(), rho0_kg_m3, rho0_kg_m3 * cell_volume);
  return f;
}

}  // namespace millsim::sph
