// What a DemSystem carries from one step to the next, as plain values: its wall contacts and
// loads, and the whole state a checkpoint stores.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "millsim/core/types.hpp"
#include "millsim/dem/balls.hpp"
#include "millsim/dem/contact_law.hpp"

namespace millsim::dem {

// Load the balls put on one wall surface during the last force evaluation (lab frame).
struct WallLoad {
  Vec3 force_N = Vec3::Zero();  // force of the balls on the wall
  double torque_z_Nm = 0.0;     // moment of that force about the z axis
};

// The volume one wall contact wore off in the last evaluation, and where (the wall's body frame).
struct WallWear {
  Index surface = -1;
  Index triangle = -1;  // -1 on an exact surface: the point says where
  Vec3 point_body = Vec3::Zero();
  double volume_m3 = 0.0;
};

// One contact of a ball with a wall surface, as kept from one step to the next.
struct WallSlot {
  Index surface = -1;
  Index triangle = -1;  // of the surface, -1 on an exact surface (results only: not checkpointed)
  Vec3 point_body = Vec3::Zero();
  ContactHistory history;
  ContactWork work;               // of the last evaluation, booked after the final kick
  Vec3 point_lab = Vec3::Zero();  // contact point of the last evaluation
  double impact_J = 0.0;          // normal impact energy if the contact began in that evaluation
  double wear_m3 = 0.0;  // volume it wore off the wall in that evaluation (with a wear law)
};

// Everything a DemSystem carries from one step to the next, as plain values: what a checkpoint
// stores. Restoring it continues the run bit for bit (the neighbour list and every per-contact
// result of the last evaluation are part of it, so the next step sums the same terms in the same
// order).
struct DemState {
  Balls balls;
  double wall_angle_rad = 0.0, wall_omega_rad_s = 0.0;
  long long steps = 0, rebuilds = 0;
  double drive_torque_Nm = 0.0, drive_work_J = 0.0;
  std::uint64_t pair_contacts = 0, wall_contacts = 0;
  // Verlet list (CSR) with its histories and the per-pair results of the last evaluation.
  std::vector<Index> start, partner;
  std::vector<ContactHistory> pair_history;
  std::vector<Vec3> position_at_build;
  std::vector<Vec3> pair_force, pair_torque_i, pair_torque_j;
  std::vector<double> pair_elastic;
  std::vector<std::uint8_t> pair_active;
  std::vector<ContactWork> pair_work;
  std::vector<std::array<double, 2>> pair_arm;
  // Wall contacts of the last evaluation: ball-major, kMaxWallContacts slots per ball.
  std::vector<WallSlot> wall_slots;
  std::vector<std::uint8_t> wall_slot_count;
  std::vector<Vec3> wall_force, wall_torque;
  std::vector<double> wall_drive_torque, wall_power, wall_elastic, wall_surface_torque;
  std::vector<Vec3> wall_surface_force;
  std::vector<WallLoad> wall_loads;
  std::vector<double> dissipated_normal, dissipated_tangential, dissipated_rolling;
  std::vector<double> overlap_ratio;
  // Over ranks (DemSystem::distribute): the slabs, the global number and ownership of every ball
  // held here (balls, and every per-ball array above, hold this rank's own balls and ghosts), the
  // ghosts' traffic and the numbers of the balls the neighbour list was built on. One rank: ranks
  // is 1, gid holds the global numbers of the balls in spatial order (DemSettings::spatial_order)
  // and is empty when they are in global order, and the rest is empty.
  int ranks = 1;
  std::vector<double> slab_cuts_m;
  std::vector<Index> gid;
  std::vector<std::uint8_t> owned;
  std::vector<std::vector<Index>> ghost_send, ghost_recv;
  std::vector<Index> list_gid;
  std::uint64_t global_balls = 0;
};

}  // namespace millsim::dem
