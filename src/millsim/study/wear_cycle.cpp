#include "millsim/study/wear_cycle.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "millsim/analysis/liner_wear.hpp"
#include "millsim/core/error.hpp"
#include "millsim/geometry/mill_geometry.hpp"
#include "millsim/geometry/stl.hpp"
#include "millsim/geometry/worn_surface.hpp"

namespace millsim::study {

namespace {

// Appends `part` to `mesh`, its nodes renumbered after mesh's.
void append(geometry::TriangleMesh& mesh, const geometry::TriangleMesh& part) {
  const Index base = static_cast<Index>(mesh.nodes_m.size());
  mesh.nodes_m.insert(mesh.nodes_m.end(), part.nodes_m.begin(), part.nodes_m.end());
  for (const auto& t : part.triangles)
    mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

// The triangles of each lifter bar (by angle from +x) and those of the shell.
struct LinerParts {
  std::vector<Index> shell;
  std::vector<std::vector<Index>> bars;
};

LinerParts liner_parts(const geometry::TriangleMesh& liner) {
  LinerParts p;
  const std::vector<int> bar = analysis::lifter_of_triangles(liner, false);
  for (std::size_t t = 0; t < bar.size(); ++t) {
    if (bar[t] < 0) {
      p.shell.push_back(static_cast<Index>(t));
      continue;
    }
    if (static_cast<std::size_t>(bar[t]) >= p.bars.size()) p.bars.resize(bar[t] + 1);
    p.bars[bar[t]].push_back(static_cast<Index>(t));
  }
  return p;
}

// Node depths of a part of the liner, acceleration × the area-weighted mean of its triangles'.
std::vector<double> part_node_depths(const geometry::TriangleMesh& part,
                                     std::span<const Index> triangles,
                                     std::span<const double> triangle_depth_m,
                                     double acceleration) {
  std::vector<double> depth;
  for (Index t : triangles) depth.push_back(triangle_depth_m[t]);
  std::vector<double> nodes = geometry::node_depths(part, depth);
  for (double& d : nodes) d *= acceleration;
  return nodes;
}

}  // namespace

geometry::TriangleMesh initial_liner(const sim::Scenario& s) {
  geometry::TriangleMesh liner;
  if (!s.liner_stl.empty()) {
    liner = geometry::read_stl(s.liner_stl, s.liner_stl_unit_m);
  } else {
    const geometry::MillMeshes m = geometry::build_drum(s.drum);
    liner = m.shell;
    append(liner, m.lifters);
  }
  liner.name = "liner";
  return liner;
}

std::vector<double> liner_depths(const std::string& path, const geometry::TriangleMesh& liner) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{}: cannot be read (the cycle's run wrote no wear map)", path));
  std::vector<double> depth(liner.triangles.size(), 0.0);
  std::size_t found = 0;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cell;
    std::stringstream row(line);
    for (std::string c; std::getline(row, c, ',');) cell.push_back(c);
    if (cell.size() != 12 || cell[0] != "liner") continue;
    const std::size_t t = std::stoul(cell[2]);
    if (t >= depth.size())
      throw Error(fmt::format("{}: liner triangle {}, the liner has {}", path, t, depth.size()));
    depth[t] = std::stod(cell[11]);
    ++found;
  }
  if (found != depth.size())
    throw Error(fmt::format("{}: {} liner triangles, the liner has {}", path, found, depth.size()));
  return depth;
}

std::vector<geometry::LifterShape> liner_lifters(const geometry::TriangleMesh& liner,
                                                 double shell_radius_m) {
  std::vector<geometry::LifterShape> shapes;
  const LinerParts parts = liner_parts(liner);
  for (std::size_t k = 0; k < parts.bars.size(); ++k) {
    shapes.push_back(
        geometry::lifter_shape(geometry::submesh(liner, parts.bars[k]), shell_radius_m));
    shapes.back().component = k;
  }
  return shapes;
}

WornLiner wear_liner(const geometry::TriangleMesh& liner, std::span<const double> triangle_depth_m,
                     const WearStep& step) {
  if (triangle_depth_m.size() != liner.triangles.size())
    throw InputError("triangle_depth_m", std::to_string(triangle_depth_m.size()) + " depths",
                     std::to_string(liner.triangles.size()) + ", one per liner triangle");
  const LinerParts parts = liner_parts(liner);
  WornLiner out;
  out.liner.name = liner.name;

  const geometry::TriangleMesh shell = geometry::submesh(liner, parts.shell);
  const geometry::WornSurface worn_shell = geometry::recede(
      shell, part_node_depths(shell, parts.shell, triangle_depth_m, step.acceleration), {});
  append(out.liner, worn_shell.mesh);
  out.max_depth_m = worn_shell.max_node_move_m;

  geometry::RecedeOptions bar_options;
  bar_options.kind = geometry::WornMeshKind::lifter_bars;
  bar_options.shell_radius_m = step.shell_radius_m;
  bar_options.min_height_m = step.min_lifter_height_m;
  for (std::size_t k = 0; k < parts.bars.size(); ++k) {
    const geometry::TriangleMesh bar = geometry::submesh(liner, parts.bars[k]);
    const std::vector<double> depth =
        part_node_depths(bar, parts.bars[k], triangle_depth_m, step.acceleration);
    const double height = step.lifter_height_m;
    const double deepest = *std::max_element(depth.begin(), depth.end());
    if (deepest > step.max_lifter_fraction * height)
      throw InputError(
          "--acceleration", fmt::format("{}", step.acceleration),
          fmt::format("at most {:.4g}: with it lifter {} would lose {:.2f} mm of the lifters' "
                      "{:.2f} mm height in one cycle, more than "
                      "wear.max_lifter_fraction_per_cycle = {}",
                      step.acceleration * step.max_lifter_fraction * height / deepest, k,
                      1e3 * deepest, 1e3 * height, step.max_lifter_fraction));
    const geometry::WornSurface worn = geometry::recede(bar, depth, bar_options);
    out.max_depth_m = std::max(out.max_depth_m, worn.max_node_move_m);
    // A bar that still stands after the step but turns a triangle over has not worn through: the
    // step is too large for its triangles.
    const double standing_m = geometry::lifter_shape(bar, step.shell_radius_m).height_m - deepest;
    if (!worn.removed.empty() && standing_m > step.min_lifter_height_m)
      throw InputError("--acceleration", fmt::format("{}", step.acceleration),
                       fmt::format("a smaller one: lifter {} would keep {:.1f} mm of height but {} "
                                   "(the step is too large for its triangles)",
                                   k, 1e3 * standing_m, worn.removed.front().reason));
    if (!worn.removed.empty()) {
      out.removed.push_back(
          fmt::format("lifter {} is worn through and removed: {}", k, worn.removed.front().reason));
      continue;
    }
    append(out.liner, worn.mesh);
  }
  return out;
}

}  // namespace millsim::study
