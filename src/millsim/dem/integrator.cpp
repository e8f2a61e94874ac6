// DemSystem's step: velocity Verlet (half kick, drift, force evaluation, half kick), the force
// evaluation with its fixed-order gather and block totals, the split of the blocks over the
// threads by cost, and the booking of the contacts' dissipation with the full-step velocities.
// The force evaluation, the gather with the per-ball screen and the booking run on one thread team
// (three phases).
#include "millsim/dem/system.hpp"

#include <algorithm>
#include <cmath>

#include "millsim/core/parallel.hpp"
#include "millsim/dem/block_totals.hpp"
#include "millsim/dem/load_balance.hpp"

namespace millsim::dem {

std::pair<std::size_t, std::size_t> DemSystem::block_balls(std::size_t block) const {
  const std::size_t first = block * kBlockBalls;
  return {first, std::min(balls_.size(), first + kBlockBalls)};
}

void DemSystem::split_threads() {
  // From the last evaluation's contacts and wall scans (a ball new to this rank has none yet).
  const std::size_t n = balls_.size();
  const std::size_t blocks = (n + kBlockBalls - 1) / kBlockBalls;
  block_cost_.assign(blocks, 0.0F);
  for (std::size_t b = 0; b < n; ++b) {
    const auto list =
        static_cast<float>(start_[b + 1] - start_[b] + reverse_start_[b + 1] - reverse_start_[b]);
    block_cost_[b / kBlockBalls] +=
        kCostBall + list + kCostContact * static_cast<float>(pair_active_count_[b].active) +
        wall_cost_[b];
  }
  thread_split_ = balanced_split(block_cost_, thread_count());
  split_rebuild_ = rebuilds_;
  block_totals_.resize(blocks);
}

void DemSystem::ensure_split(bool renew) {
  // Renewed every kSplitInterval steps and after a rebuild; made whenever it does not fit.
  const std::size_t n = balls_.size();
  pair_active_count_.resize(n);
  wall_cost_.resize(n, 0.0F);
  const std::size_t blocks = (n + kBlockBalls - 1) / kBlockBalls;
  const bool fits = thread_split_.size() == static_cast<std::size_t>(thread_count()) + 1 &&
                    thread_split_.back() == blocks && block_totals_.size() == blocks;
  if (!fits || (renew && (steps_ % kSplitInterval == 0 || split_rebuild_ != rebuilds_)))
    split_threads();
}

void DemSystem::compute_forces(bool final_kick, bool book) {
  wall_buffer_ ^= 1;
  ensure_split(/*renew=*/true);
  const auto forces = [&](std::size_t block) {
    const auto [first, last] = block_balls(block);
    for (std::size_t b = first; b < last; ++b) {
      overlap_ratio_[b] = 0.0;
      contact_omega2_[b] = 0.0;
      pair_forces(b);
      if (owned_[b]) {
        wall_forces(b);
      } else {  // a ghost: its owner evaluates its walls
        wall_slot_count_[wall_buffer_][b] = 0;
        wall_drive_torque_[b] = wall_power_[b] = wall_elastic_[b] = 0.0;
      }
    }
  };
  // Gather per ball in a fixed order (forward pairs, reverse pairs, walls, gravity), then the
  // block's totals.
  const auto gather = [&](std::size_t block) {
    const auto [first, last] = block_balls(block);
    BlockTotals& totals = block_totals_[block];
    totals.unsound = false;
    for (std::size_t b = first; b < last; ++b) {
      if (!owned_[b]) continue;  // a ghost's state is its owner's to integrate and check
      gather_ball(b, final_kick);
      totals.unsound = totals.unsound || !ball_is_sound(b);  // check_state's screen
    }
    sum_block(block);
  };
  const auto dissipation = [&](std::size_t block) {
    const auto [first, last] = block_balls(block);
    for (std::size_t b = first; b < last; ++b) book_ball_dissipation(b);
  };
  if (book)
    parallel_for_split_phases(thread_split_, forces, gather, dissipation);
  else
    parallel_for_split_phases(thread_split_, forces, gather);

  // The step's totals: the blocks' in block order, deterministic for any thread count.
  double torque = 0.0, power = 0.0;
  std::size_t wall_contacts = 0, pair_contacts = 0;
  bool unsound = false;
  for (auto& load : wall_loads_) load = WallLoad{};
  pair_impacts_J_.clear();
  wall_impacts_J_.clear();
  wall_wear_.clear();
  for (const BlockTotals& totals : block_totals_) {
    torque += totals.drive_torque_Nm;
    power += totals.drive_power_W;
    wall_contacts += totals.wall_contacts;
    pair_contacts += totals.pair_contacts;
    unsound = unsound || totals.unsound;
    for (std::size_t s = 0; s < wall_loads_.size(); ++s) {
      wall_loads_[s].torque_z_Nm += totals.wall_loads[s].torque_z_Nm;
      wall_loads_[s].force_N += totals.wall_loads[s].force_N;
    }
    pair_impacts_J_.insert(pair_impacts_J_.end(), totals.pair_impacts_J.begin(),
                           totals.pair_impacts_J.end());
    wall_impacts_J_.insert(wall_impacts_J_.end(), totals.wall_impacts_J.begin(),
                           totals.wall_impacts_J.end());
    wall_wear_.insert(wall_wear_.end(), totals.wall_wear.begin(), totals.wall_wear.end());
  }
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
    for (std::size_t s = 0; s < wall_loads_.size(); ++s) {
      wall_loads_[s].torque_z_Nm = sums[4 + 4 * s];
      wall_loads_[s].force_N = Vec3(sums[5 + 4 * s], sums[6 + 4 * s], sums[7 + 4 * s]);
    }
  }
  drive_torque_Nm_ = torque;
  drive_work_J_ += power * settings_.dt_s * (steps_ > 0 ? 1.0 : 0.0);
  pair_contacts_ = pair_contacts;
  wall_contacts_ = wall_contacts;
  if (unsound) check_state();  // a ball failed the screen: the diagnosis names the failure
}

