// DemSystem: construction, the wall motion, the first evaluation and the energy ledger. The
// rest of the class is implemented by topic in the other files of dem/ (see system.hpp).
#include "millsim/dem/system.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/rotation.hpp"

namespace millsim::dem {

namespace {

constexpr double kSkinFractionOfRadius = 0.1;

// The distance from the z axis to the triangle (a, b, c): from the origin to its projection on
// the xy plane, 0 when the projection holds the origin.
double distance_to_axis_m(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Eigen::Vector2d p[3] = {a.head<2>(), b.head<2>(), c.head<2>()};
  double d = std::numeric_limits<double>::infinity();
  int positive = 0, negative = 0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d& u = p[k];
    const Eigen::Vector2d& v = p[(k + 1) % 3];
    const Eigen::Vector2d e = v - u;
    const double len2 = e.squaredNorm();
    const double s = len2 > 0.0 ? std::clamp(-u.dot(e) / len2, 0.0, 1.0) : 0.0;
    d = std::min(d, (u + s * e).norm());
    const double side = u.x() * e.y() - u.y() * e.x();  // origin's side of the edge
    positive += side > 0.0;
    negative += side < 0.0;
  }
  return (positive == 0 || negative == 0) ? 0.0 : d;
}

}  // namespace

DemSystem::DemSystem(Balls balls, PairLaw ball_ball, PairLaw ball_wall,
                     std::vector<geometry::TriangleMesh> walls_body_frame, DemSettings settings)
    : balls_(std::move(balls)),
      ball_ball_(ball_ball),
      ball_wall_(ball_wall),
      walls_(std::move(walls_body_frame)),
      settings_(settings),
      grid_(settings.domain_lower_m, settings.domain_upper_m, 1.0) {
  const std::size_t n = balls_.size();
  for (double r : balls_.radius_m) max_radius_m_ = std::max(max_radius_m_, r);
  if (n > 0 && !(max_radius_m_ > 0.0)) throw Error("DEM: ball radii must be positive");
  if (settings_.skin_m <= 0.0) settings_.skin_m = kSkinFractionOfRadius * max_radius_m_;
  wall_merge_cos_ = std::cos(settings_.wall_merge_angle_deg * kRadPerDeg);
  const double cell = std::max(2.0 * max_radius_m_ + settings_.skin_m, 1e-9);
  grid_ = spatial::CellGrid(settings_.domain_lower_m, settings_.domain_upper_m, cell,
                            settings_.period_z_m > 0.0);

  // The exact surfaces' triangles stay out of the grid: an empty mesh keeps the others' indices.
  std::vector<std::uint8_t> exact(walls_.size(), 0);
  for (const ExactSurface& e : settings_.exact_surfaces) {
    if (e.surface < 0 || static_cast<std::size_t>(e.surface) >= walls_.size())
      throw Error(fmt::format("DEM: exact surface {} is not one of the {} walls", e.surface,
                              walls_.size()));
    exact[e.surface] = 1;
  }
  static const geometry::TriangleMesh kNoTriangles;
  std::vector<const geometry::TriangleMesh*> meshes;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    meshes.push_back(exact[w] ? &kNoTriangles : &walls_[w]);
    wall_names_.push_back(walls_[w].name);
  }
  // Wall cells of one radius: a ball looks at the triangles within reach of its own cell only.
  if (!walls_.empty())
    wall_grid_ = spatial::TriangleGrid(meshes, max_radius_m_, std::max(max_radius_m_, 1e-9));
  triangle_free_radius_m_ = std::numeric_limits<double>::infinity();
  for (const auto* m : meshes)
    for (const auto& t : m->triangles)
      triangle_free_radius_m_ =
          std::min(triangle_free_radius_m_,
                   distance_to_axis_m(m->nodes_m[t[0]], m->nodes_m[t[1]], m->nodes_m[t[2]]));
  wall_loads_.assign(walls_.size(), WallLoad{});

  for (int buf = 0; buf < 2; ++buf) {
    wall_slots_[buf].resize(n);
    wall_slot_count_[buf].assign(n, 0);
  }
  dissipated_normal_.assign(n, 0.0);
  dissipated_tangential_.assign(n, 0.0);
  dissipated_rolling_.assign(n, 0.0);
  resize_per_ball(n);
  gid_.resize(n);
  std::iota(gid_.begin(), gid_.end(), Index{0});
  owned_.assign(n, 1);
  owned_count_ = global_balls_ = n;
  ball_ball_weights_ = stability_weights(ball_ball_);
  ball_wall_weights_ = stability_weights(ball_wall_);
}

