#include "millsim/coupling/sph_dem.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/geometry/sphere.hpp"
#include "millsim/spatial/cell_grid.hpp"

namespace millsim::coupling {

namespace {

// The boundary particles of a ball of radius R, in its own frame: concentric shells one spacing
// thick from the surface inwards, to the wall depth or the centre. A shell from r_i to r_o holds
// N = round(V / dp³) particles (V its volume) spread evenly over the sphere of radius
// r_o − dp/2 (Adami's first layer half a spacing behind the wall), each of volume V / N, so that
// the particles' volumes add up to the ball's volume over the depth they fill; a core smaller than
// a spacing is one particle at the centre.
struct ShellPoint {
  Vec3 x;
  double volume;
};

std::vector<ShellPoint> shell_points(double R, double dp, double depth) {
  std::vector<ShellPoint> out;
  for (int k = 0;; ++k) {
    const double outer = R - k * dp;
    if (outer <= 0.0 || k * dp >= depth) break;
    const double inner = std::max(0.0, outer - dp);
    const double V = 4.0 / 3.0 * kPi * (outer * outer * outer - inner * inner * inner);
    const long n = std::max(1L, std::lround(V / (dp * dp * dp)));
    if (n == 1 && inner == 0.0) {
      out.push_back({Vec3::Zero(), V});
      break;
    }
    const double r = inner > 0.0 ? outer - 0.5 * dp : outer / std::cbrt(2.0);
    for (const Vec3& d : geometry::fibonacci_directions(static_cast<int>(n)))
      out.push_back({r * d, V / static_cast<double>(n)});
  }
  return out;
}

}  // namespace

SphDemCoupling::SphDemCoupling(const dem::Balls& balls, SphDemSettings settings,
                               Index first_surface)
    : settings_(settings), first_surface_(first_surface) {
  if (!(settings_.dp_m > 0.0)) throw Error("SPH-DEM coupling: the spacing must be positive");
  unit_ = geometry::icosphere(1.0, settings_.sphere_subdivisions, "ball");
  // The face centres' directions, for attaching each boundary particle to the face it lies under.
  std::vector<Vec3> face_direction;
  for (const auto& t : unit_.triangles)
    face_direction.push_back(
        (unit_.nodes_m[t[0]] + unit_.nodes_m[t[1]] + unit_.nodes_m[t[2]]).normalized());
  const std::size_t nb = balls.size();
  surfaces_.resize(nb);
  pair_.assign(nb, BallLoad{});
  correction_.assign(nb, BallLoad{});
  // Balls of the same radius share their particle layout.
  double layout_radius = -1.0;
  std::vector<ShellPoint> layout;
  std::vector<std::array<double, 3>> layout_weight;
  std::vector<double> layout_offset;
  std::vector<Index> layout_triangle;
  for (std::size_t b = 0; b < nb; ++b) {
    const double R = balls.radius_m[b];
    max_radius_m_ = std::max(max_radius_m_, R);
    geometry::Surface& s = surfaces_[b];
    s.name = fmt::format("ball_{}", b);
    s.triangles = unit_.triangles;
    s.nodes_m.resize(unit_.nodes_m.size());
    s.velocities_m_s.assign(unit_.nodes_m.size(), Vec3::Zero());
    s.clear_forces();
    for (std::size_t n = 0; n < unit_.nodes_m.size(); ++n)
      s.nodes_m[n] = balls.position_m[b] + R * unit_.nodes_m[n];
    if (R != layout_radius) {
      layout_radius = R;
      layout = shell_points(R, settings_.dp_m, settings_.wall_depth_m);
      layout_weight.clear();
      layout_offset.clear();
      layout_triangle.clear();
      for (const ShellPoint& p : layout) {
        // The face the point lies under (the centre: any face), and its coordinates over it:
        // x = Σ λ_i x_i + d n exactly, for any point, with λ from the projection onto the plane.
        Index best = 0;
        if (p.x.squaredNorm() > 0.0) {
          const Vec3 d = p.x.normalized();
          double best_dot = -2.0;
          for (std::size_t t = 0; t < face_direction.size(); ++t)
            if (face_direction[t].dot(d) > best_dot) {
              best_dot = face_direction[t].dot(d);
              best = static_cast<Index>(t);
            }
        }
        const auto& t = unit_.triangles[best];
        const Vec3 a = R * unit_.nodes_m[t[0]], bb = R * unit_.nodes_m[t[1]],
                   c = R * unit_.nodes_m[t[2]];
        const Vec3 e1 = bb - a, e2 = c - a;
        const Vec3 n = e1.cross(e2).normalized();
        const double dist = (p.x - a).dot(n);
        const Vec3 q = p.x - dist * n - a;
        const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2);
        const double r1 = q.dot(e1), r2 = q.dot(e2), det = d11 * d22 - d12 * d12;
        const double l1 = (d22 * r1 - d12 * r2) / det, l2 = (d11 * r2 - d12 * r1) / det;
        layout_weight.push_back({1.0 - l1 - l2, l1, l2});
        layout_offset.push_back(dist);
        layout_triangle.push_back(best);
      }
    }
    const Index surface = first_surface_ + static_cast<Index>(b);
    for (std::size_t k = 0; k < layout.size(); ++k)
      walls_.add(surface, layout_triangle[k], layout_weight[k], layout_offset[k], layout[k].volume,
                 balls.position_m[b] + layout[k].x);
  }
}

