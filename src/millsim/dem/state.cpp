// DemSystem's checkpoint: its complete state as plain values, and the restoration of that state
// (checked against the scenario) into a system built the same way.
#include "millsim/dem/system.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <numeric>

#include "millsim/core/error.hpp"

namespace millsim::dem {

DemState DemSystem::state() const {
  DemState s;
  s.balls = balls_;
  s.wall_angle_rad = wall_angle_rad_;
  s.wall_omega_rad_s = wall_omega_rad_s_;
  s.steps = steps_;
  s.rebuilds = rebuilds_;
  s.drive_torque_Nm = drive_torque_Nm_;
  s.drive_work_J = drive_work_J_;
  s.pair_contacts = pair_contacts_;
  s.wall_contacts = wall_contacts_;
  s.start = start_;
  s.partner = partner_;
  s.pair_history = pair_history_;
  s.position_at_build = position_at_build_;
  s.pair_force = pair_force_;
  s.pair_torque_i = pair_torque_i_;
  s.pair_torque_j = pair_torque_j_;
  s.pair_elastic = pair_elastic_;
  s.pair_active = pair_active_;
  s.pair_work = pair_work_;
  s.pair_arm = pair_arm_;
  const std::size_t n = balls_.size();
  s.wall_slots.reserve(n * kMaxWallContacts);
  for (std::size_t b = 0; b < n; ++b)
    for (const WallSlot& slot : wall_slots_[wall_buffer_][b]) s.wall_slots.push_back(slot);
  s.wall_slot_count = wall_slot_count_[wall_buffer_];
  s.wall_force = wall_force_;
  s.wall_torque = wall_torque_;
  s.wall_drive_torque = wall_drive_torque_;
  s.wall_power = wall_power_;
  s.wall_elastic = wall_elastic_;
  s.wall_surface_torque = wall_surface_torque_;
  s.wall_surface_force = wall_surface_force_;
  // A ball without wall contacts keeps stale wall results (wall_forces): saved as zeros.
  const std::size_t n_surf = walls_.size();
  for (std::size_t b = 0; b < n; ++b) {
    if (s.wall_slot_count[b] > 0) continue;
    s.wall_force[b].setZero();
    s.wall_torque[b].setZero();
    s.wall_drive_torque[b] = s.wall_power[b] = s.wall_elastic[b] = 0.0;
    for (std::size_t w = 0; w < n_surf; ++w) {
      s.wall_surface_torque[b * n_surf + w] = 0.0;
      s.wall_surface_force[b * n_surf + w].setZero();
    }
  }
  s.wall_loads = wall_loads_;
  s.dissipated_normal = dissipated_normal_;
  s.dissipated_tangential = dissipated_tangential_;
  s.dissipated_rolling = dissipated_rolling_;
  s.overlap_ratio = overlap_ratio_;
  if (comm_) {
    s.ranks = comm_->size();
    s.slab_cuts_m = slabs_.cuts_m();
    s.gid = gid_;
    s.owned = owned_;
    s.ghost_send = ghost_send_;
    s.ghost_recv = ghost_recv_;
    s.list_gid = list_gid_;
    s.global_balls = global_balls_;
  } else if (!by_number_.empty()) {
    s.gid = gid_;  // one rank in spatial order: which ball each entry is
  }
  return s;
}

void DemSystem::restore(DemState s) {
  const std::size_t n_surf = walls_.size();
  auto mismatch = [](const std::string& what) {
    throw Error("the checkpoint does not belong to this scenario: " + what);
  };
  const int ranks = comm_ ? comm_->size() : 1;
  if (s.ranks != ranks)
    mismatch(
        fmt::format("it was written by a run over {} ranks, this one has {} (resume on the "
                    "same number of ranks)",
                    s.ranks, ranks));
  // One rank holds every ball; over ranks a rank holds its own and its ghosts, by global number.
  const std::size_t n = comm_ ? s.balls.size() : balls_.size();
  if (comm_) {
    if (s.slab_cuts_m != slabs_.cuts_m()) mismatch("its slabs are cut elsewhere");
    if (s.gid.size() != n || s.owned.size() != n || s.balls.radius_m.size() != n ||
        s.balls.mass_kg.size() != n || s.ghost_send.size() != static_cast<std::size_t>(ranks) ||
        s.ghost_recv.size() != static_cast<std::size_t>(ranks) ||
        s.global_balls != charge_radius_m_.size())
      mismatch("its rank state does not match its balls or the charge");
    for (std::size_t b = 0; b < n; ++b) {
      if (s.gid[b] < 0 || static_cast<std::size_t>(s.gid[b]) >= charge_radius_m_.size() ||
          (b > 0 && s.gid[b] <= s.gid[b - 1]))
        mismatch("its global ball numbers are out of range or order");
      const auto g = static_cast<std::size_t>(s.gid[b]);
      if (s.balls.radius_m[b] != charge_radius_m_[g] || s.balls.mass_kg[b] != charge_mass_kg_[g])
        mismatch(fmt::format("ball {} has another radius or mass", g));
    }
    for (const auto* lists : {&s.ghost_send, &s.ghost_recv})
      for (const auto& list : *lists)
        for (Index b : list)
          if (b < 0 || static_cast<std::size_t>(b) >= n) mismatch("a ghost list names no ball");
  } else {
    if (s.balls.size() != n)
      mismatch(fmt::format("it holds {} balls, the scenario builds {}", s.balls.size(), n));
    // Balls in spatial order carry their global numbers: each number once.
    if (!s.gid.empty()) {
      std::vector<std::uint8_t> seen(n, 0);
      if (s.gid.size() != n) mismatch("its ball numbers do not match its balls");
      for (Index g : s.gid) {
        if (g < 0 || static_cast<std::size_t>(g) >= n || seen[static_cast<std::size_t>(g)])
          mismatch("its global ball numbers are out of range or repeated");
        seen[static_cast<std::size_t>(g)] = 1;
      }
    }
    for (std::size_t b = 0; b < n; ++b) {
      const Index g = s.gid.empty() ? static_cast<Index>(b) : s.gid[b];
      const std::size_t here = by_number(static_cast<std::size_t>(g));
      if (s.balls.radius_m[b] != balls_.radius_m[here] ||
          s.balls.mass_kg[b] != balls_.mass_kg[here])
        mismatch(fmt::format("ball {} has another radius or mass", g));
    }
  }
  const std::size_t pairs = s.partner.size();
  const bool sizes_ok =
      s.balls.velocity_m_s.size() == n && s.balls.omega_rad_s.size() == n &&
      s.balls.force_N.size() == n && s.balls.torque_Nm.size() == n &&
      s.balls.inertia_kg_m2.size() == n && s.start.size() == n + 1 &&
      static_cast<std::size_t>(s.start.back()) == pairs && s.pair_history.size() == pairs &&
      s.position_at_build.size() == n && s.pair_force.size() == pairs &&
      s.pair_torque_i.size() == pairs && s.pair_torque_j.size() == pairs &&
      s.pair_elastic.size() == pairs && s.pair_active.size() == pairs &&
      s.pair_work.size() == pairs && s.pair_arm.size() == pairs &&
      s.wall_slots.size() == n * kMaxWallContacts && s.wall_slot_count.size() == n &&
      s.wall_force.size() == n && s.wall_torque.size() == n && s.wall_drive_torque.size() == n &&
      s.wall_power.size() == n && s.wall_elastic.size() == n &&
      s.wall_surface_torque.size() == n * n_surf && s.wall_surface_force.size() == n * n_surf &&
      s.wall_loads.size() == n_surf && s.dissipated_normal.size() == n &&
      s.dissipated_tangential.size() == n && s.dissipated_rolling.size() == n &&
      s.overlap_ratio.size() == n;
  if (!sizes_ok) mismatch("its arrays do not match the ball, pair and wall counts");
  for (std::size_t i = 0; i < n; ++i) {
    if (s.start[i] > s.start[i + 1]) mismatch("its neighbour list is not ordered");
    // A pair is listed under its ball of the lower global number.
    const auto number = [&](Index b) { return s.gid.empty() ? b : s.gid[b]; };
    for (Index k = s.start[i]; k < s.start[i + 1]; ++k)
      if (s.partner[k] < 0 || static_cast<std::size_t>(s.partner[k]) >= n ||
          number(s.partner[k]) <= number(static_cast<Index>(i)))
        mismatch("its neighbour list names a ball that does not exist");
    if (s.wall_slot_count[i] > kMaxWallContacts) mismatch("a ball has too many wall contacts");
    for (int c = 0; c < s.wall_slot_count[i]; ++c) {
      const Index surf = s.wall_slots[i * kMaxWallContacts + c].surface;
      if (surf < 0 || static_cast<std::size_t>(surf) >= n_surf)
        mismatch("a wall contact names a surface that does not exist");
    }
  }

  if (comm_) {
    gid_ = std::move(s.gid);
    owned_ = std::move(s.owned);
    owned_count_ = static_cast<std::size_t>(std::count(owned_.begin(), owned_.end(), 1));
    global_balls_ = static_cast<std::size_t>(s.global_balls);
    ghost_send_ = std::move(s.ghost_send);
    ghost_recv_ = std::move(s.ghost_recv);
    list_gid_ = std::move(s.list_gid);
    arrived_history_.clear();
    resize_per_ball(n);
    for (int buf = 0; buf < 2; ++buf) {
      wall_slots_[buf].resize(n);
      wall_slot_count_[buf].assign(n, 0);
    }
  } else {
    // One rank: the storage order of the checkpoint (global order when it has no numbers).
    if (s.gid.empty()) {
      std::iota(gid_.begin(), gid_.end(), Index{0});
      by_number_.clear();
    } else {
      gid_ = std::move(s.gid);
      index_by_number();
    }
    list_gid_ = gid_;  // the list was built in this order (a sort comes just before a build)
    for (int buf = 0; buf < 2; ++buf) wall_slot_count_[buf].assign(n, 0);
  }
  balls_ = std::move(s.balls);
  set_wall_motion(s.wall_angle_rad, s.wall_omega_rad_s);
  steps_ = s.steps;
  rebuilds_ = s.rebuilds;
  drive_torque_Nm_ = s.drive_torque_Nm;
  drive_work_J_ = s.drive_work_J;
  pair_contacts_ = s.pair_contacts;
  wall_contacts_ = s.wall_contacts;
  start_ = std::move(s.start);
  partner_ = std::move(s.partner);
  pair_history_ = std::move(s.pair_history);
  position_at_build_ = std::move(s.position_at_build);
  pair_force_ = std::move(s.pair_force);
  pair_torque_i_ = std::move(s.pair_torque_i);
  pair_torque_j_ = std::move(s.pair_torque_j);
  pair_elastic_ = std::move(s.pair_elastic);
  pair_active_ = std::move(s.pair_active);
  pair_work_ = std::move(s.pair_work);
  pair_arm_ = std::move(s.pair_arm);
  pair_impact_J_.assign(partner_.size(), 0.0);
  build_reverse_index();
  // The wall contacts go into the current buffer; the next evaluation reads them as last step's.
  for (std::size_t b = 0; b < n; ++b)
    for (int c = 0; c < kMaxWallContacts; ++c)
      wall_slots_[wall_buffer_][b][c] = s.wall_slots[b * kMaxWallContacts + c];
  wall_slot_count_[wall_buffer_] = std::move(s.wall_slot_count);
  wall_force_ = std::move(s.wall_force);
  wall_torque_ = std::move(s.wall_torque);
  wall_drive_torque_ = std::move(s.wall_drive_torque);
  wall_power_ = std::move(s.wall_power);
  wall_elastic_ = std::move(s.wall_elastic);
  wall_surface_torque_ = std::move(s.wall_surface_torque);
  wall_surface_force_ = std::move(s.wall_surface_force);
  wall_loads_ = std::move(s.wall_loads);
  dissipated_normal_ = std::move(s.dissipated_normal);
  dissipated_tangential_ = std::move(s.dissipated_tangential);
  dissipated_rolling_ = std::move(s.dissipated_rolling);
  overlap_ratio_ = std::move(s.overlap_ratio);
}

}  // namespace millsim::dem
