// DemSystem's ball-wall contacts: one ball against the rigid walls turning about +z, through the
// sphere-triangle contacts of dem/surface_contacts.hpp.
#include "millsim/dem/system.hpp"

#include <algorithm>

#include "millsim/dem/impact_energy.hpp"
#include "millsim/dem/load_balance.hpp"
#include "millsim/dem/surface_contacts.hpp"
#include "millsim/dem/wear.hpp"

namespace millsim::dem {

void DemSystem::wall_forces(std::size_t b) {
  const std::size_t n_surf = walls_.size();
  // The ball's wall results hold meaning only while it has wall contacts (wall_slot_count_): they
  // are cleared at its first contact, so that most balls, far from the walls, write none.
  const auto clear_results = [&] {
    wall_force_[b].setZero();
    wall_torque_[b].setZero();
    wall_drive_torque_[b] = 0.0;
    wall_power_[b] = 0.0;
    wall_elastic_[b] = 0.0;
    for (std::size_t s = 0; s < n_surf; ++s) {
      wall_surface_torque_[b * n_surf + s] = 0.0;
      wall_surface_force_[b * n_surf + s].setZero();
    }
  };
  bool cleared = false;
  wall_slot_count_[wall_buffer_][b] = 0;
  wall_cost_[b] = 0.0F;
  if (walls_.empty()) return;

  const Mat3& rot = wall_rotation_;
  const Vec3 x_lab = balls_.position_m[b];
  const Vec3 x = rot.transpose() * x_lab;  // ball centre in the wall's body frame
  const double radius = balls_.radius_m[b];
  const Vec3 omega_wall = wall_omega_rad_s_ * Vec3::UnitZ();
  const double dt = settings_.dt_s;
  // Last step's contacts are in the other buffer: read them there, write this step's here.
  const SurfaceScan scan = surface_contacts(
      MeshTriangles(wall_grid_, walls_, settings_.exact_surfaces, triangle_free_radius_m_), x,
      radius, wall_merge_cos_, wall_slots_[wall_buffer_ ^ 1][b],
      wall_slot_count_[wall_buffer_ ^ 1][b], wall_slots_[wall_buffer_][b],
      [](auto& slot) -> auto& { return slot; },
      [&](const WallCandidate& c, WallSlot& slot, bool inherited) {
        const Vec3 n = rot * c.normal;
        const Vec3 p = rot * c.point;  // contact point on the wall, lab frame
        const Vec3 branch = p - x_lab;
        const Vec3 v_wall = omega_wall.cross(p);
        const ContactKinematics kin{
            n,
            c.overlap_m,
            balls_.velocity_m_s[b] + balls_.omega_rad_s[b].cross(branch) - v_wall,
            balls_.omega_rad_s[b] - omega_wall,
            radius,
            balls_.mass_kg[b]};
        // A contact that inherits no history is a new impact: book its normal impact energy.
        slot.impact_J = inherited ? 0.0 : impact_energy_J(kin);
        const ContactResult r = evaluate_contact(ball_wall_, kin, slot.history, dt);
        slot.triangle = c.triangle;
        if (settings_.wear.on())
          slot.wear_m3 =
              contact_wear_m3(settings_.wear,
                              {n, kin.velocity_rel_m_s, balls_.velocity_m_s[b] - v_wall,
                               r.normal_force_N, r.force_N.norm(), balls_.mass_kg[b], !inherited},
                              dt);
        if (!cleared) clear_results();
        cleared = true;
        wall_force_[b] += r.force_N;
        wall_torque_[b] += branch.cross(r.force_N) + r.rolling_torque_Nm;
        // Moment about the axis of the force on the ball: what the drive supplies. The rolling
        // moment acts on the wall as well (reaction −M_r, its z part counts towards the drive).
        const double tz = p.cross(r.force_N)[2] + r.rolling_torque_Nm[2];
        wall_drive_torque_[b] += tz;
        wall_power_[b] += r.force_N.dot(v_wall) + r.rolling_torque_Nm.dot(omega_wall);
        wall_surface_torque_[b * n_surf + c.surface] -= tz;
        wall_surface_force_[b * n_surf + c.surface] -= r.force_N;
        wall_elastic_[b] += r.elastic_energy_J;
        slot.work = r.work;
        slot.point_lab = p;
        overlap_ratio_[b] = std::max(overlap_ratio_[b], c.overlap_m / radius);
        contact_omega2_[b] =
            std::max(contact_omega2_[b],
                     std::max(ball_wall_weights_.normal * r.normal_stiffness_N_m,
                              ball_wall_weights_.tangential * r.tangential_stiffness_N_m) /
                         kin.m_eff_kg);
      },
      dissipated_tangential_[b], dissipated_rolling_[b]);
  wall_slot_count_[wall_buffer_][b] = static_cast<std::uint8_t>(scan.contacts);
  wall_cost_[b] = kCostScanned * static_cast<float>(scan.scanned) +
                  kCostTested * static_cast<float>(scan.tested) +
                  kCostContact * static_cast<float>(scan.contacts);
}

}  // namespace millsim::dem
