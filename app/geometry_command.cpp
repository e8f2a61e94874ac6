// millsim geometry: the scenario's rigid mill surfaces as binary STL files (mill frame, metres).
#include <fmt/format.h>
#include <filesystem>

#include "commands.hpp"
#include "millsim/core/error.hpp"
#include "millsim/geometry/stl.hpp"
#include "millsim/sim/simulation.hpp"

namespace millsim::app {

CLI::App* add_geometry(CLI::App& app, GeometryArgs& args) {
  auto* geometry = app.add_subcommand(
      "geometry", "Write the scenario's mill surfaces as binary STL files (in metres, mill frame)");
  geometry->add_option("case", args.case_file, "Scenario file (TOML)")->required();
  geometry->add_option("--out", args.out_dir, "Folder for the STL files")->required();
  geometry->add_option("--set", args.sets, "Override a scenario key: --set key=value (repeatable)");
  return geometry;
}

int run_geometry(const GeometryArgs& args) {
  const config::Config cfg = config::load_config(args.case_file, args.sets);
  const sim::Simulation simulation(load_scenario(cfg, 0, args.out_dir));
  std::filesystem::create_directories(args.out_dir);
  if (!simulation.has_dem())
    throw InputError("--geometry", "(no balls)",
                     "a scenario with a charge: the rigid walls are built for the balls");
  for (const auto& mesh : simulation.dem().walls_body_frame()) {
    const auto path = std::filesystem::path(args.out_dir) / fmt::format("{}.stl", mesh.name);
    geometry::write_stl_binary(mesh, path);
    fmt::print("{} ({} triangles)\n", path.string(), mesh.triangles.size());
  }
  return kExitOk;
}

}  // namespace millsim::app