void DemSystem::gather_ball(std::size_t b, bool final_kick) {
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
  if (wall_slot_count_[wall_buffer_][b] > 0) {  // the wall results are the ball's (wall_forces)
    f += wall_force_[b];
    t += wall_torque_[b];
  }
  balls_.force_N[b] = f + external_force_N_[b] + balls_.mass_kg[b] * settings_.gravity_m_s2;
  balls_.torque_Nm[b] = t + external_torque_Nm_[b];
  if (final_kick) {  // second half kick of velocity Verlet, fused into the same loop
    const double half_dt = 0.5 * settings_.dt_s;
    balls_.velocity_m_s[b] += half_dt / balls_.mass_kg[b] * balls_.force_N[b];
    balls_.omega_rad_s[b] += half_dt / balls_.inertia_kg_m2[b] * balls_.torque_Nm[b];
  }
}

// The screen after each gather (inlined there); check_state (diagnostics.cpp) names a failure.
bool DemSystem::ball_is_sound(std::size_t b) const {
  const Vec3& x = balls_.position_m[b];
  // A NaN or infinity in any component makes the sum non-finite: one test instead of fifteen (a
  // finite sum that overflows only sends the ball to check_state, which then finds nothing).
  const Vec3 sum =
      x + balls_.velocity_m_s[b] + balls_.omega_rad_s[b] + balls_.force_N[b] + balls_.torque_Nm[b];
  if (!std::isfinite(sum.x() + sum.y() + sum.z())) return false;
  if (settings_.containment_radius_m > 0.0) {
    const double r = balls_.radius_m[b];
    const double reach = settings_.containment_radius_m + r;  // squared: no hypot per ball-step
    if (x.x() * x.x() + x.y() * x.y() > reach * reach ||
        x.z() < settings_.containment_z_min_m - r || x.z() > settings_.containment_z_max_m + r)
      return false;
  }
  const double limit = settings_.stability_fraction * 2.0;
  return settings_.dt_s * settings_.dt_s * contact_omega2_[b] <= limit * limit &&
         overlap_ratio_[b] <= settings_.max_overlap_fraction;
}

