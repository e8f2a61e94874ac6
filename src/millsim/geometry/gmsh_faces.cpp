// The face sets of a Gmsh mesh: each surface element of "driven" and "contact" found among the
// faces of the hexahedra and tetrahedra, and turned so that its normal points out of the solid.
#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <unordered_map>

#include "millsim/core/error.hpp"
#include "millsim/geometry/gmsh_parser.hpp"

namespace millsim::geometry::gmsh {

namespace {

// The sorted nodes of a face: the same key whatever the node order or orientation.
using FaceKey = std::array<Index, 4>;

FaceKey face_key(std::array<Index, 4> nodes, std::size_t corners) {
  std::sort(nodes.begin(), nodes.begin() + static_cast<std::ptrdiff_t>(corners));
  return nodes;
}

struct FaceKeyHash {
  std::size_t operator()(const FaceKey& k) const {
    std::uint64_t h = 0x9E3779B97F4A7C15ULL;
    for (const Index n : k) {
      h ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>(n)) + 0x9E3779B97F4A7C15ULL +
           (h << 6) + (h >> 2);
    }
    return static_cast<std::size_t>(h);
  }
};

// Where a face was found: the element and which of its faces.
struct Owner {
  bool hex = false;
  std::size_t element = 0;
  int local_face = -1;
};

// Turns `nodes` (a face of an element, as the file lists it) so that it runs as `outward`
// does, keeping its first node; false if it is no rotation of `outward` nor of its reverse.
bool orient(std::array<Index, 4>& nodes, const std::array<Index, 4>& outward, std::size_t corners) {
  const auto start = static_cast<std::size_t>(
      std::find(outward.begin(), outward.begin() + static_cast<std::ptrdiff_t>(corners), nodes[0]) -
      outward.begin());
  bool forward = start < corners, backward = start < corners;
  for (std::size_t i = 0; i < corners && (forward || backward); ++i) {
    forward = forward && nodes[i] == outward[(start + i) % corners];
    backward = backward && nodes[i] == outward[(start + corners - i) % corners];
  }
  if (forward) return true;
  if (!backward) return false;
  std::reverse(nodes.begin() + 1, nodes.begin() + static_cast<std::ptrdiff_t>(corners));
  return true;
}

}  // namespace

std::string Parser::face_tags(const RawFace& face) const {
  std::vector<std::uint64_t> tags;
  for (const Index n : face.nodes)
    if (n >= 0) tags.push_back(node_tags_[n]);
  return fmt::format("[{}]", fmt::join(tags, ", "));
}

void Parser::match_faces(VolumeMesh& mesh) const {
  struct Pending {
    std::string set;
    std::size_t face = 0;
    std::optional<Owner> owner;
  };
  std::vector<Pending> pending;
  std::map<std::string, std::size_t> set_sizes;
  std::vector<std::vector<std::string>> block_sets(blocks_.size());
  for (std::size_t b = 0; b < blocks_.size(); ++b)
    if (blocks_[b].dim == 2) block_sets[b] = face_sets_of(blocks_[b]);
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    for (const auto& set : block_sets[faces_[f].block]) {
      ++set_sizes[set];
      pending.push_back({set, f, std::nullopt});
    }
  }
  const std::string driven = kDrivenSet;
  if (set_sizes[driven] == 0) {
    if (has_surface_group(driven)) {
      fail(
          fmt::format("the physical surface 'driven' has no elements: mesh the surface bolted "
                      "to the shell and save it with the mesh ({})",
                      all_groups()));
    }
    fail(
        fmt::format("no physical surface named 'driven' (the outer surface bolted to the shell, "
                    "which follows the drive): add Physical Surface(\"driven\") = {{...}} in "
                    "Gmsh ({})",
                    all_groups()));
  }

  std::unordered_map<FaceKey, std::vector<std::size_t>, FaceKeyHash> by_key;
  by_key.reserve(pending.size());
  for (std::size_t p = 0; p < pending.size(); ++p) {
    const RawFace& face = faces_[pending[p].face];
    by_key[face_key(face.nodes, face.nodes[3] < 0 ? 3 : 4)].push_back(p);
  }
  const auto visit = [&](const FaceKey& key, const Owner& owner) {
    const auto it = by_key.find(key);
    if (it == by_key.end()) return;
    for (const std::size_t p : it->second) {
      Pending& entry = pending[p];
      if (entry.owner) {
        const RawFace& face = faces_[entry.face];
        fail(
            fmt::format("surface element {} (node tags {}) of the physical surface '{}' lies "
                        "inside the solid, between two elements: the '{}' faces must be on "
                        "the boundary; take interior surfaces out of the group",
                        face.tag, face_tags(face), entry.set, entry.set));
      }
      entry.owner = owner;
    }
  };
  for (std::size_t e = 0; e < hexes_.size(); ++e) {
    for (int f = 0; f < 6; ++f) {
      FaceKey key{};
      for (std::size_t k = 0; k < 4; ++k) key[k] = hexes_[e][kHexFaces[f][k]];
      visit(face_key(key, 4), {true, e, f});
    }
  }
  for (std::size_t e = 0; e < tets_.size(); ++e) {
    for (int f = 0; f < 4; ++f) {
      FaceKey key{-1, -1, -1, -1};
      for (std::size_t k = 0; k < 3; ++k) key[k] = tets_[e][kTetFaces[f][k]];
      visit(face_key(key, 3), {false, e, f});
    }
  }

  for (auto& [set, size] : set_sizes) mesh.face_sets[set].reserve(size);
  for (const Pending& entry : pending) {
    const RawFace& raw = faces_[entry.face];
    const std::size_t corners = raw.nodes[3] < 0 ? 3 : 4;
    if (!entry.owner) {
      fail(
          fmt::format("surface element {} (a {}, node tags {}) of the physical surface '{}' is not "
                      "a face of any {}: the surface mesh does not match the volume mesh; "
                      "mesh surfaces and volumes together and export them in one file",
                      raw.tag, corners == 3 ? "triangle" : "quadrangle", face_tags(raw), entry.set,
                      corners == 3 ? "tetrahedron" : "hexahedron"));
    }
    std::array<Index, 4> outward{-1, -1, -1, -1};
    const Owner& owner = *entry.owner;
    for (std::size_t k = 0; k < corners; ++k) {
      outward[k] = owner.hex ? hexes_[owner.element][kHexFaces[owner.local_face][k]]
                             : tets_[owner.element][kTetFaces[owner.local_face][k]];
    }
    Face face;
    face.nodes = raw.nodes;
    if (!orient(face.nodes, outward, corners)) {
      fail(
          fmt::format("quadrangle {} (node tags {}) of the physical surface '{}' does not list its "
                      "nodes around its edges (a crossed quadrangle): export the mesh again",
                      raw.tag, face_tags(raw), entry.set));
    }
    mesh.face_sets[entry.set].push_back(face);
  }
}

}  // namespace millsim::geometry::gmsh
