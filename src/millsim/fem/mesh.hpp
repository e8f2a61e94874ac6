// The finite-element mesh of the mill structure: the volume mesh of geometry/volume_mesh.hpp
// (nodes, hexahedra and tetrahedra, regions, the driven and contact face sets), named here as
// the FE code reads it.
#pragma once

#include "millsim/geometry/volume_mesh.hpp"

namespace millsim::fem {

using Mesh = geometry::VolumeMesh;
using geometry::Face;
using geometry::Hex8;
using geometry::kAxialSymmetrySet;
using geometry::kContactSet;
using geometry::kDrivenSet;
using geometry::kHexFaces;
using geometry::kTetFaces;
using geometry::Region;
using geometry::Tet4;

}  // namespace millsim::fem
