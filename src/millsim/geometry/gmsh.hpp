// Reading volume meshes of the lining and lifters from Gmsh MSH 4.1 files (ASCII and binary),
// with the regions and face sets taken from the file's named physical groups.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "millsim/geometry/volume_mesh.hpp"

namespace millsim::geometry {

// Files claiming more nodes or elements than this are refused (Index is 32-bit).
inline constexpr std::size_t kMaxGmshEntries = 500'000'000;

// A mesh as read, with the file's tags of its nodes and elements (for messages).
struct GmshMesh {
  VolumeMesh mesh;
  SourceTags tags;
};

// Reads a Gmsh MSH 4.1 file, ASCII or binary (little-endian, 8-byte size_t: what Gmsh writes on
// every common machine). Coordinates are multiplied by unit_m (1e-3 for a mesh drawn in mm).
//
// Elements: 8-node hexahedra (type 5) and 4-node tetrahedra (type 4) make the solid, 4-node
// quadrangles (3) and 3-node triangles (2) its faces; points (15) and lines (1, and higher-order
// lines) are skipped. Any other 2-D or 3-D type (prisms, pyramids, second-order elements) is
// refused. Sections other than $MeshFormat, $PhysicalNames, $Entities, $Nodes and $Elements
// ($Periodic, $NodeData, $Comments, ...) are skipped.
//
// Physical groups (names compared without regard to case):
//   volume "lining"                -> Region::lining, lifter -1
//   volume "lifters"               -> Region::lifter, lifter 0
//   volume "lifter_<k>", "lifter<k>" -> Region::lifter, lifter k
//   surface "driven" (required)    -> face set kDrivenSet: the outer surface bolted to the shell
//   surface "contact" (optional)   -> face set kContactSet: the surfaces balls and pulp touch
// Every 3-D element must be in exactly one of the volume groups. Each face of "driven" and
// "contact" must be a boundary face of one 3-D element (same nodes); it is turned so that its
// right-hand normal points out of that element. Nodes that no 3-D element uses are dropped; the
// others keep their file order, renumbered 0, 1, 2, ...
//
// Throws millsim::Error naming the file and, for a syntax error, the line (ASCII) or byte offset
// (binary), what was found and what was expected. The elements' shapes are not checked here
// (fem::read_gmsh checks them for the FE solver).
GmshMesh read_gmsh(const std::filesystem::path& path, double unit_m = 1.0);

// The same from bytes in memory; `source` names them in messages.
GmshMesh parse_gmsh(std::string_view bytes, const std::string& source, double unit_m = 1.0);

}  // namespace millsim::geometry
