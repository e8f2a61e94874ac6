// The member lists of the SPH state types for checkpoints (io/archive.hpp): one list writes and
// reads.
#pragma once

#include <type_traits>

#include "millsim/sph/system.hpp"

namespace millsim::sph {

template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, Fluid>
void members(A& a, S& f) {
  a.field("position_m", f.position_m);
  a.field("velocity_m_s", f.velocity_m_s);
  a.field("acceleration_m_s2", f.acceleration_m_s2);
  a.field("density_kg_m3", f.density_kg_m3);
  a.field("density_rate", f.density_rate);
  a.field("mass_kg", f.mass_kg);
  a.field("pressure_Pa", f.pressure_Pa);
  a.field("id", f.id);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, WallGuardLoad>
void members(A& a, S& g) {
  a.field("surface", g.surface);
  a.field("triangle", g.triangle);
  a.field("weight", g.weight);
  a.field("point_m", g.point_m);
  a.field("wall_velocity_m_s", g.wall_velocity_m_s);
  a.field("force_N", g.force_N);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, SphState>
void members(A& a, S& s) {
  a.field("fluid", s.fluid);
  a.field("wall_position", s.wall_position);
  a.field("wall_velocity", s.wall_velocity);
  a.field("wall_acceleration", s.wall_acceleration);
  a.field("wall_no_slip", s.wall_no_slip);
  a.field("wall_force", s.wall_force);
  a.field("wall_pressure", s.wall_pressure);
  a.field("wall_density", s.wall_density);
  a.field("ff_start", s.ff_start);
  a.field("ff", s.ff);
  a.field("fw_start", s.fw_start);
  a.field("fw", s.fw);
  a.field("wf_start", s.wf_start);
  a.field("wf", s.wf);
  a.field("fluid_at_build", s.fluid_at_build);
  a.field("wall_at_build", s.wall_at_build);
  a.field("shift", s.shift);
  a.field("guard", s.guard);
  a.field("wall_corrections", s.wall_corrections);
  a.field("density_holds", s.density_holds);
  a.field("steps", s.steps);
  a.field("rebuilds", s.rebuilds);
  a.field("wall_work_J", s.wall_work_J);
  a.field("wall_power_W", s.wall_power_W);
  a.field("initial_mechanical_J", s.initial_mechanical_J);
  a.field("ranks", s.ranks);
  a.field("axis", s.axis);
  a.field("slab_cuts_m", s.slab_cuts_m);
  a.field("owned", s.owned);
  a.field("ghost_send", s.ghost_send);
  a.field("ghost_recv", s.ghost_recv);
  a.field("global_particles", s.global_particles);
}

}  // namespace millsim::sph
