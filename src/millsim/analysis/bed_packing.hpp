// The packing of a ball bed at rest in a drum: where its free surface lies, the void fraction of
// its core and the filling fraction J it makes, measured from the balls (for the settled charge
// before the mill starts: what charge.bed_porosity and charge.filling_fraction assumed).
#pragma once

#include <cstddef>
#include <span>

#include "millsim/core/types.hpp"

namespace millsim::analysis {

struct BedGeometry {
  double mill_radius_m = 0.0;  // shell radius R
  double free_radius_m = 0.0;  // inside the lifters: R less their height
  double length_m = 0.0;       // the drum's length, z in [0, L]
  bool end_walls = true;       // false: periodic ends, no wall layer to leave out along z
};

struct BedPacking {
  bool valid = false;             // balls were found across the middle of the mill
  double surface_height_m = 0.0;  // y of the free surface (mill axis at y = 0)
  double filling_fraction = 0.0;  // the bed below the surface over the drum: segment area / πR²
  double porosity = 0.0;          // of the whole bed: 1 − ball volume / bed volume
  bool core_valid = false;        // the bed is deep enough to have a core
  double core_porosity = 0.0;     // void fraction of the core
  std::size_t samples = 0;        // grid points in the core
};

// The surface is where the solid fraction of horizontal slices across the middle half of the free
// radius (the end walls' layers left out) falls, from the bottom up, to half the bed's (the
// median of the occupied slices): the level of a smooth surface of the same ball volume, to
// within a fraction of a ball. The bed is the drum below it (lifters not subtracted), which
// gives the filling J and the whole bed's porosity, wall layers included: N V_ball = J (1 − φ) V.
// The core porosity is the fraction of points of a regular grid (spacing d_min / 4) that no ball
// covers, at least 1.5 d_max from the free radius, the end walls and the surface, where the
// walls' looser first layer is left out (the wall effect reaches about a diameter: Benenati &
// Brosilow 1962, AIChE J. 8:359); a bed shallower than that has no core.
BedPacking measure_bed(std::span<const Vec3> positions_m, std::span<const double> radii_m,
                       const BedGeometry& geometry);

}  // namespace millsim::analysis
