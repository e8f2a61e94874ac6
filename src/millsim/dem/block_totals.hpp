// The per-ball loops of DemSystem's step run over blocks of consecutive balls, and the threads
// take whole blocks. Each block's totals are formed in ball order by the thread that evaluated
// the block, from data in that thread's cache; the step's totals are then the sums over the
// blocks in block order. They do not depend on the thread count, and no thread reads per-ball
// results that another wrote in the same step (a serial pass over all balls did, and the cache
// lines it took cost the other thread more than the pass itself).
#pragma once

#include <cstddef>
#include <vector>

#include "millsim/dem/state.hpp"

namespace millsim::dem {

// Balls per block: 43 blocks for the default charge, so that a split in whole blocks is within
// 2 % of the even one at 2 threads.
inline constexpr std::size_t kBlockBalls = 32;

// One block's share of a step. Aligned to a cache line: two threads' blocks never share one.
struct alignas(64) BlockTotals {
  // From the drift (begin_step).
  double max_displacement2_m2 = 0.0;  // largest squared move since the neighbour list was built
  bool finite = true;                 // every position finite
  // From the force evaluation.
  bool unsound = false;  // a ball failed ball_is_sound
  double drive_torque_Nm = 0.0, drive_power_W = 0.0;
  std::size_t wall_contacts = 0, pair_contacts = 0;
  std::vector<WallLoad> wall_loads;  // per wall surface
  std::vector<double> pair_impacts_J, wall_impacts_J;
  std::vector<WallWear> wall_wear;  // with a wear law only
};

}  // namespace millsim::dem
