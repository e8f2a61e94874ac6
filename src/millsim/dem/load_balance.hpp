// The cost model by which DemSystem splits its blocks of balls (block_totals.hpp) over the
// threads: a pair is evaluated by its lower-numbered ball, so with an even split by index the
// first thread holds most of the contacts; the split follows the cost instead.
#pragma once

namespace millsim::dem {

// Relative cost of a ball in the force, gather and dissipation loops, in units of one neighbour-
// list entry scanned (about 9 ns on the 2-core test machine, from a profile of the dry mill): the
// ball itself, each active contact (law, dissipation), each wall triangle scanned and each that
// passes the plane test (closest point).
inline constexpr float kCostBall = 10.0F, kCostContact = 14.0F, kCostScanned = 1.0F,
                       kCostTested = 2.0F;
// Steps between new splits (and at every neighbour rebuild).
inline constexpr long long kSplitInterval = 64;

}  // namespace millsim::dem
