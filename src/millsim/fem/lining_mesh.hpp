// Structured hexahedral mesh of the mill's lining and lifters from the same parametric drum as the
// rigid mill: an annulus of given thickness on the inside of the shell, and each lifter bar as a
// block on the lining whose base nodes are the lining's nodes (one conforming mesh).
#pragma once

#include "millsim/fem/mesh.hpp"
#include "millsim/geometry/mill_geometry.hpp"

namespace millsim::fem {

struct LiningMeshSpec {
  double thickness_m = 0.01;     // lining from R (where balls touch) out to R + thickness
  double element_size_m = 0.01;  // target edge length; every edge is at most this long
  int min_layers = 1;            // elements through the lining thickness, at least
  int min_lifter_segments = 2;   // elements across a lifter's base, at least
};

// The lining occupies inner_diameter_m / 2 <= r <= inner_diameter_m / 2 + thickness_m over the
// drum length; the lifters stand on it as in geometry::build_drum (same height above r = R, same
// base and top widths, same angles), with their base on the lining's inner arc instead of a
// chord. Face sets: "driven" (outer surface r = R + thickness) and "contact" (the inner surface
// between lifters and the lifters' sides and tops; the axial ends face the end walls and are left
// out). Hexahedra: lining elements (lifter -1), then the lifters' (lifter = bar number).
// Throws millsim::InputError for a bad spec (naming the LiningMeshSpec or DrumSpec field).
Mesh build_lining_mesh(const geometry::DrumSpec& drum, const LiningMeshSpec& spec);

}  // namespace millsim::fem
