// The $Elements section of a Gmsh MSH 4.1 file: element blocks, the hexahedra and tetrahedra of
// the solid, the quadrangles and triangles of its faces; other types skipped or refused by name.
#include <fmt/format.h>

#include <algorithm>

#include "millsim/core/error.hpp"
#include "millsim/geometry/gmsh_parser.hpp"

namespace millsim::geometry::gmsh {

namespace {

// The Gmsh element types (Gmsh reference manual, "MSH file format", elementType): all of them are
// known so that a block can be skipped or named in a message.
constexpr std::array<ElementType, 33> kElementTypes = {{
    {1, 1, 2, "2-node line"},
    {2, 2, 3, "3-node triangle"},
    {3, 2, 4, "4-node quadrangle"},
    {4, 3, 4, "4-node tetrahedron"},
    {5, 3, 8, "8-node hexahedron"},
    {6, 3, 6, "6-node prism"},
    {7, 3, 5, "5-node pyramid"},
    {8, 1, 3, "3-node second-order line"},
    {9, 2, 6, "6-node second-order triangle"},
    {10, 2, 9, "9-node second-order quadrangle"},
    {11, 3, 10, "10-node second-order tetrahedron"},
    {12, 3, 27, "27-node second-order hexahedron"},
    {13, 3, 18, "18-node second-order prism"},
    {14, 3, 14, "14-node second-order pyramid"},
    {15, 0, 1, "1-node point"},
    {16, 2, 8, "8-node second-order quadrangle"},
    {17, 3, 20, "20-node second-order hexahedron"},
    {18, 3, 15, "15-node second-order prism"},
    {19, 3, 13, "13-node second-order pyramid"},
    {20, 2, 9, "9-node third-order incomplete triangle"},
    {21, 2, 10, "10-node third-order triangle"},
    {22, 2, 12, "12-node fourth-order incomplete triangle"},
    {23, 2, 15, "15-node fourth-order triangle"},
    {24, 2, 15, "15-node fifth-order incomplete triangle"},
    {25, 2, 21, "21-node fifth-order triangle"},
    {26, 1, 4, "4-node third-order line"},
    {27, 1, 5, "5-node fourth-order line"},
    {28, 1, 6, "6-node fifth-order line"},
    {29, 3, 20, "20-node third-order tetrahedron"},
    {30, 3, 35, "35-node fourth-order tetrahedron"},
    {31, 3, 56, "56-node fifth-order tetrahedron"},
    {92, 3, 64, "64-node third-order hexahedron"},
    {93, 3, 125, "125-node fourth-order hexahedron"},
}};
constexpr int kTypeTriangle = 2;
constexpr int kTypeQuadrangle = 3;
constexpr int kTypeTetrahedron = 4;
constexpr int kTypeHexahedron = 5;
constexpr int kTypePrism = 6;
constexpr int kTypePyramid = 7;

const ElementType* find_element_type(int code) {
  for (const auto& t : kElementTypes)
    if (t.code == code) return &t;
  return nullptr;
}

}  // namespace

Index Parser::node_of(std::uint64_t tag, std::uint64_t element) const {
  const auto it = node_index_.find(tag);
  if (it == node_index_.end()) {
    in_.fail_at(in_.last(),
                fmt::format("element {} refers to node tag {}, which $Nodes does not list: the "
                            "element and node lists do not match; export the mesh again",
                            element, tag));
  }
  return it->second;
}

[[noreturn]] void Parser::refuse_type(const ElementType& type, int dim, int entity,
                                      std::size_t at) const {
  const bool first_order_shape = type.code == kTypePrism || type.code == kTypePyramid;
  const std::string remedy =
      first_order_shape
          ? std::string(
                "mesh every volume with hexahedra only or tetrahedra only (no prisms "
                "or pyramids)")
          : std::string("mesh with first-order elements (Mesh.ElementOrder = 1, gmsh -order 1)");
  in_.fail_at(at, fmt::format("element type {} ({}) on {} entity {} is not supported: millsim "
                              "reads 8-node hexahedra and 4-node tetrahedra, with 4-node "
                              "quadrangle and 3-node triangle faces; {}",
                              type.code, type.name, kDimensionNames[dim], entity, remedy));
}

void Parser::parse_elements() {
  in_.set_binary_numbers(binary_);
  const std::uint64_t block_count = in_.size("numEntityBlocks");
  in_.check_count(block_count, 4 * kAsciiNumberBytes, 3 * kBinaryIntBytes + kBinarySizeBytes,
                  "numEntityBlocks");
  const std::uint64_t element_count = in_.size("numElements");
  check_entries(element_count, "numElements");
  // An element is at least a tag and one node.
  in_.check_count(element_count, 2 * kAsciiNumberBytes, 2 * kBinarySizeBytes, "numElements");
  (void)in_.size("minElementTag");
  (void)in_.size("maxElementTag");
  std::uint64_t read = 0;
  for (std::uint64_t b = 0; b < block_count; ++b) {
    Block block;
    block.at = in_.pos();
    block.dim = in_.integer("entityDim");
    if (block.dim < 0 || block.dim > 3) {
      in_.fail_at(in_.last(), fmt::format("entityDim = {}: expected 0, 1, 2 or 3", block.dim));
    }
    block.entity = in_.integer("entityTag");
    block.type = in_.integer("elementType");
    const std::size_t type_at = in_.last();
    const ElementType* type = find_element_type(block.type);
    if (!type) {
      in_.fail_at(type_at, fmt::format("elementType = {} is not a Gmsh element type millsim "
                                       "knows: expected 5 (8-node hexahedron), 4 (4-node "
                                       "tetrahedron), 3 (quadrangle) or 2 (triangle)",
                                       block.type));
    }
    if (type->dim != block.dim) {
      in_.fail_at(type_at, fmt::format("element type {} ({}) is {}-D, but its block is on a "
                                       "{}-D entity",
                                       type->code, type->name, type->dim, block.dim));
    }
    const bool skipped = type->dim <= 1;
    const bool supported = skipped || type->code == kTypeHexahedron ||
                           type->code == kTypeTetrahedron || type->code == kTypeQuadrangle ||
                           type->code == kTypeTriangle;
    if (!supported) refuse_type(*type, block.dim, block.entity, type_at);
    const std::uint64_t count = in_.size("numElementsInBlock");
    const auto nodes = static_cast<std::size_t>(type->nodes);
    in_.check_count(count, (1 + nodes) * kAsciiNumberBytes, (1 + nodes) * kBinarySizeBytes,
                    "numElementsInBlock");
    if (count > element_count - read) {
      in_.fail_at(in_.last(), fmt::format("the element blocks hold more elements than "
                                          "numElements = {}",
                                          element_count));
    }
    read += count;
    const std::size_t block_index = blocks_.size();
    if (!skipped) blocks_.push_back(block);
    std::array<Index, 8> element{};
    for (std::uint64_t i = 0; i < count; ++i) {
      const std::uint64_t tag = in_.size("an element tag");
      for (std::size_t k = 0; k < nodes; ++k) {
        const std::uint64_t node_tag = in_.size("a node tag of an element");
        if (!skipped) element[k] = node_of(node_tag, tag);
      }
      if (skipped) continue;
      if (type->code == kTypeHexahedron) {
        std::copy_n(element.begin(), 8, hexes_.emplace_back().begin());
        hex_tags_.push_back(tag);
        hex_block_.push_back(block_index);
      } else if (type->code == kTypeTetrahedron) {
        std::copy_n(element.begin(), 4, tets_.emplace_back().begin());
        tet_tags_.push_back(tag);
        tet_block_.push_back(block_index);
      } else {
        RawFace& face = faces_.emplace_back();
        std::copy_n(element.begin(), nodes, face.nodes.begin());
        face.tag = tag;
        face.block = block_index;
      }
    }
  }
  if (read != element_count) {
    in_.fail_at(in_.pos(), fmt::format("numElements = {}, but the element blocks hold {}",
                                       element_count, read));
  }
  expect_end("Elements");
}

}  // namespace millsim::geometry::gmsh