namespace {

// For each point, whether it lies deeper than margin inside a ball or, on a periodic slice, one
// of its images one period along z (a cell grid over the balls).
std::vector<std::uint8_t> inside_flags(const std::vector<Vec3>& points_m, const dem::Balls& balls,
                                       double max_radius_m, double margin_m, double period_z_m) {
  std::vector<std::uint8_t> inside(points_m.size(), 0);
  if (balls.size() == 0) return inside;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max()), hi = -lo;
  for (const Vec3& c : balls.position_m) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  const double r = max_radius_m;
  lo -= Vec3::Constant(2.0 * r);
  hi += Vec3::Constant(2.0 * r);
  spatial::CellGrid grid(lo, hi, 2.0 * r);
  grid.build(balls.position_m);
  const int images = period_z_m > 0.0 ? 1 : 0;
  parallel_for(points_m.size(), [&](std::size_t i) {
    for (int k = -images; k <= images; ++k) {
      const Vec3 p = points_m[i] + Vec3(0.0, 0.0, k * period_z_m);
      if (!grid.contains(p)) continue;
      grid.for_each_near(grid.cell_of(p), [&](Index b) {
        const double R = balls.radius_m[b] - margin_m;
        if (R > 0.0 && (p - balls.position_m[b]).squaredNorm() < R * R) inside[i] = 1;
      });
    }
  });
  return inside;
}

}  // namespace

std::vector<Vec3> SphDemCoupling::outside_balls(const std::vector<Vec3>& points_m,
                                                const dem::Balls& balls) const {
  const std::vector<std::uint8_t> inside =
      inside_flags(points_m, balls, max_radius_m_, 0.0, settings_.period_z_m);
  std::vector<Vec3> out;
  out.reserve(points_m.size());
  for (std::size_t i = 0; i < points_m.size(); ++i)
    if (!inside[i]) out.push_back(points_m[i]);
  return out;
}

std::size_t SphDemCoupling::fluid_inside(const std::vector<Vec3>& points_m, const dem::Balls& balls,
                                         double margin_m) const {
  const std::vector<std::uint8_t> inside =
      inside_flags(points_m, balls, max_radius_m_, margin_m, settings_.period_z_m);
  return static_cast<std::size_t>(std::count(inside.begin(), inside.end(), 1));
}

void SphDemCoupling::configure(sph::SphSystem& sph, const dem::Balls& balls) {
  if (sph.settings().penetration_limit >= 0.0)
    for (std::size_t b = 0; b < surfaces_.size(); ++b)
      sph.set_penetration_limit(first_surface_ + static_cast<Index>(b), kBallPenetrationLimit);
  move_surfaces(balls, sph);
}

void SphDemCoupling::move_surfaces(const dem::Balls& balls, sph::SphSystem& sph) {
  // Each ball writes only its own surface and sphere.
  parallel_for(surfaces_.size(), [&](std::size_t b) {
    geometry::Surface& s = surfaces_[b];
    const Vec3& c = balls.position_m[b];
    const Vec3& v = balls.velocity_m_s[b];
    const Vec3& w = balls.omega_rad_s[b];
    const double R = balls.radius_m[b];
    for (std::size_t n = 0; n < unit_.nodes_m.size(); ++n) {
      const Vec3 r = R * unit_.nodes_m[n];
      s.nodes_m[n] = c + r;
      s.velocities_m_s[n] = v + w.cross(r);
    }
    sph.set_sphere(first_surface_ + static_cast<Index>(b), sph::Sphere{c, R, v, w});
  });
}

