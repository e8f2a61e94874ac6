// millsim wear-cycle: the liner over its life. Each cycle simulates the scenario on the liner of
// its start, then recedes the liner by --acceleration times the depth the cycle wore off it
// (study/wear_cycle.hpp). Cycles already done in the folder are kept: an interrupted series
// continues where it stopped.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "millsim/core/error.hpp"
#include "millsim/geometry/stl.hpp"
#include "millsim/io/files.hpp"
#include "millsim/io/json_file.hpp"
#include "millsim/io/vtk.hpp"
#include "millsim/sim/scenario_keys.hpp"
#include "millsim/sim/simulation.hpp"
#include "millsim/study/wear_cycle.hpp"
#include "progress.hpp"
#include "stop_signal.hpp"

namespace millsim::app {

namespace fs = std::filesystem;

namespace {

// A worn-through bar: one that has lost this share of the unworn lifters' height.
constexpr double kWornThroughFraction = 0.9;

fs::path cycle_dir(const fs::path& out, int k) {
  return out / fmt::format("cycle_{:02}", k);
}

bool completed(const fs::path& dir) {
  const fs::path summary = dir / "summary.json";
  return fs::exists(summary) && io::read_json(summary).value("completed", false);
}

// The series' settings, kept in the folder: a continued series must use the same ones.
void check_manifest(const fs::path& out, const WearCycleArgs& args) {
  const nlohmann::json now = {{"case", fs::absolute(args.case_file).string()},
                              {"acceleration", args.acceleration},
                              {"sets", args.sets}};
  const fs::path path = out / "wear_cycle.json";
  // The acceleration matters once a liner has been worn with it: a refused one may be changed.
  const bool worn = fs::exists(cycle_dir(out, 1) / "liner.stl");
  if (fs::exists(path)) {
    const nlohmann::json before = io::read_json(path);
    for (const char* key : {"case", "acceleration", "sets"})
      if (before.value(key, nlohmann::json()) != now[key] &&
          (worn || key != std::string("acceleration")))
        throw InputError(key == std::string("acceleration") ? "--acceleration" : key,
                         now[key].dump(),
                         fmt::format("{} as the cycles already in {} were run with (or another "
                                     "--out)",
                                     before.value(key, nlohmann::json()).dump(), out.string()));
  }
  io::write_file_atomic(path, now.dump(2) + "\n");
}

// Runs one cycle's scenario into its folder; false when a signal stopped it.
bool run_cycle(const WearCycleArgs& args, const fs::path& dir, int k) {
  std::vector<std::string> sets = args.sets;
  sets.push_back(fmt::format("mill.liner_stl=\"{}\"", fs::absolute(dir / "liner.stl").string()));
  sets.push_back("mill.liner_stl_unit_m=1.0");
  sim::Simulation simulation(
      load_scenario(config::load_config(args.case_file, sets), args.threads, dir.string()));
  if (!args.quiet) fmt::print(stderr, "cycle {}: {}\n", k, dir.string());
  sim::RunOptions options;
  options.out_dir = dir;
  options.progress = !args.quiet;
  options.report = RunDisplay(simulation.scenario().output.progress_interval_s);
  options.stop_requested = &stop_requested();
  return simulation.run(options).value("completed", false);
}

// cycles.csv (every cycle run to its end), lifter_profiles.csv and the liner's VTK series (every
// liner written), in cycle order.
void write_tables(const fs::path& out, double acceleration, double shell_radius_m) {
  std::string cycles =
      "cycle,life_h,torque_mean_Nm,torque_mean_se_Nm,torque_std_Nm,power_net_W,power_net_se_W,"
      "wear_volume_m3,"
      "lifter_wear_rate_max_mm_per_1000h,lifters\n";
  std::string profiles =
      "cycle,life_h,lifter,centre_angle_deg,height_m,leading_face_angle_deg,"
      "trailing_face_angle_deg,top_width_m\n";
  std::vector<io::PvdEntry> frames;
  // A bar keeps the number of the unworn bar nearest its centre (wear may remove some).
  const auto unworn =
      study::liner_lifters(geometry::read_stl(cycle_dir(out, 0) / "liner.stl"), shell_radius_m);
  const auto bar_number = [&](double centre_deg) {
    std::size_t best = 0;
    double best_gap = 360.0;
    for (std::size_t i = 0; i < unworn.size(); ++i) {
      const double gap = std::abs(std::remainder(centre_deg - unworn[i].centre_angle_deg, 360.0));
      if (gap < best_gap) {
        best_gap = gap;
        best = i;
      }
    }
    return best;
  };
  double life_h = 0.0;
  for (int k = 0; fs::exists(cycle_dir(out, k) / "liner.stl"); ++k) {
    const fs::path dir = cycle_dir(out, k);
    const geometry::TriangleMesh liner = geometry::read_stl(dir / "liner.stl");
    const auto lifters = study::liner_lifters(liner, shell_radius_m);
    for (const geometry::LifterShape& l : lifters)
      profiles += fmt::format("{},{:.6g},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", k, life_h,
                              bar_number(l.centre_angle_deg), l.centre_angle_deg, l.height_m,
                              l.leading_face_angle_deg, l.trailing_face_angle_deg, l.top_width_m);
    std::vector<double> depth(liner.triangles.size(), 0.0);
    double window_s = 0.0;
    if (completed(dir)) {
      const nlohmann::json s = io::read_json(dir / "summary.json");
      window_s = s.value("wear_window_s", 0.0);
      // The standard errors are empty where the window held fewer than two lifter passages.
      const auto se = [&](const char* key) {
        return s.contains(key) && s[key].is_number() ? fmt::format("{:.9g}", s[key].get<double>())
                                                     : std::string();
      };
      cycles += fmt::format("{},{:.6g},{:.9g},{},{:.9g},{:.9g},{},{:.9g},{:.9g},{}\n", k, life_h,
                            s.value("torque_mean_Nm", 0.0), se("torque_mean_se_Nm"),
                            s.value("torque_std_Nm", 0.0), s.value("power_net_W", 0.0),
                            se("power_net_se_W"), s.value("wear_volume_m3", 0.0),
                            s.value("liner_wear_rate_max_mm_per_1000h", 0.0), lifters.size());
      depth = study::liner_depths((dir / "wear_map.csv").string(), liner);
      for (double& d : depth) d *= acceleration;
    }
    const std::string frame = fmt::format("frames/liner_{:02}.vtp", k);
    io::write_vtp_surface(out / frame, liner.nodes_m, liner.triangles, {}, {},
                          {{"cycle_wear_depth_m", depth}});
    frames.push_back({life_h, frame, "liner"});
    life_h += acceleration * window_s / 3600.0;
  }
  io::write_file_atomic(out / "cycles.csv", cycles);
  io::write_file_atomic(out / "lifter_profiles.csv", profiles);
  io::PvdSeries(out / "liner_life.pvd", frames).write();
}

void plot(const fs::path& out) {
  const std::string script = std::string(MILLSIM_TOOLS_DIR) + "/plot_wear.py";
  if (!fs::exists(script) || !fs::exists("/usr/bin/python3")) {
    std::cerr << "millsim: plots skipped (" << script << " or /usr/bin/python3 not found)\n";
    return;
  }
  std::fflush(stdout);
  if (std::system(("/usr/bin/python3 '" + script + "' '" + out.string() + "'").c_str()) != 0)
    std::cerr << "millsim: plotting failed (see above); the tables are written\n";
}

}  // namespace

CLI::App* add_wear_cycle(CLI::App& app, WearCycleArgs& args) {
  auto* cmd = app.add_subcommand(
      "wear-cycle",
      "Liner life: simulate, recede the liner by --acceleration times the wear, simulate again "
      "(continues the cycles already in the folder)");
  cmd->add_option("case", args.case_file, "Scenario file (TOML) with a [wear] law")->required();
  cmd->add_option("--cycles", args.cycles, "Number of cycles")
      ->required()
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--acceleration", args.acceleration,
                  "Factor on each cycle's wear depth before the liner is moved: the cycle stands "
                  "for acceleration × its averaging window of operation")
      ->required()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out", args.out_dir, "Folder of the cycles (default: runs/<case name>-wear)");
  cmd->add_option("--threads", args.threads, "OpenMP threads (default: run.threads, or all cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--set", args.sets, "Override a scenario key: --set key=value (repeatable)");
  cmd->add_flag("--no-plots", args.no_plots, "Do not run tools/plot_wear.py");
  cmd->add_flag("--quiet", args.quiet, "No progress output");
  return cmd;
}

