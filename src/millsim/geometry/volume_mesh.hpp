// A volume mesh of the mill structure in its reference (undeformed) configuration: nodes, 8-node
// hexahedra and 4-node tetrahedra, the part of the mill each element belongs to, and the named
// face sets (driven surface, contact surfaces). The FE structure (fem::Mesh) is this mesh.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "millsim/core/types.hpp"

namespace millsim::geometry {

// Node order of a hexahedron: the Gmsh and VTK order. Nodes 0-3 are the face at natural coordinate
// zeta = -1, counter-clockwise seen from zeta = +1 (from the element's inside), nodes 4-7 the face
// at zeta = +1 over them: natural coordinates (-1,-1,-1), (1,-1,-1), (1,1,-1), (-1,1,-1),
// (-1,-1,1), (1,-1,1), (1,1,1), (-1,1,1). A valid element has a positive Jacobian everywhere.
using Hex8 = std::array<Index, 8>;
// Node order of a tetrahedron: the Gmsh and VTK order, with (x1-x0) . ((x2-x0) x (x3-x0)) > 0.
using Tet4 = std::array<Index, 4>;

// The faces of a hexahedron and of a tetrahedron in these node orders, each listed
// counter-clockwise seen from outside, so that its right-hand normal points out of the element.
inline constexpr std::array<std::array<int, 4>, 6> kHexFaces = {
    {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
inline constexpr std::array<std::array<int, 3>, 4> kTetFaces = {
    {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}}};

// What a group of elements is: it selects the material (the lining is steel, the lifters may be
// rubber) and the results reported per region (lifter_von_mises_max_Pa).
enum class Region { lining, lifter };

// A boundary face of the solid: a quadrilateral (hexahedron face) or a triangle (tetrahedron face;
// node 3 is -1). Nodes run counter-clockwise seen from outside the solid, so the right-hand normal
// points out of the solid, into the space balls and pulp occupy.
struct Face {
  std::array<Index, 4> nodes{-1, -1, -1, -1};
  bool is_triangle() const { return nodes[3] < 0; }
};

struct VolumeMesh {
  std::vector<Vec3> nodes_m;  // reference positions, mill body frame (axis +z, origin on the axis)

  std::vector<Hex8> hexes;
  std::vector<Region> hex_region;  // one per hexahedron
  std::vector<int> hex_lifter;     // lifter number for Region::lifter, -1 for the lining

  std::vector<Tet4> tets;
  std::vector<Region> tet_region;
  std::vector<int> tet_lifter;

  // Named face sets. "driven": the outer surface bolted to the shell, whose nodes follow the
  // prescribed rotation. "contact" (optional): the surfaces balls and pulp touch; without it the
  // whole free boundary except "driven" is the contact surface. "axial_symmetry" (optional):
  // faces on a plane normal to the mill axis (z) across which the structure continues by
  // symmetry: their nodes keep their axial coordinate (a roller support, u_z = 0), so a slice
  // of a long structure deforms in plane strain.
  std::map<std::string, std::vector<Face>> face_sets;

  std::size_t node_count() const { return nodes_m.size(); }
  std::size_t element_count() const { return hexes.size() + tets.size(); }
};

inline constexpr const char* kDrivenSet = "driven";
inline constexpr const char* kContactSet = "contact";
inline constexpr const char* kAxialSymmetrySet = "axial_symmetry";

// The tags a mesh's nodes and elements have in the file it was read from (Gmsh tags, 1-based and
// possibly sparse), quoted next to the 0-based indices in error messages so that a user can find
// the element in the mesher. Empty vectors: no file tags.
struct SourceTags {
  std::vector<std::uint64_t> node;  // one per mesh node
  std::vector<std::uint64_t> hex;   // one per hexahedron
  std::vector<std::uint64_t> tet;   // one per tetrahedron
};

}  // namespace millsim::geometry
