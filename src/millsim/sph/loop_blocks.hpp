// Block and chunk sizes of SphSystem's loops (sph/system.hpp), shared by the files that implement
// it: they fix how the work is split, never the order of a sum.
#pragma once

#include <cstddef>

#include "millsim/core/types.hpp"

namespace millsim::sph {

// Chunks of the fluid for the half-list pair loops (SphSystem::plan_pair_chunks): enough for the
// threads of one node, few enough that the buffers stay near the fluid's own size.
inline constexpr Index kPairChunks = 32;
// Boundary particles per block of the balanced wall loops (their cost differs: most have no fluid
// near them, those of the balls all do).
inline constexpr std::size_t kWallBlock = 512;
// Fluid particles per block of the balanced fluid loops whose cost depends on what is near a
// particle (its lists, the walls it is tested against): a cell-sorted fluid puts the particles by
// the walls and the balls in long runs, so an even split by index leaves one thread waiting.
inline constexpr std::size_t kFluidBlock = 256;

}  // namespace millsim::sph
