// The subcommands of `millsim`: each one's options, how it registers them on the command line
// (add_*), and what it does (run_*, returning the exit code). One file per command.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "millsim/config/config.hpp"
#include "millsim/sim/scenario.hpp"
#include "millsim/study/runner.hpp"

namespace millsim::app {

// millsim run CASE.toml | --resume DIR
struct RunArgs {
  std::string case_file, resume_dir, out_dir;
  int threads = 0;
  double end_time_s = 0.0;
  std::vector<std::string> sets;
  bool quiet = false;
};
CLI::App* add_run(CLI::App& app, RunArgs& args);
int run_run(RunArgs args);

// millsim info CASE.toml
struct InfoArgs {
  std::string case_file;
  std::vector<std::string> sets;
  int ranks = 0;
};
CLI::App* add_info(CLI::App& app, InfoArgs& args);
int run_info(const InfoArgs& args);

// millsim geometry CASE.toml --out DIR
struct GeometryArgs {
  std::string case_file, out_dir;
  std::vector<std::string> sets;
};
CLI::App* add_geometry(CLI::App& app, GeometryArgs& args);
int run_geometry(const GeometryArgs& args);

// millsim post DIR
struct PostArgs {
  std::string run_dir, compare_dir;
  std::vector<std::string> sets;
  bool no_plots = false;
};
CLI::App* add_post(CLI::App& app, PostArgs& args);
int run_post(const PostArgs& args);

// millsim keys
struct KeysArgs {
  bool verification = false;
};
CLI::App* add_keys(CLI::App& app, KeysArgs& args);
int run_keys(const KeysArgs& args);

// millsim verify CASE.toml
struct VerifyArgs {
  std::string case_file, out_dir;
  int threads = 0;
  std::vector<std::string> sets;
};
CLI::App* add_verify(CLI::App& app, VerifyArgs& args);
int run_verify(const VerifyArgs& args);

// millsim sweep STUDY.toml | --plot-only DIR
struct SweepArgs {
  study::SweepOptions options;
  std::string study_file, out_dir, plot_only_dir;
  std::vector<std::string> sets;
  bool no_plots = false;
};
CLI::App* add_sweep(CLI::App& app, SweepArgs& args);
int run_sweep(SweepArgs args);

// millsim wear-cycle CASE.toml --cycles N --acceleration A
struct WearCycleArgs {
  std::string case_file, out_dir;
  int cycles = 0;
  double acceleration = 0.0;
  int threads = 0;
  std::vector<std::string> sets;
  bool no_plots = false, quiet = false;
};
CLI::App* add_wear_cycle(CLI::App& app, WearCycleArgs& args);
int run_wear_cycle(WearCycleArgs args);

// The scenario of run, info and geometry: built from cfg, with --threads (when > 0) and --out
// (when not empty) applied, and the OpenMP thread count set to its threads.
sim::Scenario load_scenario(const config::Config& cfg, int threads, const std::string& out_dir);

}  // namespace millsim::app