void DemSystem::sum_block(std::size_t block) {
  // In ball order, as one serial pass over all balls would, but per block.
  const auto [first, last] = block_balls(block);
  BlockTotals& totals = block_totals_[block];
  const std::size_t n_surf = walls_.size();
  totals.drive_torque_Nm = totals.drive_power_W = 0.0;
  totals.wall_contacts = totals.pair_contacts = 0;
  totals.wall_loads.assign(n_surf, WallLoad{});
  totals.pair_impacts_J.clear();
  totals.wall_impacts_J.clear();
  totals.wall_wear.clear();
  const bool wear = settings_.wear.on();
  const auto& slots = wall_slots_[wall_buffer_];
  const auto& slot_count = wall_slot_count_[wall_buffer_];
  for (std::size_t b = first; b < last; ++b) {
    totals.wall_contacts += slot_count[b];
    for (int c = 0; c < slot_count[b]; ++c)
      if (slots[b][c].impact_J > 0.0) totals.wall_impacts_J.push_back(slots[b][c].impact_J);
    if (wear)
      for (int c = 0; c < slot_count[b]; ++c) {
        const WallSlot& s = slots[b][c];
        if (s.wear_m3 != 0.0)
          totals.wall_wear.push_back({s.surface, s.triangle, s.point_body, s.wear_m3});
      }
    if (slot_count[b] > 0) {  // a ball without wall contacts has no wall results
      totals.drive_torque_Nm += wall_drive_torque_[b];
      totals.drive_power_W += wall_power_[b];
      for (std::size_t s = 0; s < n_surf; ++s) {
        totals.wall_loads[s].torque_z_Nm += wall_surface_torque_[b * n_surf + s];
        totals.wall_loads[s].force_N += wall_surface_force_[b * n_surf + s];
      }
    }
    // Pairs are booked by ball i (the lower global number): a pair across a cut counts once.
    // pair_forces counted each ball's active pairs and flagged a new impact among them.
    if (!owned_[b]) continue;
    totals.pair_contacts += pair_active_count_[b].active;
    if (!pair_active_count_[b].impact) continue;
    for (Index k = start_[b]; k < start_[b + 1]; ++k)
      if (pair_impact_J_[k] > 0.0) totals.pair_impacts_J.push_back(pair_impact_J_[k]);
  }
}

void DemSystem::step(double wall_angle_rad, double wall_omega_rad_s) {
  begin_step(wall_angle_rad, wall_omega_rad_s);
  end_step();
}

void DemSystem::begin_step(double wall_angle_rad, double wall_omega_rad_s) {
  const double dt = settings_.dt_s;
  const double half = 0.5 * dt;
  const double period = settings_.period_z_m;
  // Velocity Verlet: first half kick and drift, with each block's largest move since the list
  // was built.
  ensure_split(/*renew=*/false);
  parallel_for_split(thread_split_, [&](std::size_t block) {
    const auto [first, last] = block_balls(block);
    double max_disp2 = 0.0;
    bool finite = true;
    for (std::size_t b = first; b < last; ++b) {
      if (!owned_[b]) continue;  // ghosts move with their owners (update_ghosts)
      balls_.velocity_m_s[b] += half / balls_.mass_kg[b] * balls_.force_N[b];
      balls_.omega_rad_s[b] += half / balls_.inertia_kg_m2[b] * balls_.torque_Nm[b];
      balls_.position_m[b] += dt * balls_.velocity_m_s[b];
      if (period > 0.0) {  // back into [0, period) across the seam
        double& z = balls_.position_m[b].z();
        z -= period * std::floor(z / period);
      }
      const double d2 = separation(balls_.position_m[b], position_at_build_[b]).squaredNorm();
      if (!(d2 <= max_disp2)) max_disp2 = d2;
      finite = finite && std::isfinite(d2);
    }
    block_totals_[block].max_displacement2_m2 = max_disp2;
    block_totals_[block].finite = finite;
  });
  ++steps_;
  set_wall_motion(wall_angle_rad, wall_omega_rad_s);

  double max_disp2 = 0.0;
  bool finite = true;
  for (const BlockTotals& totals : block_totals_) {
    if (!(totals.max_displacement2_m2 <= max_disp2)) max_disp2 = totals.max_displacement2_m2;
    finite = finite && totals.finite;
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
  if (!comm_) {
    compute_forces(/*final_kick=*/true, /*book=*/true);
    return;
  }
  // The dissipation of a pair across a cut needs its ghost partner's full-step velocity.
  compute_forces(/*final_kick=*/true, /*book=*/false);
  update_ghosts(/*positions=*/false);
  for_each_ball([&](std::size_t b) { book_ball_dissipation(b); });
}

void DemSystem::book_ball_dissipation(std::size_t i) {
  // With the full-step velocities now known (see contact_dissipation). Pair energies go to ball
  // i's ledger; only i writes it.
  if (!owned_[i]) return;  // pairs of a ghost i are booked by its owner
  const double dt = settings_.dt_s;
  const Vec3 omega_wall = wall_omega_rad_s_ * Vec3::UnitZ();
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
}

}  // namespace millsim::dem