void DemSystem::resize_per_ball(std::size_t n) {
  // The results of one evaluation, recomputed by the next: sized, not carried.
  wall_force_.assign(n, Vec3::Zero());
  wall_torque_.assign(n, Vec3::Zero());
  wall_drive_torque_.assign(n, 0.0);
  wall_power_.assign(n, 0.0);
  wall_elastic_.assign(n, 0.0);
  wall_surface_torque_.assign(n * walls_.size(), 0.0);
  wall_surface_force_.assign(n * walls_.size(), Vec3::Zero());
  overlap_ratio_.assign(n, 0.0);
  contact_omega2_.assign(n, 0.0);
  external_force_N_.assign(n, Vec3::Zero());
  external_torque_Nm_.assign(n, Vec3::Zero());
}

void DemSystem::set_wall_motion(double angle_rad, double omega_rad_s) {
  wall_angle_rad_ = angle_rad;
  wall_omega_rad_s_ = omega_rad_s;
  wall_rotation_ = rotation_z(angle_rad);
}

void DemSystem::initialise() {
  rebuild_neighbours();
  compute_forces(/*final_kick=*/false);
  // The ledgers count from the initial state: what this first evaluation booked is not a step.
  std::fill(dissipated_normal_.begin(), dissipated_normal_.end(), 0.0);
  std::fill(dissipated_tangential_.begin(), dissipated_tangential_.end(), 0.0);
  std::fill(dissipated_rolling_.begin(), dissipated_rolling_.end(), 0.0);
}

EnergyBudget DemSystem::energy() const {
  EnergyBudget e;
  const Vec3 g = settings_.gravity_m_s2;
  // Summed in global order: the same bits in any storage order of the balls.
  for (std::size_t q = 0; q < balls_.size(); ++q) {
    const std::size_t b = by_number(q);
    if (!owned_[b]) continue;
    e.kinetic_J += 0.5 * balls_.mass_kg[b] * balls_.velocity_m_s[b].squaredNorm() +
                   0.5 * balls_.inertia_kg_m2[b] * balls_.omega_rad_s[b].squaredNorm();
    e.potential_J -= balls_.mass_kg[b] * g.dot(balls_.position_m[b]);
    if (wall_slot_count_[wall_buffer_][b] > 0) e.elastic_J += wall_elastic_[b];
    e.dissipated_normal_J += dissipated_normal_[b];
    e.dissipated_tangential_J += dissipated_tangential_[b];
    e.dissipated_rolling_J += dissipated_rolling_[b];
  }
  for (std::size_t q = 0; q < balls_.size(); ++q) {
    const std::size_t i = by_number(q);
    if (owned_[i])
      for (Index k = start_[i]; k < start_[i + 1]; ++k) e.elastic_J += pair_elastic_[k];
  }
  if (comm_) {
    std::array<double, 6> sums = {e.kinetic_J,
                                  e.potential_J,
                                  e.elastic_J,
                                  e.dissipated_normal_J,
                                  e.dissipated_tangential_J,
                                  e.dissipated_rolling_J};
    comm_->sum(sums);
    e.kinetic_J = sums[0];
    e.potential_J = sums[1];
    e.elastic_J = sums[2];
    e.dissipated_normal_J = sums[3];
    e.dissipated_tangential_J = sums[4];
    e.dissipated_rolling_J = sums[5];
  }
  e.drive_work_J = drive_work_J_;
  return e;
}

}  // namespace millsim::dem
