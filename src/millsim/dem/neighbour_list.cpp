// DemSystem's Verlet list: its build over the cell grid with the contact histories carried over,
// and the reverse index by which each ball gathers the pairs it is the partner of.
#include "millsim/dem/system.hpp"

#include <fmt/format.h>
#include <algorithm>

#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"

namespace millsim::dem {

void DemSystem::rebuild_neighbours() {
  const std::size_t n = balls_.size();
  Index outside = grid_.build(balls_.position_m);
  if (outside < 0 && settings_.spatial_order && !comm_ && rebuilds_ % kSortEveryRebuilds == 0) {
    sort_balls_spatially();
    outside = grid_.build(balls_.position_m);
  }
  if (outside >= 0) {
    const Vec3& p = balls_.position_m[outside];
    throw InstabilityError(fmt::format(
        "ball {} left the simulation domain at step {} (position {:.4g}, {:.4g}, {:.4g} m): it "
        "escaped through a wall or its motion became unstable; reduce the time step "
        "({{dem.dt_fraction}}) or check the wall geometry",
        gid_[outside], steps_, p[0], p[1], p[2]));
  }
  const double skin = settings_.skin_m;
  std::vector<Index> count(n + 1, 0);
  // Pass 1 counts the partners j of i within reach, pass 2 stores them sorted. A pair is listed
  // under its ball of the lower global number, which evaluates it; partners and reverse pairs
  // come in increasing global number, so forces are gathered in the same order in any storage
  // order of the balls.
  auto visit = [&](std::size_t i, auto&& on_partner) {
    const Vec3& xi = balls_.position_m[i];
    const double ri = balls_.radius_m[i];
    const bool ghost_i = owned_[i] == 0;
    const Index gi = gid_[i];
    grid_.for_each_near(grid_.cell_of(xi), [&](Index j) {
      if (gid_[j] <= gi) return;
      if (ghost_i && owned_[j] == 0) return;  // two ghosts: their owners evaluate the pair
      const double reach = ri + balls_.radius_m[j] + skin;
      if (separation(balls_.position_m[j], xi).squaredNorm() < reach * reach) on_partner(j);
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
  // One rank: where each ball was held when the old list was built (it may have been sorted since).
  std::vector<Index> old_index;
  if (!comm_ && !start_.empty()) {
    old_index.assign(n, -1);
    for (std::size_t p = 0; p < list_gid_.size(); ++p)
      old_index[static_cast<std::size_t>(list_gid_[p])] = static_cast<Index>(p);
  }
  const auto by_gid = [&](Index a, Index b) { return gid_[a] < gid_[b]; };
  parallel_for(n, [&](std::size_t i) {
    Index k = count[i];
    visit(i, [&](Index j) { partner[k++] = j; });
    std::sort(partner.begin() + count[i], partner.begin() + count[i + 1], by_gid);
    // Carry contact history over from the old list, matched by global number (both partner lists
    // are in increasing global number).
    if (!start_.empty()) {
      const Index g = gid_[i];
      Index oi = -1;
      if (comm_) {  // the balls held here are in increasing global number
        const auto at = std::lower_bound(list_gid_.begin(), list_gid_.end(), g);
        oi = at != list_gid_.end() && *at == g ? static_cast<Index>(at - list_gid_.begin()) : -1;
      } else {
        oi = old_index[static_cast<std::size_t>(g)];
      }
      Index old = oi >= 0 ? start_[oi] : 0;
      const Index old_end = oi >= 0 ? start_[oi + 1] : 0;
      const auto old_gid = [&](Index p) { return list_gid_[p]; };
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
  // For each ball b, the pairs (i, b) listed under i, in increasing global number of i.
  const std::size_t n = balls_.size();
  reverse_start_.assign(n + 1, 0);
  for (Index j : partner_) ++reverse_start_[j + 1];
  for (std::size_t b = 0; b < n; ++b) reverse_start_[b + 1] += reverse_start_[b];
  reverse_pair_.resize(partner_.size());
  std::vector<Index> fill(reverse_start_.begin(), reverse_start_.end() - 1);
  for (std::size_t q = 0; q < n; ++q) {
    const std::size_t i = by_number(q);
    for (Index k = start_[i]; k < start_[i + 1]; ++k) reverse_pair_[fill[partner_[k]]++] = k;
  }
}

}  // namespace millsim::dem
