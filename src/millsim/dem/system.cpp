#include "millsim/dem/system.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/dem/wall_contact.hpp"

namespace millsim::dem {

namespace {

constexpr double kSkinFractionOfRadius = 0.1;
// Relative cost of a ball in the force, gather and dissipation loops, in units of one neighbour-
// list entry scanned (about 9 ns on the 2-core test machine, from a profile of the dry mill): the
// ball itself, each active contact (law, dissipation), each wall triangle scanned and each that
// passes the plane test (closest point). A pair is evaluated by its lower-numbered ball, so with
// an even split by index the first thread holds most of the contacts; the split follows the cost.
constexpr float kCostBall = 10.0F, kCostContact = 14.0F, kCostScanned = 1.0F, kCostTested = 2.0F;
// Steps between new splits (and at every neighbour rebuild).
constexpr long long kSplitInterval = 64;

// Normal impact energy ½ m* v_n² of a contact that has just begun (0 if it is not closing).
double impact_energy_J(const ContactKinematics& kin) {
  const double vn = kin.velocity_rel_m_s.dot(kin.normal);
  return vn < 0.0 ? 0.5 * kin.m_eff_kg * vn * vn : 0.0;
}

}  // namespace

DemSystem::DemSystem(Balls balls, PairLaw ball_ball, PairLaw ball_wall,
                     std::vector<geometry::TriangleMesh> walls_body_frame, DemSettings settings)
    : balls_(std::move(balls)),
      ball_ball_(ball_ball),
      ball_wall_(ball_wall),
      walls_(std::move(walls_body_frame)),
      settings_(settings),
      grid_(settings.domain_lower_m, settings.domain_upper_m, 1.0) {
  const std::size_t n = balls_.size();
  for (double r : balls_.radius_m) max_radius_m_ = std::max(max_radius_m_, r);
  if (n > 0 && !(max_radius_m_ > 0.0)) throw Error("DEM: ball radii must be positive");
  if (settings_.skin_m <= 0.0) settings_.skin_m = kSkinFractionOfRadius * max_radius_m_;
  const double cell = std::max(2.0 * max_radius_m_ + settings_.skin_m, 1e-9);
  grid_ = spatial::CellGrid(settings_.domain_lower_m, settings_.domain_upper_m, cell);

  std::vector<const geometry::TriangleMesh*> meshes;
  for (const auto& w : walls_) {
    meshes.push_back(&w);
    wall_names_.push_back(w.name);
  }
  // Wall cells of one radius: a ball looks at the triangles within reach of its own cell only.
  if (!walls_.empty())
    wall_grid_ = spatial::TriangleGrid(meshes, max_radius_m_, std::max(max_radius_m_, 1e-9));
  wall_loads_.assign(walls_.size(), WallLoad{});

  for (int buf = 0; buf < 2; ++buf) {
    wall_slots_[buf].resize(n);
    wall_slot_count_[buf].assign(n, 0);
  }
  dissipated_normal_.assign(n, 0.0);
  dissipated_tangential_.assign(n, 0.0);
  dissipated_rolling_.assign(n, 0.0);
  resize_per_ball(n);
  gid_.resize(n);
  std::iota(gid_.begin(), gid_.end(), Index{0});
  owned_.assign(n, 1);
  owned_count_ = global_balls_ = n;
  ball_ball_weights_ = stability_weights(ball_ball_);
  ball_wall_weights_ = stability_weights(ball_wall_);
}

void DemSystem::resize_per_ball(std::size_t n) {
  // The results of one evaluation, recomputed by the next: sized, not carried.
  wall_force_.assign(n, Vec3::Zero());
  wall_torque_.assign(n, Vec3::Zero());
  wall_drive_torque_.assign(n, 0.0);
  wall_power_.assign(n, 0.0);
  wall_elastic_.assign(n, 0.0);
  wall_surface_torque_.assign(n * walls_.size(), 0.0);
  wall_surface_force_.assign(n * walls_.size(), Vec3::Zero());
  overlap_ratio_.assign(n, 0.0);
  contact_omega2_.assign(n, 0.0);
  external_force_N_.assign(n, Vec3::Zero());
  external_torque_Nm_.assign(n, Vec3::Zero());
}

void DemSystem::set_wall_motion(double angle_rad, double omega_rad_s) {
  wall_angle_rad_ = angle_rad;
  wall_omega_rad_s_ = omega_rad_s;
  wall_rotation_ = rotation_z(angle_rad);
}

void DemSystem::initialise() {
  rebuild_neighbours();
  compute_forces(/*final_kick=*/false);
  // The ledgers count from the initial state: what this first evaluation booked is not a step.
  std::fill(dissipated_normal_.begin(), dissipated_normal_.end(), 0.0);
  std::fill(dissipated_tangential_.begin(), dissipated_tangential_.end(), 0.0);
  std::fill(dissipated_rolling_.begin(), dissipated_rolling_.end(), 0.0);
}

void DemSystem::rebuild_neighbours() {
  const std::size_t n = balls_.size();
  const Index outside = grid_.build(balls_.position_m);
  if (outside >= 0) {
    const Vec3& p = balls_.position_m[outside];
    throw InstabilityError(fmt::format(
        "ball {} left the simulation domain at step {} (position {:.4g}, {:.4g}, {:.4g} m): it "
        "escaped through a wall or its motion became unstable; reduce the time step "
        "(contact.dt_fraction) or check the wall geometry",
        gid_[outside], steps_, p[0], p[1], p[2]));
  }
  const double skin = settings_.skin_m;
  std::vector<Index> count(n + 1, 0);
  // Pass 1 counts partners j > i within reach, pass 2 stores them sorted.
  auto visit = [&](std::size_t i, auto&& on_partner) {
    const Vec3& xi = balls_.position_m[i];
    const double ri = balls_.radius_m[i];
    const bool ghost_i = owned_[i] == 0;
    grid_.for_each_near(grid_.cell_of(xi), [&](Index j) {
      if (static_cast<std::size_t>(j) <= i) return;
      if (ghost_i && owned_[j] == 0) return;  // two ghosts: their owners evaluate the pair
      const double reach = ri + balls_.radius_m[j] + skin;
      if ((balls_.position_m[j] - xi).squaredNorm() < reach * reach) on_partner(j);
    });
  };
  parallel_for(n, [&](std::size_t i) {
    Index c = 0;
    visit(i, [&](Index) { ++c; });
    count[i + 1] = c;
  });
  for (std::size_t i = 0; i < n; ++i) count[i + 1] += count[i];
  std::vector<Index> partner(static_cast<std::size_t>(count[n]));
  std::vector<ContactHistory> history(partner.size());
  std::vector<std::uint8_t> active(partner.size(), 0);
  parallel_for(n, [&](std::size_t i) {
    Index k = count[i];
    visit(i, [&](Index j) { partner[k++] = j; });
    std::sort(partner.begin() + count[i], partner.begin() + count[i + 1]);
    // Carry contact history over from the old list, matched by global number (both partner lists
    // are sorted, and the balls held here are in increasing global number). On one rank the
    // numbers are the indices and the ball is where it was.
    if (!start_.empty()) {
      const Index g = gid_[i];
      Index oi = static_cast<Index>(i);
      if (comm_) {
        const auto at = std::lower_bound(list_gid_.begin(), list_gid_.end(), g);
        oi = at != list_gid_.end() && *at == g ? static_cast<Index>(at - list_gid_.begin()) : -1;
      }
      Index old = oi >= 0 ? start_[oi] : 0;
      const Index old_end = oi >= 0 ? start_[oi + 1] : 0;
      const auto old_gid = [&](Index p) { return comm_ ? list_gid_[p] : p; };
      for (Index m = count[i]; m < count[i + 1]; ++m) {
        const Index gj = gid_[partner[m]];
        while (old < old_end && old_gid(partner_[old]) < gj) ++old;
        if (old < old_end && old_gid(partner_[old]) == gj) {
          history[m] = pair_history_[old];
          active[m] = pair_active_[old];  // a contact in progress is not a new impact
        } else if (!arrived_history_.empty()) {
          const auto it = arrived_history_.find(pair_key(g, gj));
          if (it != arrived_history_.end()) {
            history[m] = it->second.first;
            active[m] = it->second.second;
          }
        }
      }
    }
  });
  arrived_history_.clear();
  list_gid_ = gid_;
  start_ = std::move(count);
  partner_ = std::move(partner);
  pair_history_ = std::move(history);

  build_reverse_index();

  const std::size_t pairs = partner_.size();
  pair_force_.assign(pairs, Vec3::Zero());
  pair_torque_i_.assign(pairs, Vec3::Zero());
  pair_torque_j_.assign(pairs, Vec3::Zero());
  pair_elastic_.assign(pairs, 0.0);
  pair_active_ = std::move(active);
  pair_impact_J_.assign(pairs, 0.0);
  pair_work_.assign(pairs, ContactWork{});
  pair_arm_.assign(pairs, {0.0, 0.0});
  position_at_build_ = balls_.position_m;
  ++rebuilds_;
}

void DemSystem::build_reverse_index() {
  // For each ball b, the pairs (i, b) with i < b, in increasing i.
  const std::size_t n = balls_.size();
  reverse_start_.assign(n + 1, 0);
  for (Index j : partner_) ++reverse_start_[j + 1];
  for (std::size_t b = 0; b < n; ++b) reverse_start_[b + 1] += reverse_start_[b];
  reverse_pair_.resize(partner_.size());
  std::vector<Index> fill(reverse_start_.begin(), reverse_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    for (Index k = start_[i]; k < start_[i + 1]; ++k) reverse_pair_[fill[partner_[k]]++] = k;
}

void DemSystem::pair_forces(std::size_t i) {
  const double dt = settings_.dt_s;
  PairCount count;
  {
    const Vec3& xi = balls_.position_m[i];
    const double ri = balls_.radius_m[i];
    for (Index k = start_[i]; k < start_[i + 1]; ++k) {
      const Index j = partner_[k];
      const Vec3 d = xi - balls_.position_m[j];
      const double rj = balls_.radius_m[j];
      const double dist2 = d.squaredNorm();
      const double rsum = ri + rj;
      if (dist2 >= rsum * rsum) {
        pair_impact_J_[k] = 0.0;
        if (pair_active_[k]) {
          // The springs' energy is lost with the contact: book it as dissipated (on the rank of
          // ball i, which books the pair).
          if (owned_[i]) {
            dissipated_tangential_[i] += pair_history_[k].tangential_energy_J;
            dissipated_rolling_[i] += pair_history_[k].rolling_energy_J;
          }
          pair_history_[k] = ContactHistory{};
          pair_work_[k] = ContactWork{};
          pair_force_[k].setZero();
          pair_torque_i_[k].setZero();
          pair_torque_j_[k].setZero();
          pair_elastic_[k] = 0.0;
          pair_active_[k] = 0;
          pair_impact_J_[k] = 0.0;
        }
        continue;
      }
      const double dist = std::sqrt(dist2);
      const Vec3 n = d / dist;
      const double overlap = rsum - dist;
      const double ai = ri - 0.5 * overlap, aj = rj - 0.5 * overlap;  // centre to contact point
      const Vec3 vci = balls_.velocity_m_s[i] + balls_.omega_rad_s[i].cross(-ai * n);
      const Vec3 vcj = balls_.velocity_m_s[j] + balls_.omega_rad_s[j].cross(aj * n);
      const double mi = balls_.mass_kg[i], mj = balls_.mass_kg[j];
      const ContactKinematics kin{n,
                                  overlap,
                                  vci - vcj,
                                  balls_.omega_rad_s[i] - balls_.omega_rad_s[j],
                                  ri * rj / rsum,
                                  mi * mj / (mi + mj)};
      pair_impact_J_[k] = pair_active_[k] ? 0.0 : impact_energy_J(kin);
      count.impact = count.impact || pair_impact_J_[k] > 0.0;
      ++count.active;
      const ContactResult r = evaluate_contact(ball_ball_, kin, pair_history_[k], dt);
      pair_force_[k] = r.force_N;
      pair_torque_i_[k] = (-ai * n).cross(r.force_N) + r.rolling_torque_Nm;
      pair_torque_j_[k] = (-aj * n).cross(r.force_N) - r.rolling_torque_Nm;
      pair_elastic_[k] = r.elastic_energy_J;
      pair_active_[k] = 1;
      pair_work_[k] = r.work;
      pair_arm_[k] = {ai, aj};
      overlap_ratio_[i] = std::max(overlap_ratio_[i], overlap / std::min(ri, rj));
      contact_omega2_[i] = std::max(
          contact_omega2_[i], std::max(ball_ball_weights_.normal * r.normal_stiffness_N_m,
                                       ball_ball_weights_.tangential * r.tangential_stiffness_N_m) /
                                  kin.m_eff_kg);
    }
  }
  pair_active_count_[i] = count;
}

void DemSystem::wall_forces(std::size_t b) {
  const std::size_t n_surf = walls_.size();
  wall_force_[b].setZero();
  wall_torque_[b].setZero();
  wall_drive_torque_[b] = 0.0;
  wall_power_[b] = 0.0;
  wall_elastic_[b] = 0.0;
  for (std::size_t s = 0; s < n_surf; ++s) {
    wall_surface_torque_[b * n_surf + s] = 0.0;
    wall_surface_force_[b * n_surf + s].setZero();
  }
  wall_slot_count_[wall_buffer_][b] = 0;
  wall_cost_[b] = 0.0F;
  if (walls_.empty()) return;

  const Mat3& rot = wall_rotation_;
  const Vec3 x_lab = balls_.position_m[b];
  const Vec3 x = rot.transpose() * x_lab;  // ball centre in the wall's body frame
  const double radius = balls_.radius_m[b];
  const auto [first, last] = wall_grid_.candidate_range(x);

  std::array<WallCandidate, kMaxWallCandidates> cand;
  int nc = 0;
  int tested = 0;
  for (std::size_t k = first; k != last; ++k) {
    // Cheap rejection first: a ball farther than its radius from the triangle's plane cannot touch
    // it.
    const Eigen::Vector4d& plane = wall_grid_.plane(k);
    if (std::abs(plane.x() * x.x() + plane.y() * x.y() + plane.z() * x.z() - plane.w()) >= radius)
      continue;
    ++tested;
    const spatial::TriangleRef& ref = wall_grid_.ref(k);
    const auto& mesh = walls_[ref.surface];
    const auto& tri = mesh.triangles[ref.triangle];
    WallCandidate c;
    if (!sphere_triangle_candidate(x, radius, mesh.nodes_m[tri[0]], mesh.nodes_m[tri[1]],
                                   mesh.nodes_m[tri[2]], plane.head<3>(), tri, ref.surface,
                                   ref.triangle, c))
      continue;
    if (nc < kMaxWallCandidates) cand[nc++] = c;
  }
  std::array<bool, kMaxWallCandidates> keep{};
  select_physical_contacts(
      cand.data(), nc, std::cos(settings_.wall_merge_angle_deg * kRadPerDeg),
      [&](Index s, Index t) -> const geometry::Triangle& { return walls_[s].triangles[t]; },
      keep.data());

  // Match the surviving contacts with last step's histories by contact point.
  // Last step's contacts are in the other buffer: read them there, write this step's here.
  const auto& old_slots = wall_slots_[wall_buffer_ ^ 1][b];
  const int old_count = wall_slot_count_[wall_buffer_ ^ 1][b];
  auto& new_slots = wall_slots_[wall_buffer_][b];
  std::array<bool, kMaxWallContacts> used{};
  int new_count = 0;
  const Vec3 omega_wall = wall_omega_rad_s_ * Vec3::UnitZ();
  const double dt = settings_.dt_s;
  for (int i = 0; i < nc && new_count < kMaxWallContacts; ++i) {
    if (!keep[i]) continue;
    const WallCandidate& c = cand[i];
    WallSlot& slot = new_slots[new_count++];
    slot.surface = c.surface;
    slot.point_body = c.point;
    const int best = match_history(
        c.point, radius, old_count, [&](int o) -> const Vec3& { return old_slots[o].point_body; },
        used.data());
    slot.history = best >= 0 ? old_slots[best].history : ContactHistory{};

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
    slot.impact_J = best >= 0 ? 0.0 : impact_energy_J(kin);
    const ContactResult r = evaluate_contact(ball_wall_, kin, slot.history, dt);
    wall_force_[b] += r.force_N;
    wall_torque_[b] += branch.cross(r.force_N) + r.rolling_torque_Nm;
    // Moment about the axis of the force on the ball: what the drive supplies. The rolling
    // moment acts on the wall as well (reaction −M_r, its z part counts towards the drive).
    const double tz = p.cross(r.force_N)[2] + r.rolling_torque_Nm[2];
    wall_drive_torque_[b] += tz;
    wall_power_[b] += r.force_N.dot(v_wall) + r.rolling_torque_Nm.dot(omega_wall);
    wall_surface_torque_[b * walls_.size() + c.surface] -= tz;
    wall_surface_force_[b * walls_.size() + c.surface] -= r.force_N;
    wall_elastic_[b] += r.elastic_energy_J;
    slot.work = r.work;
    slot.point_lab = p;
    overlap_ratio_[b] = std::max(overlap_ratio_[b], c.overlap_m / radius);
    contact_omega2_[b] = std::max(
        contact_omega2_[b], std::max(ball_wall_weights_.normal * r.normal_stiffness_N_m,
                                     ball_wall_weights_.tangential * r.tangential_stiffness_N_m) /
                                kin.m_eff_kg);
  }
  wall_slot_count_[wall_buffer_][b] = static_cast<std::uint8_t>(new_count);
  wall_cost_[b] = kCostScanned * static_cast<float>(last - first) +
                  kCostTested * static_cast<float>(tested) +
                  kCostContact * static_cast<float>(new_count);
  // Contacts that ended take their spring energy with them: book it as dissipated.
  for (int o = 0; o < old_count; ++o) {
    if (used[o]) continue;
    dissipated_tangential_[b] += old_slots[o].history.tangential_energy_J;
    dissipated_rolling_[b] += old_slots[o].history.rolling_energy_J;
  }
}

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

bool DemSystem::ball_is_sound(std::size_t b) const {
  const Vec3& x = balls_.position_m[b];
  if (!(x.allFinite() && balls_.velocity_m_s[b].allFinite() && balls_.omega_rad_s[b].allFinite() &&
        balls_.force_N[b].allFinite() && balls_.torque_Nm[b].allFinite()))
    return false;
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

void DemSystem::check_state() const {
  const std::size_t n = balls_.size();
  const double t = static_cast<double>(steps_) * settings_.dt_s;
  // Each kind of failure is looked for over all balls before the next, so the message names the
  // most basic one: a non-finite state, a ball outside the mill, a step beyond the stability
  // limit, an overlap beyond the safe fraction.
  for (std::size_t b = 0; b < n; ++b) {
    if (!owned_[b]) continue;  // a ghost is checked by its owner
    const Vec3& x = balls_.position_m[b];
    const Vec3& v = balls_.velocity_m_s[b];
    const Vec3& w = balls_.omega_rad_s[b];
    const Vec3& f = balls_.force_N[b];
    const Vec3& m = balls_.torque_Nm[b];
    const char* what = !x.allFinite()   ? "position"
                       : !v.allFinite() ? "velocity"
                       : !w.allFinite() ? "angular velocity"
                       : !f.allFinite() ? "force"
                       : !m.allFinite() ? "torque"
                                        : nullptr;
    if (what)
      throw InstabilityError(fmt::format(
          "non-finite value: ball {} has a non-finite {} at t = {:.6g} s (step {}): the "
          "integration became unstable; reduce the time step (contact.dt_fraction or "
          "contact.dt_s)",
          gid_[b], what, t, steps_));
  }
  if (settings_.containment_radius_m > 0.0) {
    for (std::size_t b = 0; b < n; ++b) {
      if (!owned_[b]) continue;
      const Vec3& x = balls_.position_m[b];
      const double r = balls_.radius_m[b];
      const double rho = std::hypot(x.x(), x.y());
      const bool through_shell = rho > settings_.containment_radius_m + r;
      const bool through_end =
          x.z() < settings_.containment_z_min_m - r || x.z() > settings_.containment_z_max_m + r;
      if (through_shell || through_end)
        throw InstabilityError(fmt::format(
            "ball left the mill: ball {} passed through {} at t = {:.6g} s (step {}), centre at "
            "({:.4g}, {:.4g}, {:.4g}) m, {:.4g} m from the axis (the walls reach {:.4g} m, z in "
            "[{:.4g}, {:.4g}] m): the liner surface has a gap (check mill.liner_stl), or the "
            "impact was too fast for the contact stiffness and time step (reduce "
            "contact.dt_fraction)",
            gid_[b], through_shell ? "the shell" : "an end wall", t, steps_, x.x(), x.y(), x.z(),
            rho, settings_.containment_radius_m, settings_.containment_z_min_m,
            settings_.containment_z_max_m));
    }
  }
  const double dt = settings_.dt_s;
  const double limit = settings_.stability_fraction * 2.0;
  for (std::size_t b = 0; b < n; ++b) {
    if (!owned_[b]) continue;
    if (!(dt * dt * contact_omega2_[b] <= limit * limit)) {
      const double omega = std::sqrt(contact_omega2_[b]);
      throw InstabilityError(fmt::format(
          "time step beyond the stability limit: at t = {:.6g} s (step {}) a contact of ball {} "
          "is so stiff (damped normal or tangential spring at its current overlap, effective "
          "omega = {:.4g} rad/s) that velocity Verlet needs dt < 2/omega = {:.4g} s; the run stops "
          "above {} of that ({:.4g} s) and dt is {:.4g} s. The impacts are harder than the time "
          "step was chosen for: raise contact.reference_speed_m_s to the fastest impact speed, or "
          "reduce contact.dt_fraction (or contact.dt_s)",
          t, steps_, gid_[b], omega, 2.0 / omega, settings_.stability_fraction, limit / omega, dt));
    }
  }
  for (std::size_t b = 0; b < n; ++b) {
    if (!owned_[b]) continue;
    if (!(overlap_ratio_[b] <= settings_.max_overlap_fraction)) {
      throw InstabilityError(fmt::format(
          "overlap beyond the safe fraction: ball {} overlaps a neighbour or wall by {:.3g} of its "
          "radius at t = {:.6g} s (step {}; limit contact.max_overlap_fraction = {}): the contacts "
          "are too soft for the impact speeds or the time step is too large; raise the stiffness "
          "(youngs_modulus_Pa, contact.linear_stiffness_N_m) or reduce contact.dt_fraction",
          gid_[b], overlap_ratio_[b], t, steps_, settings_.max_overlap_fraction));
    }
  }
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

EnergyBudget DemSystem::energy() const {
  EnergyBudget e;
  const Vec3 g = settings_.gravity_m_s2;
  for (std::size_t b = 0; b < balls_.size(); ++b) {
    if (!owned_[b]) continue;
    e.kinetic_J += 0.5 * balls_.mass_kg[b] * balls_.velocity_m_s[b].squaredNorm() +
                   0.5 * balls_.inertia_kg_m2[b] * balls_.omega_rad_s[b].squaredNorm();
    e.potential_J -= balls_.mass_kg[b] * g.dot(balls_.position_m[b]);
    e.elastic_J += wall_elastic_[b];
    e.dissipated_normal_J += dissipated_normal_[b];
    e.dissipated_tangential_J += dissipated_tangential_[b];
    e.dissipated_rolling_J += dissipated_rolling_[b];
  }
  for (std::size_t i = 0; i < balls_.size(); ++i)
    if (owned_[i])
      for (Index k = start_[i]; k < start_[i + 1]; ++k) e.elastic_J += pair_elastic_[k];
  if (comm_) {
    std::array<double, 6> sums = {e.kinetic_J,
                                  e.potential_J,
                                  e.elastic_J,
                                  e.dissipated_normal_J,
                                  e.dissipated_tangential_J,
                                  e.dissipated_rolling_J};
    comm_->sum(sums);
    e.kinetic_J = sums[0];
    e.potential_J = sums[1];
    e.elastic_J = sums[2];
    e.dissipated_normal_J = sums[3];
    e.dissipated_tangential_J = sums[4];
    e.dissipated_rolling_J = sums[5];
  }
  e.drive_work_J = drive_work_J_;
  return e;
}

}  // namespace millsim::dem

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
    for (std::size_t b = 0; b < n; ++b)
      if (s.balls.radius_m[b] != balls_.radius_m[b] || s.balls.mass_kg[b] != balls_.mass_kg[b])
        mismatch(fmt::format("ball {} has another radius or mass", b));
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
    for (Index k = s.start[i]; k < s.start[i + 1]; ++k)
      if (s.partner[k] <= static_cast<Index>(i) || static_cast<std::size_t>(s.partner[k]) >= n)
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
    unsound_.assign(n, 0);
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
