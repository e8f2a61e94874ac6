// millsim post: recompute the torque analysis of a finished run, then its plots
// (tools/plot_run.py).
#include <fmt/format.h>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "millsim/core/error.hpp"
#include "millsim/sim/postprocess.hpp"

namespace millsim::app {

CLI::App* add_post(CLI::App& app, PostArgs& args) {
  auto* post = app.add_subcommand(
      "post",
      "Recompute the torque analysis and the plots of a finished run (from torque_full.csv)");
  post->add_option("dir", args.run_dir, "Run folder")->required();
  post->add_option("--set", args.sets,
                   "Override an analysis key, e.g. --set analysis.settling_time_s=2");
  post->add_flag("--no-plots", args.no_plots, "Do not run tools/plot_run.py");
  post->add_option("--compare", args.compare_dir,
                   "Another run folder (e.g. the dry mill of the same charge): plot both runs' "
                   "torque against angle and time side by side (compare_torque.png)")
      ->check(CLI::ExistingDirectory);
  return post;
}

int run_post(const PostArgs& args) {
  const auto summary = sim::postprocess_run(args.run_dir, args.sets);
  const std::string source = summary["postprocessed"].value("source", "");
  if (source != "torque_full.csv")
    fmt::print("from {}: the run wrote no torque_full.csv, so its samples are replayed\n", source);
  fmt::print("torque_mean_Nm = {}\npower_net_W = {}\nrevolutions_averaged = {}\n",
             summary.value("torque_mean_Nm", 0.0), summary.value("power_net_W", 0.0),
             summary.value("revolutions_averaged", 0));
  if (args.no_plots) return kExitOk;
  const std::string script = std::string(MILLSIM_TOOLS_DIR) + "/plot_run.py";
  if (!std::filesystem::exists(script) || !std::filesystem::exists("/usr/bin/python3")) {
    std::cerr << "millsim: plots skipped (" << script << " or /usr/bin/python3 not found)\n";
  } else if (std::system(("/usr/bin/python3 '" + script + "' '" + args.run_dir + "'" +
                          (args.compare_dir.empty() ? "" : " --compare '" + args.compare_dir + "'"))
                             .c_str()) != 0) {
    std::cerr << "millsim: plotting failed (see the message above); the analysis files are "
                 "written\n";
    return kExitRuntimeError;
  }
  return kExitOk;
}

}  // namespace millsim::app
