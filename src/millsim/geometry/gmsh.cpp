// Gmsh MSH 4.1 reading (gmsh.hpp): the volume mesh built from what the parser read, with the
// unused nodes dropped, and the entry points from a file or from bytes in memory.
#include "millsim/geometry/gmsh.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <system_error>

#include "millsim/core/error.hpp"
#include "millsim/geometry/gmsh_parser.hpp"
#include "millsim/io/files.hpp"

namespace millsim::geometry::gmsh {

void Parser::compact_nodes(VolumeMesh& mesh, SourceTags& tags) const {
  std::vector<Index> new_index(nodes_m_.size(), -1);
  for (const auto& hex : mesh.hexes)
    for (const Index n : hex) new_index[n] = 0;
  for (const auto& tet : mesh.tets)
    for (const Index n : tet) new_index[n] = 0;
  Index next = 0;
  for (std::size_t n = 0; n < nodes_m_.size(); ++n) {
    if (new_index[n] < 0) continue;
    new_index[n] = next++;
    mesh.nodes_m.push_back(nodes_m_[n]);
    tags.node.push_back(node_tags_[n]);
  }
  for (auto& hex : mesh.hexes)
    for (Index& n : hex) n = new_index[n];
  for (auto& tet : mesh.tets)
    for (Index& n : tet) n = new_index[n];
  for (auto& [name, faces] : mesh.face_sets)
    for (auto& face : faces)
      for (Index& n : face.nodes)
        if (n >= 0) n = new_index[n];
  const std::size_t dropped = nodes_m_.size() - mesh.nodes_m.size();
  if (dropped > 0) {
    spdlog::info("Gmsh file '{}': dropped {} of {} nodes that no hexahedron or tetrahedron uses",
                 source_, dropped, nodes_m_.size());
  }
}

GmshMesh Parser::build() const {
  if (!seen_nodes_) fail("has no $Nodes section: not a complete mesh file");
  if (!seen_elements_) fail("has no $Elements section: not a complete mesh file");
  if (hexes_.empty() && tets_.empty()) {
    fail(
        fmt::format("has no hexahedra (type 5) and no tetrahedra (type 4): mesh the volumes "
                    "(gmsh -3) and save their elements ({})",
                    all_groups()));
  }
  VolumeMesh mesh;
  std::vector<VolumeRole> roles(blocks_.size());
  for (std::size_t b = 0; b < blocks_.size(); ++b)
    if (blocks_[b].dim == 3) roles[b] = volume_role(blocks_[b]);
  mesh.hexes = hexes_;
  mesh.tets = tets_;
  for (const std::size_t b : hex_block_) {
    mesh.hex_region.push_back(roles[b].region);
    mesh.hex_lifter.push_back(roles[b].lifter);
  }
  for (const std::size_t b : tet_block_) {
    mesh.tet_region.push_back(roles[b].region);
    mesh.tet_lifter.push_back(roles[b].lifter);
  }
  match_faces(mesh);
  SourceTags tags;
  tags.hex = hex_tags_;
  tags.tet = tet_tags_;
  compact_nodes(mesh, tags);
  return {std::move(mesh), std::move(tags)};
}

}  // namespace millsim::geometry::gmsh

namespace millsim::geometry {

namespace fs = std::filesystem;

GmshMesh parse_gmsh(std::string_view bytes, const std::string& source, double unit_m) {
  if (!std::isfinite(unit_m) || unit_m <= 0.0) {
    throw Error(fmt::format("Gmsh file '{}': unit {} m must be finite and > 0", source, unit_m));
  }
  return gmsh::Parser(bytes, source, unit_m).parse();
}

GmshMesh read_gmsh(const std::filesystem::path& path, double unit_m) {
  const std::string source = path.string();
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw Error(fmt::format("Gmsh file '{}': file not found", source));
  if (fs::is_directory(status)) {
    throw Error(fmt::format("Gmsh file '{}': is a directory, not a mesh file", source));
  }
  return parse_gmsh(io::read_file(path), source, unit_m);
}

}  // namespace millsim::geometry
