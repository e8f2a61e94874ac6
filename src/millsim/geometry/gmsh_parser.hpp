// The parser of the Gmsh MSH 4.1 reader (gmsh.hpp): the sections of a file (gmsh_sections.cpp),
// its element blocks (gmsh_elements.cpp), the physical groups that give regions and face sets
// (gmsh_groups.cpp), and the volume mesh built from them (gmsh_faces.cpp, gmsh.cpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "millsim/geometry/gmsh.hpp"
#include "millsim/geometry/gmsh_reader.hpp"
#include "millsim/geometry/volume_mesh.hpp"

namespace millsim::geometry::gmsh {

// Binary MSH: size_t as 8 bytes, int as 4, double as 8 (the data-size field of $MeshFormat).
inline constexpr std::size_t kBinarySizeBytes = 8;
inline constexpr std::size_t kBinaryIntBytes = 4;
inline constexpr std::size_t kBinaryRealBytes = 8;
// Fewest bytes an ASCII number takes: a digit and a separator.
inline constexpr std::size_t kAsciiNumberBytes = 2;

inline constexpr const char* kDimensionNames[] = {"point", "curve", "surface", "volume"};

// A Gmsh element type (Gmsh reference manual, "MSH file format", elementType).
struct ElementType {
  int code;
  int dim;
  int nodes;
  std::string_view name;
};

// A block of 2-D or 3-D elements: all on one geometric entity, of one type.
struct Block {
  int dim = 0;
  int entity = 0;
  int type = 0;
  std::size_t at = 0;  // where its header is in the file
};

// A quadrangle or triangle as read, with Gmsh's node order; node 3 is -1 for a triangle.
struct RawFace {
  std::array<Index, 4> nodes{-1, -1, -1, -1};
  std::uint64_t tag = 0;
  std::size_t block = 0;
};

// What a volume's physical groups make of its elements.
struct VolumeRole {
  Region region = Region::lining;
  int lifter = -1;
  std::string group;  // the physical name that gave it
};

class Parser {
 public:
  Parser(std::string_view bytes, const std::string& source, double unit_m)
      : in_(bytes, source), source_(source), unit_m_(unit_m) {}

  GmshMesh parse();

 private:
  [[noreturn]] void fail(std::string_view what) const;
  void once(bool& seen, std::string_view name, std::size_t at);
  // Moves past "$End<name>" (after optional white space), or says what is there instead.
  void expect_end(std::string_view name);
  // An unknown section ($Periodic, $NodeData, $Comments, ...): skipped to "$End<name>" at the
  // start of a line, which works for ASCII and binary content alike.
  void skip_section(std::string_view name, std::size_t at);
  void parse_format();
  void parse_physical_names();
  void parse_entities();
  void check_entries(std::uint64_t count, std::string_view what) const;
  void parse_nodes();

  Index node_of(std::uint64_t tag, std::uint64_t element) const;
  [[noreturn]] void refuse_type(const ElementType& type, int dim, int entity, std::size_t at) const;
  void parse_elements();

  // "'lining' (volume), 'driven' (surface), physical 7 (volume, unnamed)"
  std::string describe_groups(const std::vector<int>& physicals, int dim) const;
  std::string all_groups() const;
  const std::vector<int>* physicals_of(int dim, int entity) const;
  // "lining", "lifters", "lifter_<k>", "lifter<k>" (any case); nullopt for other names.
  static std::optional<VolumeRole> role_of(const std::string& name);
  VolumeRole volume_role(const Block& block) const;
  // The face sets (kDrivenSet, kContactSet) the 2-D elements of a block go to.
  std::vector<std::string> face_sets_of(const Block& block) const;
  bool has_surface_group(const std::string& set) const;

  std::string face_tags(const RawFace& face) const;
  // Finds each face of the driven and contact groups among the element faces and turns it
  // outward; fills the face sets.
  void match_faces(VolumeMesh& mesh) const;
  // Drops the nodes no 3-D element uses (geometry points, nodes of skipped elements): a free
  // node would make the stiffness matrix singular.
  void compact_nodes(VolumeMesh& mesh, SourceTags& tags) const;
  GmshMesh build() const;

  Reader in_;
  const std::string& source_;
  double unit_m_;
  bool binary_ = false;
  bool seen_names_ = false, seen_entities_ = false, seen_nodes_ = false, seen_elements_ = false;

  std::map<std::pair<int, int>, std::string> names_;          // (dim, physical tag) -> name
  std::map<std::pair<int, int>, std::vector<int>> entities_;  // (dim, entity tag) -> physicals

  std::vector<Vec3> nodes_m_;
  std::vector<std::uint64_t> node_tags_;
  std::unordered_map<std::uint64_t, Index> node_index_;

  std::vector<Block> blocks_;  // of 2-D and 3-D elements
  std::vector<Hex8> hexes_;
  std::vector<std::uint64_t> hex_tags_;
  std::vector<std::size_t> hex_block_;
  std::vector<Tet4> tets_;
  std::vector<std::uint64_t> tet_tags_;
  std::vector<std::size_t> tet_block_;
  std::vector<RawFace> faces_;
};

}  // namespace millsim::geometry::gmsh