void SphDemCoupling::gather(const sph::SphSystem& sph, const dem::Balls& balls) {
  std::fill(pair_.begin(), pair_.end(), BallLoad{});
  std::fill(correction_.begin(), correction_.end(), BallLoad{});
  const Index nb = static_cast<Index>(surfaces_.size());
  const sph::WallParticles& wp = sph.walls();
  for (std::size_t w = 0; w < wp.size(); ++w) {
    const Index b = wp.surface[w] - first_surface_;
    if (b < 0 || b >= nb) continue;
    const Vec3& F = wp.force_N[w];
    pair_[b].force_N += F;
    pair_[b].torque_Nm += (wp.position_m[w] - balls.position_m[b]).cross(F);
  }
  for (const sph::WallGuardLoad& g : sph.last_wall_corrections()) {
    const Index b = g.surface - first_surface_;
    if (b < 0 || b >= nb) continue;
    correction_[b].force_N += g.force_N;
    correction_[b].torque_Nm += (g.point_m - balls.position_m[b]).cross(g.force_N);
  }
}

// Kicks ball k of `balls` by the loads of ball b over the two intervals; returns the kinetic
// energy it gained.
double SphDemCoupling::kick_ball(dem::Balls& balls, std::size_t k, std::size_t b, double pair_dt_s,
                                 double correction_dt_s) const {
  const Vec3 impulse = pair_dt_s * pair_[b].force_N + correction_dt_s * correction_[b].force_N;
  const Vec3 angular = pair_dt_s * pair_[b].torque_Nm + correction_dt_s * correction_[b].torque_Nm;
  const double m = balls.mass_kg[k], I = balls.inertia_kg_m2[k];
  Vec3& v = balls.velocity_m_s[k];
  Vec3& w = balls.omega_rad_s[k];
  const double before = 0.5 * m * v.squaredNorm() + 0.5 * I * w.squaredNorm();
  v += impulse / m;
  w += angular / I;
  return 0.5 * m * v.squaredNorm() + 0.5 * I * w.squaredNorm() - before;
}

void SphDemCoupling::kick(dem::Balls& balls, double pair_dt_s, double correction_dt_s) {
  double work = 0.0;
  for (std::size_t b = 0; b < surfaces_.size(); ++b)
    work += kick_ball(balls, b, b, pair_dt_s, correction_dt_s);
  work_on_balls_J_ += work;
}

void SphDemCoupling::sum_loads(const Comm& comm) {
  std::vector<double>& sums = reduce_buffer_;
  sums.resize(12 * pair_.size());
  for (std::size_t b = 0; b < pair_.size(); ++b)
    for (int d = 0; d < 3; ++d) {
      sums[12 * b + d] = pair_[b].force_N[d];
      sums[12 * b + 3 + d] = pair_[b].torque_Nm[d];
      sums[12 * b + 6 + d] = correction_[b].force_N[d];
      sums[12 * b + 9 + d] = correction_[b].torque_Nm[d];
    }
  comm.sum(sums);
  for (std::size_t b = 0; b < pair_.size(); ++b)
    for (int d = 0; d < 3; ++d) {
      pair_[b].force_N[d] = sums[12 * b + d];
      pair_[b].torque_Nm[d] = sums[12 * b + 3 + d];
      correction_[b].force_N[d] = sums[12 * b + 6 + d];
      correction_[b].torque_Nm[d] = sums[12 * b + 9 + d];
    }
}

void SphDemCoupling::kick_held(dem::Balls& held, const std::vector<Index>& global_id,
                               const std::vector<std::uint8_t>& owned, const Comm& comm,
                               double pair_dt_s, double correction_dt_s) {
  if (global_id.size() != held.size() || owned.size() != held.size())
    throw Error("SPH-DEM coupling: the held balls' numbers do not match the balls");
  double work = 0.0;
  for (std::size_t k = 0; k < held.size(); ++k) {
    const auto b = static_cast<std::size_t>(global_id[k]);
    if (b >= pair_.size()) throw Error("SPH-DEM coupling: a held ball is not of the charge");
    const double gained = kick_ball(held, k, b, pair_dt_s, correction_dt_s);
    if (owned[k]) work += gained;
  }
  work_on_balls_J_ += comm.sum(work);
}

Vec3 SphDemCoupling::total_force_N() const {
  Vec3 f = Vec3::Zero();
  for (std::size_t b = 0; b < pair_.size(); ++b) f += pair_[b].force_N + correction_[b].force_N;
  return f;
}

}  // namespace millsim::coupling
