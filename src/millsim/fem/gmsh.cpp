// Gmsh meshes for the FE structure: read in geometry/, checked here.
#include "millsim/fem/gmsh.hpp"

#include "millsim/fem/mesh_check.hpp"

namespace millsim::fem {

namespace {

Mesh checked(geometry::GmshMesh read, const std::string& source) {
  check_mesh(read.mesh, source, read.tags);
  return std::move(read.mesh);
}

}  // namespace

Mesh read_gmsh(const std::filesystem::path& path, double unit_m) {
  return checked(geometry::read_gmsh(path, unit_m), path.string());
}

Mesh parse_gmsh(std::string_view bytes, const std::string& source, double unit_m) {
  return checked(geometry::parse_gmsh(bytes, source, unit_m), source);
}

}  // namespace millsim::fem
