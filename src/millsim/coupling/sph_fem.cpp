#include "millsim/coupling/sph_fem.hpp"

#include <fmt/format.h>

#include "millsim/core/error.hpp"
#include "millsim/core/rotation.hpp"

namespace millsim::coupling {

SphFemCoupling::SphFemCoupling(const geometry::Surface& structure, double angle_rad,
                               double omega_rad_s, Index surface_index)
    : surface_index_(surface_index) {
  wall_.name = structure.name.empty() ? "structure" : structure.name;
  wall_.triangles = structure.triangles;
  place_wall(structure, angle_rad);
  // At rest in the mill's frame: the drive's rotation only.
  for (std::size_t i = 0; i < wall_.nodes_m.size(); ++i)
    wall_.velocities_m_s[i] = omega_rad_s * Vec3::UnitZ().cross(wall_.nodes_m[i]);
  omega_rad_s_ = omega_rad_s;
  rigid_accelerations(omega_rad_s, 0.0);
  held_N_.assign(wall_.nodes_m.size(), Vec3::Zero());
}

void SphFemCoupling::check_fits(const geometry::Surface& structure) const {
  if (structure.nodes_m.size() != wall_.nodes_m.size())
    throw Error(fmt::format("SPH-FEM coupling: the structure surface has {} nodes, the pulp's "
                            "copy {}",
                            structure.nodes_m.size(), wall_.nodes_m.size()));
}

void SphFemCoupling::place_wall(const geometry::Surface& structure, double angle_rad) {
  if (!wall_.nodes_m.empty()) check_fits(structure);
  wall_.nodes_m = structure.nodes_m;
  wall_.velocities_m_s = structure.velocities_m_s;
  wall_.clear_forces();
  wall_.accelerations_m_s2.assign(wall_.nodes_m.size(), Vec3::Zero());
  const Mat3 back = rotation_z(angle_rad).transpose();
  body_m_.resize(wall_.nodes_m.size());
  for (std::size_t i = 0; i < wall_.nodes_m.size(); ++i) body_m_[i] = back * wall_.nodes_m[i];
}

void SphFemCoupling::move_wall(const geometry::Surface& structure, double angle_rad,
                               double omega_rad_s, double dt_s) {
  check_fits(structure);
  const Mat3 rot = rotation_z(angle_rad);
  const Mat3 back = rot.transpose();
  for (std::size_t i = 0; i < wall_.nodes_m.size(); ++i) {
    const Vec3& x = structure.nodes_m[i];
    const Vec3 body = back * x;
    // The rotation exactly, the deformation as its mean rate over the SPH step.
    wall_.nodes_m[i] = x;
    wall_.velocities_m_s[i] =
        omega_rad_s * Vec3::UnitZ().cross(x) + rot * ((body - body_m_[i]) / dt_s);
    body_m_[i] = body;
  }
  rigid_accelerations(omega_rad_s, (omega_rad_s - omega_rad_s_) / dt_s);
  omega_rad_s_ = omega_rad_s;
}

void SphFemCoupling::rigid_accelerations(double omega_rad_s, double omega_dot_rad_s2) {
  wall_.accelerations_m_s2.resize(wall_.nodes_m.size());
  for (std::size_t i = 0; i < wall_.nodes_m.size(); ++i) {
    const Vec3& x = wall_.nodes_m[i];
    wall_.accelerations_m_s2[i] = omega_dot_rad_s2 * Vec3::UnitZ().cross(x) -
                                  omega_rad_s * omega_rad_s * Vec3(x[0], x[1], 0.0);
  }
}

void SphFemCoupling::gather(const sph::SphSystem& sph,
                            const std::function<void(std::vector<Vec3>&)>& route) {
  const auto& forces = sph.node_forces_N();
  if (surface_index_ < 0 || static_cast<std::size_t>(surface_index_) >= forces.size() ||
      forces[surface_index_].size() != held_N_.size())
    throw Error(fmt::format("SPH-FEM coupling: surface {} of the SPH system is not the "
                            "structure's copy",
                            surface_index_));
  held_N_ = forces[surface_index_];
  if (route) route(held_N_);
}

void SphFemCoupling::apply_kick(geometry::Surface& structure, double kick_s, double dt_fe_s) {
  if (structure.forces_N.size() != held_N_.size())
    structure.forces_N.resize(held_N_.size(), Vec3::Zero());
  const double scale = kick_s / dt_fe_s;
  for (std::size_t i = 0; i < held_N_.size(); ++i) structure.forces_N[i] += scale * held_N_[i];
  velocity_before_kick_ = structure.velocities_m_s;
}

void SphFemCoupling::book_kick(const geometry::Surface& structure, double kick_s) {
  double w = 0.0;
  for (std::size_t i = 0; i < held_N_.size(); ++i)
    w += held_N_[i].dot(0.5 * (velocity_before_kick_[i] + structure.velocities_m_s[i]));
  work_on_structure_J_ += kick_s * w;
}

SphFemState SphFemCoupling::state() const {
  return SphFemState{wall_.nodes_m, wall_.velocities_m_s, body_m_, omega_rad_s_,
                     work_on_structure_J_};
}

void SphFemCoupling::restore(SphFemState state) {
  const std::size_t n = wall_.nodes_m.size();
  if (state.wall_m.size() != n || state.wall_velocity_m_s.size() != n || state.body_m.size() != n)
    throw Error(fmt::format("the checkpoint's pulp-structure coupling has {} nodes, the "
                            "scenario's structure surface {}",
                            state.wall_m.size(), n));
  wall_.nodes_m = std::move(state.wall_m);
  wall_.velocities_m_s = std::move(state.wall_velocity_m_s);
  body_m_ = std::move(state.body_m);
  omega_rad_s_ = state.omega_rad_s;
  work_on_structure_J_ = state.work_on_structure_J;
}

Vec3 SphFemCoupling::total_force_N() const {
  Vec3 f = Vec3::Zero();
  for (const Vec3& h : held_N_) f += h;
  return f;
}

double SphFemCoupling::torque_z_Nm() const {
  double t = 0.0;
  for (std::size_t i = 0; i < held_N_.size(); ++i)
    t += wall_.nodes_m[i][0] * held_N_[i][1] - wall_.nodes_m[i][1] * held_N_[i][0];
  return t;
}

}  // namespace millsim::coupling
