// The member lists of the FE state types for checkpoints (io/archive.hpp): one list writes and
// reads.
#pragma once

#include <type_traits>

#include "millsim/fem/system.hpp"

namespace millsim::fem {

template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, FeEnergy>
void members(A& a, S& e) {
  a.field("kinetic_J", e.kinetic_J);
  a.field("strain_J", e.strain_J);
  a.field("hourglass_J", e.hourglass_J);
  a.field("damping_J", e.damping_J);
  a.field("external_work_J", e.external_work_J);
  a.field("coupling_work_J", e.coupling_work_J);
  a.field("drive_work_J", e.drive_work_J);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, FeState>
void members(A& a, S& f) {
  a.field("steps", f.steps);
  a.field("time_s", f.time_s);
  a.field("position_m", f.position_m);
  a.field("velocity_m_s", f.velocity_m_s);
  a.field("acceleration_m_s2", f.acceleration_m_s2);
  a.field("von_mises_peak_Pa", f.von_mises_peak_Pa);
  a.field("energy", f.energy);
}

}  // namespace millsim::fem
