// Structured hexahedral box meshes: a plate, a beam or a block of nx x ny x nz elements with its
// six sides as named face sets ("x0", "x1", "y0", "y1", "z0", "z1", oriented outward). The
// FE verification cases and tests build their specimens with it.
#pragma once

#include <vector>

#include "millsim/core/types.hpp"
#include "millsim/fem/mesh.hpp"

namespace millsim::fem {

struct BoxMesh {
  Mesh mesh;
  int nx = 0, ny = 0, nz = 0;
  Index node(int i, int j, int k) const {
    return static_cast<Index>((k * (ny + 1) + j) * (nx + 1) + i);
  }
};

// The box [origin, origin + size] in nx x ny x nz lining elements (Region::lining, no lifter).
BoxMesh box_mesh(int nx, int ny, int nz, const Vec3& size_m, const Vec3& origin_m = Vec3::Zero());

// Nodes whose coordinate `axis` equals value (within 1e-9 m).
std::vector<Index> nodes_on_plane(const Mesh& mesh, int axis, double value);

}  // namespace millsim::fem
