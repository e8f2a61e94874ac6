// DemSystem's storage order on one rank (DemSettings::spatial_order): the balls held in the order
// of the neighbour grid's cells, so that a ball's neighbours lie near it in memory and each
// thread's contiguous share of the blocks is a compact region of the charge, not balls spread over
// the whole mill as the charge mixes. Pairs are oriented, listed and gathered by global number
// (neighbour_list.cpp), so the order changes no trajectory.
#include "millsim/dem/system.hpp"

#include <algorithm>

namespace millsim::dem {

namespace {

// Renumbers a per-ball array (stride entries per ball): entry k of the result is ball from[k]'s.
// An array not (yet) sized for the balls is left as it is.
template <class T>
void permute(std::vector<T>& v, const std::vector<Index>& from, std::size_t stride = 1) {
  if (v.size() != from.size() * stride) return;
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < from.size(); ++k)
    std::copy_n(v.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(from[k]) * stride),
                stride, out.begin() + static_cast<std::ptrdiff_t>(k * stride));
  v = std::move(out);
}

// The balls' state renumbered the same way.
void permute(Balls& balls, const std::vector<Index>& from) {
  permute(balls.position_m, from);
  permute(balls.velocity_m_s, from);
  permute(balls.omega_rad_s, from);
  permute(balls.force_N, from);
  permute(balls.torque_Nm, from);
  permute(balls.radius_m, from);
  permute(balls.mass_kg, from);
  permute(balls.inertia_kg_m2, from);
}

}  // namespace

void DemSystem::index_by_number() {
  by_number_.assign(gid_.size(), 0);
  for (std::size_t b = 0; b < gid_.size(); ++b)
    by_number_[static_cast<std::size_t>(gid_[b])] = static_cast<Index>(b);
}

Balls DemSystem::balls_by_number() const {
  Balls all = balls_;
  permute(all, by_number_);  // entry q: the ball of global number q
  return all;
}

void DemSystem::sort_balls_spatially() {
  // The grid was just built from the current positions: its points in cell order (a counting
  // sort, stable in the current order) are the new order.
  const std::vector<Index> from = grid_.sorted();
  const std::size_t n = from.size();
  permute(balls_, from);
  permute(gid_, from);
  permute(owned_, from);
  permute(external_force_N_, from);
  permute(external_torque_Nm_, from);
  for (auto* ledger :
       {&dissipated_normal_, &dissipated_tangential_, &dissipated_rolling_, &wall_drive_torque_,
        &wall_power_, &wall_elastic_, &overlap_ratio_, &contact_omega2_})
    permute(*ledger, from);
  permute(wall_force_, from);
  permute(wall_torque_, from);
  permute(wall_surface_torque_, from, walls_.size());
  permute(wall_surface_force_, from, walls_.size());
  permute(pair_active_count_, from);
  permute(wall_cost_, from);
  // Last evaluation's wall contacts: only the contacts themselves, into the spare buffer, which
  // then becomes the current one (the next evaluation writes into the other).
  const int cur = wall_buffer_, spare = wall_buffer_ ^ 1;
  for (std::size_t k = 0; k < n; ++k) {
    const auto b = static_cast<std::size_t>(from[k]);
    const std::uint8_t count = wall_slot_count_[cur][b];
    std::copy_n(wall_slots_[cur][b].begin(), count, wall_slots_[spare][k].begin());
    wall_slot_count_[spare][k] = count;
  }
  wall_buffer_ = spare;
  index_by_number();
}

}  // namespace millsim::dem
