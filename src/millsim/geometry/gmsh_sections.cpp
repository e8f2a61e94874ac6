// The sections of a Gmsh MSH 4.1 file: $MeshFormat, $PhysicalNames, $Entities and $Nodes, and
// the loop over sections that skips the unknown ones. Every count read from the file is checked
// against the bytes left before anything is allocated from it, and every binary read against the
// end of the data, so a hostile file gives a clear millsim::Error, never a crash, a huge
// allocation or a hang.
#include <fmt/format.h>

#include <charconv>
#include <system_error>

#include "millsim/core/error.hpp"
#include "millsim/core/text.hpp"
#include "millsim/geometry/gmsh_parser.hpp"

namespace millsim::geometry::gmsh {

namespace {

constexpr std::string_view kSupportedVersion = "4.1";
// Gmsh limits physical names to 127 characters; longer ones mean a broken file.
constexpr std::size_t kMaxPhysicalNameChars = 255;

}  // namespace

GmshMesh Parser::parse() {
  parse_format();
  for (;;) {
    in_.skip_space();
    if (in_.at_end()) break;
    const std::string_view header = in_.line();
    const std::size_t at = in_.last();
    if (header.size() < 2 || header.front() != '$') {
      in_.fail_at(at, fmt::format("expected a section header such as $Nodes or $Elements, "
                                  "found {}",
                                  quote(header)));
    }
    const std::string_view name = header.substr(1);
    if (name.starts_with("End")) {
      in_.fail_at(at, fmt::format("found {} outside the section it ends", quote(header)));
    }
    if (name == "MeshFormat") {
      in_.fail_at(at, "a second $MeshFormat section: one file holds one mesh");
    } else if (name == "PhysicalNames") {
      once(seen_names_, name, at);
      parse_physical_names();
    } else if (name == "Entities") {
      once(seen_entities_, name, at);
      parse_entities();
    } else if (name == "Nodes") {
      once(seen_nodes_, name, at);
      parse_nodes();
    } else if (name == "Elements") {
      once(seen_elements_, name, at);
      if (!seen_nodes_) {
        in_.fail_at(at,
                    "$Elements comes before $Nodes: MSH 4.1 lists the nodes first (export "
                    "the mesh again with Gmsh)");
      }
      parse_elements();
    } else {
      skip_section(name, at);
    }
  }
  return build();
}

[[noreturn]] void Parser::fail(std::string_view what) const {
  throw Error(fmt::format("Gmsh file '{}': {}", source_, what));
}

void Parser::once(bool& seen, std::string_view name, std::size_t at) {
  if (seen) in_.fail_at(at, fmt::format("a second ${} section: one file holds one mesh", name));
  seen = true;
}

void Parser::expect_end(std::string_view name) {
  in_.skip_space();
  const std::size_t at = in_.pos();
  if (in_.at_end()) {
    in_.fail_at(at,
                fmt::format("the file ends inside ${} (no $End{}): truncated file?", name, name));
  }
  const std::string_view text = in_.line();
  if (text != fmt::format("$End{}", name)) {
    in_.fail_at(at, fmt::format("expected '$End{}' after the data its counts announce, found {}: "
                                "the counts and the data of ${} disagree",
                                name, quote(text), name));
  }
}

void Parser::skip_section(std::string_view name, std::size_t at) {
  const std::string marker = fmt::format("$End{}", name);
  const std::string_view bytes = in_.bytes();
  std::size_t from = in_.pos();
  for (;;) {
    const std::size_t found = bytes.find(marker, from);
    if (found == std::string_view::npos) {
      in_.fail_at(at, fmt::format("section ${} has no {}: truncated file?", name, marker));
    }
    const std::size_t after = found + marker.size();
    if ((found == 0 || bytes[found - 1] == '\n') &&
        (after == bytes.size() || is_space(bytes[after]))) {
      in_.seek(after);
      (void)in_.line();
      return;
    }
    from = found + 1;
  }
}

void Parser::parse_format() {
  if (in_.bytes().starts_with("\xEF\xBB\xBF")) in_.seek(3);
  in_.skip_space();
  if (in_.at_end()) in_.fail("the file is empty: expected a Gmsh MSH file");
  const std::string_view header = in_.line();
  if (header != "$MeshFormat") {
    in_.fail_at(in_.last(), fmt::format("expected '$MeshFormat', found {}: not a Gmsh MSH file",
                                        quote(header)));
  }
  in_.skip_space();
  const std::string_view text = in_.line();
  const std::size_t at = in_.last();
  std::vector<std::string_view> words;
  for (std::size_t i = 0; i < text.size();) {
    while (i < text.size() && is_space(text[i])) ++i;
    const std::size_t start = i;
    while (i < text.size() && !is_space(text[i])) ++i;
    if (i > start) words.push_back(text.substr(start, i - start));
  }
  if (words.empty()) in_.fail_at(at, "expected 'version file-type data-size' (4.1 0 8)");
  const std::string_view version = words[0];
  if (version != kSupportedVersion) {
    double number = 0.0;
    const auto [end, ec] = std::from_chars(version.data(), version.data() + version.size(), number);
    if (ec == std::errc() && end == version.data() + version.size()) {
      in_.fail_at(at, fmt::format("MSH {} is not supported: export as MSH 4.1 (gmsh -format "
                                  "msh41)",
                                  version));
    }
    in_.fail_at(at, fmt::format("expected the MSH version (4.1), found {}", quote(version)));
  }
  if (words.size() != 3) {
    in_.fail_at(
        at, fmt::format("expected 'version file-type data-size' (4.1 0 8), found {}", quote(text)));
  }
  const bool binary = words[1] == "1";
  if (!binary && words[1] != "0") {
    in_.fail_at(at, fmt::format("expected the file type 0 (ASCII) or 1 (binary), found {}",
                                quote(words[1])));
  }
  binary_ = binary;
  in_.set_binary_file(binary);
  if (binary) {
    if (words[2] != "8") {
      in_.fail_at(at, fmt::format("binary MSH with data size {} is not supported (millsim reads "
                                  "binary files with 8-byte size_t, as 64-bit Gmsh writes "
                                  "them): export in ASCII (gmsh without -bin)",
                                  quote(words[2])));
    }
    const std::size_t word_at = in_.pos();
    const auto one = in_.raw4("the byte-order integer of $MeshFormat");
    if (one == std::array<unsigned char, 4>{0, 0, 0, 1}) {
      in_.fail_at(word_at,
                  "big-endian binary MSH is not supported: export in ASCII (gmsh "
                  "without -bin) or on a little-endian machine");
    }
    if (one != std::array<unsigned char, 4>{1, 0, 0, 0}) {
      in_.fail_at(word_at, fmt::format("expected the integer 1 in binary (4 bytes telling the byte "
                                       "order), found bytes {:02x} {:02x} {:02x} {:02x}",
                                       one[0], one[1], one[2], one[3]));
    }
  }
  expect_end("MeshFormat");
}

void Parser::parse_physical_names() {
  // Text even in binary files.
  in_.set_binary_numbers(false);
  const std::uint64_t count = in_.size("numPhysicalNames");
  in_.check_count(count, 3 * kAsciiNumberBytes, 3 * kAsciiNumberBytes, "numPhysicalNames");
  for (std::uint64_t i = 0; i < count; ++i) {
    const int dim = in_.integer("the dimension of a physical name");
    if (dim < 0 || dim > 3) {
      in_.fail_at(in_.last(),
                  fmt::format("physical name dimension {}: expected 0, 1, 2 or 3", dim));
    }
    const int tag = in_.integer("the tag of a physical name");
    const std::string_view name = in_.quoted("a physical name");
    if (name.size() > kMaxPhysicalNameChars) {
      in_.fail_at(in_.last(), fmt::format("physical name {} is longer than {} characters",
                                          quote(name), kMaxPhysicalNameChars));
    }
    if (!names_.emplace(std::pair{dim, tag}, std::string(name)).second) {
      in_.fail_at(in_.last(),
                  fmt::format("physical group {} of dimension {} is named twice", tag, dim));
    }
  }
  expect_end("PhysicalNames");
  in_.set_binary_numbers(binary_);
}

void Parser::parse_entities() {
  in_.set_binary_numbers(binary_);
  constexpr std::array<std::string_view, 4> count_names = {"numPoints", "numCurves", "numSurfaces",
                                                           "numVolumes"};
  std::array<std::uint64_t, 4> counts{};
  for (int dim = 0; dim < 4; ++dim) counts[dim] = in_.size(count_names[dim]);
  for (int dim = 0; dim < 4; ++dim) {
    // tag, 3 (point) or 6 (bounding box) doubles, numPhysicalTags and numBounding...
    const std::size_t reals = dim == 0 ? 3 : 6;
    const std::size_t sizes = dim == 0 ? 1 : 2;
    in_.check_count(counts[dim], (1 + reals + sizes) * kAsciiNumberBytes,
                    kBinaryIntBytes + reals * kBinaryRealBytes + sizes * kBinarySizeBytes,
                    count_names[dim]);
    for (std::uint64_t i = 0; i < counts[dim]; ++i) {
      const int tag = in_.integer(fmt::format("the tag of a {} entity", kDimensionNames[dim]));
      const std::size_t tag_at = in_.last();
      for (std::size_t k = 0; k < reals; ++k) (void)in_.real("an entity coordinate");
      const std::uint64_t physical_count = in_.size("numPhysicalTags");
      in_.check_count(physical_count, kAsciiNumberBytes, kBinaryIntBytes, "numPhysicalTags");
      std::vector<int> physicals(static_cast<std::size_t>(physical_count));
      for (int& p : physicals) p = in_.integer("a physical tag");
      if (dim > 0) {
        const std::uint64_t bounding = in_.size("the number of bounding entities");
        in_.check_count(bounding, kAsciiNumberBytes, kBinaryIntBytes,
                        "the number of bounding entities");
        for (std::uint64_t k = 0; k < bounding; ++k) (void)in_.integer("a bounding entity tag");
      }
      if (!entities_.emplace(std::pair{dim, tag}, std::move(physicals)).second) {
        in_.fail_at(tag_at, fmt::format("{} entity {} is listed twice in $Entities",
                                        kDimensionNames[dim], tag));
      }
    }
  }
  expect_end("Entities");
}

void Parser::check_entries(std::uint64_t count, std::string_view what) const {
  if (count > kMaxGmshEntries) {
    in_.fail_at(in_.last(), fmt::format("{} = {} is more than millsim reads ({})", what, count,
                                        kMaxGmshEntries));
  }
}

void Parser::parse_nodes() {
  in_.set_binary_numbers(binary_);
  const std::uint64_t block_count = in_.size("numEntityBlocks");
  in_.check_count(block_count, 4 * kAsciiNumberBytes, 3 * kBinaryIntBytes + kBinarySizeBytes,
                  "numEntityBlocks");
  const std::uint64_t node_count = in_.size("numNodes");
  check_entries(node_count, "numNodes");
  // A node is at least a tag and three coordinates.
  in_.check_count(node_count, 4 * kAsciiNumberBytes, kBinarySizeBytes + 3 * kBinaryRealBytes,
                  "numNodes");
  (void)in_.size("minNodeTag");
  (void)in_.size("maxNodeTag");
  nodes_m_.reserve(static_cast<std::size_t>(node_count));
  node_tags_.reserve(static_cast<std::size_t>(node_count));
  node_index_.reserve(static_cast<std::size_t>(node_count));
  for (std::uint64_t b = 0; b < block_count; ++b) {
    const int dim = in_.integer("entityDim");
    if (dim < 0 || dim > 3) {
      in_.fail_at(in_.last(), fmt::format("entityDim = {}: expected 0, 1, 2 or 3", dim));
    }
    (void)in_.integer("entityTag");
    const int parametric = in_.integer("parametric");
    if (parametric != 0 && parametric != 1) {
      in_.fail_at(in_.last(), fmt::format("parametric = {}: expected 0 or 1", parametric));
    }
    const std::uint64_t count = in_.size("numNodesInBlock");
    const std::size_t extra = parametric == 1 ? static_cast<std::size_t>(dim) : 0;
    in_.check_count(count, (4 + extra) * kAsciiNumberBytes,
                    kBinarySizeBytes + (3 + extra) * kBinaryRealBytes, "numNodesInBlock");
    if (count > node_count - nodes_m_.size()) {
      in_.fail_at(in_.last(),
                  fmt::format("the node blocks hold more nodes than numNodes = {}", node_count));
    }
    const std::size_t first = nodes_m_.size();
    for (std::uint64_t i = 0; i < count; ++i) {
      const std::uint64_t tag = in_.size("a node tag");
      const auto index = static_cast<Index>(node_tags_.size());
      if (!node_index_.emplace(tag, index).second) {
        in_.fail_at(in_.last(), fmt::format("node tag {} appears twice in $Nodes", tag));
      }
      node_tags_.push_back(tag);
    }
    for (std::uint64_t i = 0; i < count; ++i) {
      Vec3 x;
      for (int k = 0; k < 3; ++k) x[k] = in_.real("a node coordinate");
      const std::size_t at = in_.last();
      for (std::size_t k = 0; k < extra; ++k) (void)in_.real("a parametric coordinate");
      x *= unit_m_;
      if (!x.allFinite()) {
        in_.fail_at(at, fmt::format("node tag {} has a non-finite coordinate ({}, {}, {}) m: fix "
                                    "the node in the mesher",
                                    node_tags_[first + i], x.x(), x.y(), x.z()));
      }
      nodes_m_.push_back(x);
    }
  }
  if (nodes_m_.size() != node_count) {
    in_.fail_at(in_.pos(), fmt::format("numNodes = {}, but the node blocks hold {}", node_count,
                                       nodes_m_.size()));
  }
  expect_end("Nodes");
}

}  // namespace millsim::geometry::gmsh
