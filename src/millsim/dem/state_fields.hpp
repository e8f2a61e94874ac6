// The member lists of the DEM state types for checkpoints (io/archive.hpp): one list writes and
// reads.
#pragma once

#include <type_traits>

#include "millsim/dem/system.hpp"

namespace millsim::dem {

template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, ContactHistory>
void members(A& a, S& h) {
  a.field("tangential_spring_m", h.tangential_spring_m);
  a.field("rolling_moment_Nm", h.rolling_moment_Nm);
  a.field("tangential_energy_J", h.tangential_energy_J);
  a.field("rolling_energy_J", h.rolling_energy_J);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, ContactWork>
void members(A& a, S& w) {
  a.field("normal", w.normal);
  a.field("normal_damping_N", w.normal_damping_N);
  a.field("tangential_N", w.tangential_N);
  a.field("rolling_Nm", w.rolling_Nm);
  a.field("tangential_energy_change_J", w.tangential_energy_change_J);
  a.field("rolling_energy_change_J", w.rolling_energy_change_J);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, WallSlot>
void members(A& a, S& s) {
  a.field("surface", s.surface);
  a.field("point_body", s.point_body);
  a.field("history", s.history);
  a.field("work", s.work);
  a.field("point_lab", s.point_lab);
  a.field("impact_J", s.impact_J);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, WallLoad>
void members(A& a, S& l) {
  a.field("force_N", l.force_N);
  a.field("torque_z_Nm", l.torque_z_Nm);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, Balls>
void members(A& a, S& b) {
  a.field("position_m", b.position_m);
  a.field("velocity_m_s", b.velocity_m_s);
  a.field("omega_rad_s", b.omega_rad_s);
  a.field("force_N", b.force_N);
  a.field("torque_Nm", b.torque_Nm);
  a.field("radius_m", b.radius_m);
  a.field("mass_kg", b.mass_kg);
  a.field("inertia_kg_m2", b.inertia_kg_m2);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, DemState>
void members(A& a, S& s) {
  a.field("balls", s.balls);
  a.field("wall_angle_rad", s.wall_angle_rad);
  a.field("wall_omega_rad_s", s.wall_omega_rad_s);
  a.field("steps", s.steps);
  a.field("rebuilds", s.rebuilds);
  a.field("drive_torque_Nm", s.drive_torque_Nm);
  a.field("drive_work_J", s.drive_work_J);
  a.field("pair_contacts", s.pair_contacts);
  a.field("wall_contacts", s.wall_contacts);
  a.field("start", s.start);
  a.field("partner", s.partner);
  a.field("pair_history", s.pair_history);
  a.field("position_at_build", s.position_at_build);
  a.field("pair_force", s.pair_force);
  a.field("pair_torque_i", s.pair_torque_i);
  a.field("pair_torque_j", s.pair_torque_j);
  a.field("pair_elastic", s.pair_elastic);
  a.field("pair_active", s.pair_active);
  a.field("pair_work", s.pair_work);
  a.field("pair_arm", s.pair_arm);
  a.field("wall_slots", s.wall_slots);
  a.field("wall_slot_count", s.wall_slot_count);
  a.field("wall_force", s.wall_force);
  a.field("wall_torque", s.wall_torque);
  a.field("wall_drive_torque", s.wall_drive_torque);
  a.field("wall_power", s.wall_power);
  a.field("wall_elastic", s.wall_elastic);
  a.field("wall_surface_torque", s.wall_surface_torque);
  a.field("wall_surface_force", s.wall_surface_force);
  a.field("wall_loads", s.wall_loads);
  a.field("dissipated_normal", s.dissipated_normal);
  a.field("dissipated_tangential", s.dissipated_tangential);
  a.field("dissipated_rolling", s.dissipated_rolling);
  a.field("overlap_ratio", s.overlap_ratio);
  a.field("ranks", s.ranks);
  a.field("slab_cuts_m", s.slab_cuts_m);
  a.field("gid", s.gid);
  a.field("owned", s.owned);
  a.field("ghost_send", s.ghost_send);
  a.field("ghost_recv", s.ghost_recv);
  a.field("list_gid", s.list_gid);
  a.field("global_balls", s.global_balls);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, EnergyBudget>
void members(A& a, S& e) {
  a.field("kinetic_J", e.kinetic_J);
  a.field("potential_J", e.potential_J);
  a.field("elastic_J", e.elastic_J);
  a.field("drive_work_J", e.drive_work_J);
  a.field("dissipated_normal_J", e.dissipated_normal_J);
  a.field("dissipated_tangential_J", e.dissipated_tangential_J);
  a.field("dissipated_rolling_J", e.dissipated_rolling_J);
}

}  // namespace millsim::dem
