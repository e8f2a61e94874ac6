// The member lists of the coupling state types for checkpoints (io/archive.hpp): one list writes
// and reads.
#pragma once

#include <type_traits>

#include "millsim/coupling/dem_fem.hpp"
#include "millsim/coupling/sph_fem.hpp"
#include "millsim/dem/state_fields.hpp"

namespace millsim::coupling {

template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, DemFemSlot>
void members(A& a, S& s) {
  a.field("wall", s.wall);
  a.field("nodes", s.nodes);
  a.field("weights", s.weights);
  a.field("force_N", s.force_N);
  a.field("rolling_torque_Nm", s.rolling_torque_Nm);
  a.field("wall_velocity_m_s", s.wall_velocity_m_s);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, DemFemState>
void members(A& a, S& s) {
  a.field("slots", s.slots);
  a.field("count", s.count);
  a.field("elastic", s.elastic);
  a.field("dissipated_normal", s.dissipated_normal);
  a.field("dissipated_tangential", s.dissipated_tangential);
  a.field("dissipated_rolling", s.dissipated_rolling);
  a.field("work_on_balls_J", s.work_on_balls_J);
  a.field("gid", s.gid);
  a.field("owned", s.owned);
}

}  // namespace millsim::coupling
