// DemSystem's step: velocity Verlet (half kick, drift, force evaluation, half kick), the force
// evaluation with its fixed-order gather and reductions, the thread split by cost, and the booking
// of the contacts' dissipation with the full-step velocities.
#include "millsim/dem/system.hpp"

#include <algorithm>
#include <cmath>

#include "millsim/core/parallel.hpp"
#include "millsim/dem/load_balance.hpp"

namespace millsim::dem {

void DemSystem::split_threads() {
  // From the last evaluation's contacts and wall scans (a ball new to this rank has none yet).
  const std::size_t n = balls_.size();
  ball_cost_.resize(n);
  for (std::size_t b = 0; b < n; ++b) {
    const auto list =
        static_cast<float>(start_[b + 1] - start_[b] + reverse_start_[b + 1] - reverse_start_[b]);
    ball_cost_[b] = kCostBall + list +
                    kCostContact * static_cast<float>(pair_active_count_[b].active) + wall_cost_[b];
  }
  thread_split_ = balanced_split(ball_cost_, thread_count());
  split_rebuild_ = rebuilds_;
}

void DemSystem::compute_forces(bool final_kick) {
  const std::size_t n = balls_.size();
  wall_buffer_ ^= 1;
  pair_active_count_.resize(n);
  wall_cost_.resize(n, 0.0F);
  if (thread_split_.size() != static_cast<std::size_t>(thread_count()) + 1 ||
      thread_split_.back() != n || steps_ % kSplitInterval == 0 || split_rebuild_ != rebuilds_)
    split_threads();
  parallel_for_split(thread_split_, [&](std::size_t b) {
    overlap_ratio_[b] = 0.0;
    contact_omega2_[b] = 0.0;
    pair_forces(b);
    if (owned_[b]) {
      wall_forces(b);
    } else {  // a ghost: its owner evaluates its walls
      wall_slot_count_[wall_buffer_][b] = 0;
      wall_drive_torque_[b] = wall_power_[b] = wall_elastic_[b] = 0.0;
    }
  });

  // Gather per ball in a fixed order: forward pairs, reverse pairs, walls, gravity.
  unsound_.resize(n);
  const Vec3 g = settings_.gravity_m_s2;
  const double half_dt = 0.5 * settings_.dt_s;
  parallel_for_split(thread_split_, [&](std::size_t b) {
    if (!owned_[b]) {
      unsound_[b] = 0;  // a ghost's state is its owner's to integrate and check
      return;
    }
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (Index k = start_[b]; k < start_[b + 1]; ++k) {
      f += pair_force_[k];
      t += pair_torque_i_[k];
    }
    for (Index r = reverse_start_[b]; r < reverse_start_[b + 1]; ++r) {
      const Index k = reverse_pair_[r];
      f -= pair_force_[k];
      t += pair_torque_j_[k];
    }
    balls_.force_N[b] = f + wall_force_[b] + external_force_N_[b] + balls_.mass_kg[b] * g;
    balls_.torque_Nm[b] = t + wall_torque_[b] + external_torque_Nm_[b];
    if (final_kick) {  // second half kick of velocity Verlet, fused into the same loop
      balls_.velocity_m_s[b] += half_dt / balls_.mass_kg[b] * balls_.force_N[b];
      balls_.omega_rad_s[b] += half_dt / balls_.inertia_kg_m2[b] * balls_.torque_Nm[b];
    }
    unsound_[b] = ball_is_sound(b) ? 0 : 1;  // check_state's screen, in the same pass
  });

  // Serial reductions over balls, in ball order: deterministic for any thread count.
  double torque = 0.0, power = 0.0;
  std::size_t wall_contacts = 0;
  for (auto& load : wall_loads_) load = WallLoad{};
  const std::size_t n_surf = walls_.size();
  for (std::size_t b = 0; b < n; ++b) {
    torque += wall_drive_torque_[b];
    power += wall_power_[b];
    wall_contacts += wall_slot_count_[wall_buffer_][b];
    if (wall_slot_count_[wall_buffer_][b] == 0) continue;
    for (std::size_t s = 0; s < n_surf; ++s) {
      wall_loads_[s].torque_z_Nm += wall_surface_torque_[b * n_surf + s];
      wall_loads_[s].force_N += wall_surface_force_[b * n_surf + s];
    }
  }
  // Pairs are booked by ball i (the lower global number): a pair across a cut counts once.
  // pair_forces counted each ball's active pairs and flagged a new impact among them.
  std::size_t pair_contacts = 0;
  pair_impacts_J_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!owned_[i]) continue;
    pair_contacts += pair_active_count_[i].active;
    if (!pair_active_count_[i].impact) continue;
    for (Index k = start_[i]; k < start_[i + 1]; ++k)
      if (pair_impact_J_[k] > 0.0) pair_impacts_J_.push_back(pair_impact_J_[k]);
  }
  wall_impacts_J_.clear();
  for (std::size_t b = 0; b < n; ++b)
    for (int c = 0; c < wall_slot_count_[wall_buffer_][b]; ++c)
      if (wall_slots_[wall_buffer_][b][c].impact_J > 0.0)
        wall_impacts_J_.push_back(wall_slots_[wall_buffer_][b][c].impact_J);
  if (comm_) {
    std::vector<double>& sums = reduce_buffer_;  // kept: no allocation per step
    sums.assign(
        {torque, power, static_cast<double>(wall_contacts), static_cast<double>(pair_contacts)});
    for (const auto& load : wall_loads_) {
      sums.push_back(load.torque_z_Nm);
      for (int a = 0; a < 3; ++a) sums.push_back(load.force_N[a]);
    }
    comm_->sum(sums);
    torque = sums[0];
    power = sums[1];
    wall_contacts = static_cast<std::size_t>(sums[2]);
    pair_contacts = static_cast<std::size_t>(sums[3]);
    for (std::size_t s = 0; s < n_surf; ++s) {
      wall_loads_[s].torque_z_Nm = sums[4 + 4 * s];
      wall_loads_[s].force_N = Vec3(sums[5 + 4 * s], sums[6 + 4 * s], sums[7 + 4 * s]);
    }
  }
  drive_torque_Nm_ = torque;
  drive_work_J_ += power * settings_.dt_s * (steps_ > 0 ? 1.0 : 0.0);
  pair_contacts_ = pair_contacts;
  wall_contacts_ = wall_contacts;
  // A ball that failed the screen: the diagnosis names the failure.
  if (std::find(unsound_.begin(), unsound_.end(), std::uint8_t{1}) != unsound_.end()) check_state();
}

