#include "millsim/fem/box_mesh.hpp"

#include <cmath>

namespace millsim::fem {

BoxMesh box_mesh(int nx, int ny, int nz, const Vec3& size_m, const Vec3& origin_m) {
  BoxMesh b;
  b.nx = nx;
  b.ny = ny;
  b.nz = nz;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        b.mesh.nodes_m.push_back(
            origin_m + Vec3(size_m.x() * i / nx, size_m.y() * j / ny, size_m.z() * k / nz));
  auto& sets = b.mesh.face_sets;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Hex8 h = {b.node(i, j, k),         b.node(i + 1, j, k),
                        b.node(i + 1, j + 1, k), b.node(i, j + 1, k),
                        b.node(i, j, k + 1),     b.node(i + 1, j, k + 1),
                        b.node(i + 1, j + 1, k + 1), b.node(i, j + 1, k + 1)};
        b.mesh.hexes.push_back(h);
        b.mesh.hex_region.push_back(Region::lining);
        b.mesh.hex_lifter.push_back(-1);
        if (i == 0) sets["x0"].push_back(Face{{h[3], h[0], h[4], h[7]}});
        if (i == nx - 1) sets["x1"].push_back(Face{{h[1], h[2], h[6], h[5]}});
        if (j == 0) sets["y0"].push_back(Face{{h[0], h[1], h[5], h[4]}});
        if (j == ny - 1) sets["y1"].push_back(Face{{h[2], h[3], h[7], h[6]}});
        if (k == 0) sets["z0"].push_back(Face{{h[0], h[3], h[2], h[1]}});
        if (k == nz - 1) sets["z1"].push_back(Face{{h[4], h[5], h[6], h[7]}});
      }
  return b;
}

std::vector<Index> nodes_on_plane(const Mesh& mesh, int axis, double value) {
  std::vector<Index> nodes;
  for (std::size_t n = 0; n < mesh.nodes_m.size(); ++n)
    if (std::abs(mesh.nodes_m[n][axis] - value) < 1e-9) nodes.push_back(static_cast<Index>(n));
  return nodes;
}

}  // namespace millsim::fem
