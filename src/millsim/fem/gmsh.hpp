// Finite-element meshes of the lining and lifters from Gmsh MSH 4.1 files: the volume mesh
// geometry/gmsh.hpp reads (its regions and face sets from the file's physical groups), with the
// elements checked for the FE solver.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "millsim/fem/mesh.hpp"
#include "millsim/geometry/gmsh.hpp"

namespace millsim::fem {

using geometry::kMaxGmshEntries;

// geometry::read_gmsh, then check_mesh (mesh_check.hpp) with the file's tags: throws
// millsim::Error for every fault of the file or of its elements.
Mesh read_gmsh(const std::filesystem::path& path, double unit_m = 1.0);

// The same from bytes in memory; `source` names them in messages (the fuzz tests' entry point).
Mesh parse_gmsh(std::string_view bytes, const std::string& source, double unit_m = 1.0);

}  // namespace millsim::fem