void DemSystem::step(double wall_angle_rad, double wall_omega_rad_s) {
  begin_step(wall_angle_rad, wall_omega_rad_s);
  end_step();
}

void DemSystem::begin_step(double wall_angle_rad, double wall_omega_rad_s) {
  const double dt = settings_.dt_s;
  const double half = 0.5 * dt;
  const std::size_t n = balls_.size();
  // Velocity Verlet: first half kick and drift.
  parallel_for(n, [&](std::size_t b) {
    if (!owned_[b]) return;  // ghosts move with their owners (update_ghosts)
    balls_.velocity_m_s[b] += half / balls_.mass_kg[b] * balls_.force_N[b];
    balls_.omega_rad_s[b] += half / balls_.inertia_kg_m2[b] * balls_.torque_Nm[b];
    balls_.position_m[b] += dt * balls_.velocity_m_s[b];
  });
  ++steps_;
  set_wall_motion(wall_angle_rad, wall_omega_rad_s);

  double max_disp2 = 0.0;
  bool finite = true;
  for (std::size_t b = 0; b < n; ++b) {
    if (!owned_[b]) continue;
    const double d2 = (balls_.position_m[b] - position_at_build_[b]).squaredNorm();
    if (!(d2 <= max_disp2)) max_disp2 = d2;
    finite = finite && std::isfinite(d2);
  }
  if (!finite) check_state();  // names the ball and the value before the grid sees it
  if (comm_) max_disp2 = comm_->max(max_disp2);  // every rank rebuilds at the same step
  const double half_skin = 0.5 * settings_.skin_m;
  if (!(max_disp2 < half_skin * half_skin)) {
    if (comm_)
      redistribute();
    else
      rebuild_neighbours();
  } else if (comm_) {
    update_ghosts(/*positions=*/true);
  }
}

void DemSystem::end_step() {
  compute_forces(/*final_kick=*/true);
  // The dissipation of a pair across a cut needs its ghost partner's full-step velocity.
  if (comm_) update_ghosts(/*positions=*/false);
  book_dissipation();
}

void DemSystem::book_dissipation() {
  // With the full-step velocities now known (see contact_dissipation). Pair energies go to ball
  // i's ledger; only i writes it.
  const double dt = settings_.dt_s;
  const Vec3 omega_wall = wall_omega_rad_s_ * Vec3::UnitZ();
  parallel_for_split(thread_split_, [&](std::size_t i) {
    if (!owned_[i]) return;  // pairs of a ghost i are booked by its owner
    double dn = 0.0, dtan = 0.0, dr = 0.0;
    const Vec3& vi = balls_.velocity_m_s[i];
    const Vec3& wi = balls_.omega_rad_s[i];
    for (Index k = start_[i]; k < start_[i + 1]; ++k) {
      if (!pair_active_[k]) continue;
      const Index j = partner_[k];
      const ContactWork& w = pair_work_[k];
      const Vec3 v_rel = vi + wi.cross(-pair_arm_[k][0] * w.normal) - balls_.velocity_m_s[j] -
                         balls_.omega_rad_s[j].cross(pair_arm_[k][1] * w.normal);
      const ContactDissipation d = contact_dissipation(w, v_rel, wi - balls_.omega_rad_s[j], dt);
      dn += d.normal_J;
      dtan += d.tangential_J;
      dr += d.rolling_J;
    }
    for (int c = 0; c < wall_slot_count_[wall_buffer_][i]; ++c) {
      const WallSlot& slot = wall_slots_[wall_buffer_][i][c];
      const Vec3 v_rel =
          vi + wi.cross(slot.point_lab - balls_.position_m[i]) - omega_wall.cross(slot.point_lab);
      const ContactDissipation d = contact_dissipation(slot.work, v_rel, wi - omega_wall, dt);
      dn += d.normal_J;
      dtan += d.tangential_J;
      dr += d.rolling_J;
    }
    dissipated_normal_[i] += dn;
    dissipated_tangential_[i] += dtan;
    dissipated_rolling_[i] += dr;
  });
}

}  // namespace millsim::dem
