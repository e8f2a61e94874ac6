// A Surface: triangles over nodes owned by a rigid body or a deformable mesh. Couplings read node
// positions and velocities and add nodal forces; the owner turns forces into motion or a reaction.
#pragma once

#include <string>
#include <vector>

#include "millsim/core/types.hpp"

namespace millsim::geometry {

// Triangle over three node indices, counter-clockwise seen from the side the particles are on, so
// that (b - a) x (c - a) points into the region particles occupy (into the mill).
using Triangle = std::array<Index, 3>;

struct Surface {
  std::string name;                  // e.g. "shell", "lifters", "end_walls", "liner"
  std::vector<Vec3> nodes_m;         // current node positions (lab frame)
  std::vector<Vec3> velocities_m_s;  // current node velocities (lab frame)
  std::vector<Vec3> forces_N;        // forces applied to the nodes by couplings (accumulated)
  // Optional node accelerations (lab frame) for the SPH walls' pressure (Adami et al. 2012);
  // empty: the SPH system takes them from the change of the velocities over its step.
  std::vector<Vec3> accelerations_m_s2;
  std::vector<Triangle> triangles;

  std::size_t node_count() const { return nodes_m.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
  void clear_forces() { forces_N.assign(nodes_m.size(), Vec3::Zero()); }
};

// The same triangles in a body-fixed reference frame: what a mesher or STL import produces.
struct TriangleMesh {
  std::string name;
  std::vector<Vec3> nodes_m;
  std::vector<Triangle> triangles;
};

}  // namespace millsim::geometry
