// The member lists of the analysis accumulators for checkpoints (io/archive.hpp): one list writes
// and reads.
#pragma once

#include <type_traits>

#include "millsim/analysis/impact_histogram.hpp"
#include "millsim/analysis/liner_wear.hpp"
#include "millsim/analysis/torque_meter.hpp"

namespace millsim::analysis {

template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, LinerWear::State>
void members(A& a, S& s) {
  a.field("volume_m3", s.volume_m3);
  a.field("window_s", s.window_s);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, TorqueSample>
void members(A& a, S& s) {
  a.field("time_s", s.time_s);
  a.field("angle_rad", s.angle_rad);
  a.field("omega_rad_s", s.omega_rad_s);
  a.field("torque_Nm", s.torque_Nm);
  a.field("power_W", s.power_W);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, TorqueMeterState>
void members(A& a, S& s) {
  a.field("started", s.started);
  a.field("origin_s", s.origin_s);
  a.field("next_sample", s.next_sample);
  a.field("last_time_s", s.last_time_s);
  a.field("last_angle_rad", s.last_angle_rad);
  a.field("last_torque_Nm", s.last_torque_Nm);
  a.field("has_last_torque", s.has_last_torque);
  a.field("interval_angle_rad", s.interval_angle_rad);
  a.field("interval_duration_s", s.interval_duration_s);
  a.field("interval_impulse_Nms", s.interval_impulse_Nms);
  a.field("interval_work_J", s.interval_work_J);
  a.field("samples", s.samples);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, ImpactHistogram::State>
void members(A& a, S& s) {
  a.field("counts", s.counts);
  a.field("energy_sums_J", s.energy_sums_J);
  a.field("below", s.below);
  a.field("above", s.above);
  a.field("rejected", s.rejected);
  a.field("below_energy_sums_J", s.below_energy_sums_J);
  a.field("above_energy_sums_J", s.above_energy_sums_J);
}

}  // namespace millsim::analysis