int run_wear_cycle(WearCycleArgs args) try {
  install_stop_handlers();
  const sim::Scenario base =
      load_scenario(config::load_config(args.case_file, args.sets), args.threads, "");
  if (!base.wear.on())
    throw InputError("wear.model", "\"none\"",
                     "\"archard\" or \"finnie\": the cycles need a wear law");
  if (base.structure.fe)
    throw InputError("structure.fe", "true",
                     "false: wear-cycle recedes the rigid liner; the FE lining is not moved");
  const fs::path out =
      args.out_dir.empty() ? fs::path("runs") / (base.name + "-wear") : fs::path(args.out_dir);
  fs::create_directories(out / "frames");
  check_manifest(out, args);
  const double R = base.mill_radius_m();
  const geometry::TriangleMesh unworn = study::initial_liner(base);
  if (!fs::exists(cycle_dir(out, 0) / "liner.stl")) {
    fs::create_directories(cycle_dir(out, 0));
    geometry::write_stl_ascii(unworn, cycle_dir(out, 0) / "liner.stl");
  }
  const auto bars = study::liner_lifters(unworn, R);
  if (bars.empty()) throw InputError("mill.lifters.count", "0", "at least one lifter bar to wear");
  double height = 0.0;
  for (const auto& b : bars) height += b.height_m / static_cast<double>(bars.size());
  const study::WearStep step{args.acceleration, R, height, base.wear_max_lifter_fraction,
                             (1.0 - kWornThroughFraction) * height};

  int done = 0;
  for (int k = 0; k < args.cycles; ++k, done = k) {
    const fs::path dir = cycle_dir(out, k), next = cycle_dir(out, k + 1);
    if (completed(dir) && fs::exists(next / "liner.stl")) {
      if (!args.quiet) fmt::print(stderr, "cycle {}: done, kept\n", k);
      continue;
    }
    if (!completed(dir) && !run_cycle(args, dir, k)) {
      write_tables(out, args.acceleration, R);
      std::cerr << "millsim: interrupted in cycle " << k << "; run the same command to continue\n";
      return kExitInterrupted;
    }
    const geometry::TriangleMesh liner = geometry::read_stl(dir / "liner.stl");
    study::WornLiner worn;
    try {
      worn = study::wear_liner(liner, study::liner_depths((dir / "wear_map.csv").string(), liner),
                               step);
    } catch (const InputError&) {
      write_tables(out, args.acceleration, R);  // the cycles run so far stay readable
      throw;
    }
    for (const std::string& m : worn.removed) fmt::print(stderr, "cycle {}: {}\n", k, m);
    fs::create_directories(next);
    geometry::write_stl_ascii(worn.liner, next / "liner.stl");
    if (!args.quiet)
      fmt::print(stderr, "cycle {}: liner receded by up to {:.3f} mm\n", k, 1e3 * worn.max_depth_m);
  }
  write_tables(out, args.acceleration, R);
  fmt::print("{} cycles in {} (cycles.csv, lifter_profiles.csv, liner_life.pvd)\n", done,
             out.string());
  if (!args.no_plots) plot(out);
  return kExitOk;
} catch (const Error& e) {
  sim::rethrow_with_scenario_keys(e);
}

}  // namespace millsim::app
