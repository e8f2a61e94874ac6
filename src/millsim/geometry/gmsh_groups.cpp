// The physical groups of a Gmsh file as the mill reads them: the volumes "lining", "lifters" and
// "lifter_<k>" give the elements' regions, the surfaces "driven" and "contact" the face sets.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <system_error>

#include "millsim/core/error.hpp"
#include "millsim/geometry/gmsh_parser.hpp"

namespace millsim::geometry::gmsh {

namespace {

// Largest lifter number accepted in "lifter_<k>".
constexpr int kMaxLifterNumber = 1'000'000;

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

std::string Parser::describe_groups(const std::vector<int>& physicals, int dim) const {
  std::vector<std::string> parts;
  for (const int p : physicals) {
    const auto it = names_.find({dim, p});
    parts.push_back(it == names_.end() ? fmt::format("physical {} (unnamed)", p)
                                       : fmt::format("'{}' (physical {})", it->second, p));
  }
  return parts.empty() ? std::string("none") : fmt::format("{}", fmt::join(parts, ", "));
}

std::string Parser::all_groups() const {
  std::vector<std::string> parts;
  for (const auto& [key, name] : names_) {
    parts.push_back(fmt::format("'{}' ({})", name, kDimensionNames[key.first]));
  }
  return parts.empty() ? std::string("the file names no physical groups")
                       : fmt::format("physical groups in the file: {}", fmt::join(parts, ", "));
}

const std::vector<int>* Parser::physicals_of(int dim, int entity) const {
  const auto it = entities_.find({dim, entity});
  return it == entities_.end() ? nullptr : &it->second;
}

std::optional<VolumeRole> Parser::role_of(const std::string& name) {
  const std::string key = lower(name);
  if (key == "lining") return VolumeRole{Region::lining, -1, name};
  if (key == "lifters") return VolumeRole{Region::lifter, 0, name};
  std::string_view rest = key;
  if (!rest.starts_with("lifter")) return std::nullopt;
  rest.remove_prefix(6);
  if (rest.starts_with('_')) rest.remove_prefix(1);
  int number = -1;
  const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), number);
  if (rest.empty() || ec != std::errc() || end != rest.data() + rest.size() || number < 0 ||
      number > kMaxLifterNumber) {
    return std::nullopt;
  }
  return VolumeRole{Region::lifter, number, name};
}

VolumeRole Parser::volume_role(const Block& block) const {
  const std::string where = fmt::format("volume entity {}", block.entity);
  const std::string accepted =
      "put every volume in one physical volume named 'lining', 'lifters' or 'lifter_<k>' "
      "(Physical Volume(\"lining\") = {...} in Gmsh)";
  if (!seen_entities_) {
    fail(
        fmt::format("the 3-D elements of {} cannot be given a region: the file has no "
                    "$Entities section, which tells the physical groups in MSH 4.1 (export "
                    "it again with Gmsh 4: gmsh -format msh41)",
                    where));
  }
  const std::vector<int>* physicals = physicals_of(3, block.entity);
  if (!physicals) {
    fail(
        fmt::format("the 3-D elements of {} (element block at {}) belong to an entity that "
                    "$Entities does not list: export the mesh again unpartitioned",
                    where, in_.location(block.at)));
  }
  std::optional<VolumeRole> role;
  for (const int p : *physicals) {
    const auto it = names_.find({3, p});
    if (it == names_.end()) continue;
    const auto r = role_of(it->second);
    if (!r) continue;
    if (role && (role->region != r->region || role->lifter != r->lifter)) {
      fail(fmt::format("{} is in two physical volumes, '{}' and '{}': {}", where, role->group,
                       r->group, accepted));
    }
    role = r;
  }
  if (!role) {
    fail(
        fmt::format("the 3-D elements of {} are in no physical volume named 'lining', "
                    "'lifters' or 'lifter_<k>' (its physical groups: {}; {}): {}",
                    where, describe_groups(*physicals, 3), all_groups(), accepted));
  }
  return *role;
}

std::vector<std::string> Parser::face_sets_of(const Block& block) const {
  std::vector<std::string> sets;
  const std::vector<int>* physicals = physicals_of(2, block.entity);
  if (!physicals) return sets;
  for (const int p : *physicals) {
    const auto it = names_.find({2, p});
    if (it == names_.end()) continue;
    const std::string key = lower(it->second);
    if ((key == kDrivenSet || key == kContactSet) &&
        std::find(sets.begin(), sets.end(), key) == sets.end()) {
      sets.push_back(key);
    }
  }
  return sets;
}

bool Parser::has_surface_group(const std::string& set) const {
  return std::any_of(names_.begin(), names_.end(), [&](const auto& entry) {
    return entry.first.first == 2 && lower(entry.second) == set;
  });
}

}  // namespace millsim::geometry::gmsh
