// millsim sweep: a parameter study, its cases several at once (docs/studies.md).
#include <utility>

#include "commands.hpp"
#include "millsim/core/error.hpp"

namespace millsim::app {

CLI::App* add_sweep(CLI::App& app, SweepArgs& args) {
  auto* sweep = app.add_subcommand(
      "sweep",
      "Run a parameter study (docs/studies.md): its cases several at once, resuming what an "
      "interrupted sweep left; study.csv and plots in the study folder");
  sweep->add_option("study", args.study_file, "Study file (TOML)");
  sweep->add_option("--out", args.out_dir, "Study folder (default: runs/studies/<study.name>)");
  sweep
      ->add_option("--jobs", args.options.jobs,
                   "Cases at once (default: study.jobs; 0: cores / threads per case)")
      ->check(CLI::Range(0, 1024));
  sweep
      ->add_option("--threads-per-case", args.options.threads_per_case,
                   "OpenMP threads of each case (default: study.threads_per_case)")
      ->check(CLI::Range(1, 1024));
  sweep->add_option("--set", args.sets,
                    "Override a scenario key in every case: --set key=value (repeatable)");
  sweep->add_option(
      "--plot-only", args.plot_only_dir,
      "Only rewrite study.csv and the plots of this study folder from its case folders");
  sweep->add_flag("--no-plots", args.no_plots, "Do not run tools/plot_study.py");
  sweep->add_flag("--dry-run", args.options.dry_run,
                  "Check the study and every case's scenario and list the cases; run nothing");
  return sweep;
}

int run_sweep(SweepArgs args) {
  if (!args.plot_only_dir.empty()) {
    if (!args.study_file.empty())
      throw InputError("study", args.study_file, "no study file with --plot-only DIR");
    return study::replot(args.plot_only_dir, MILLSIM_TOOLS_DIR);
  }
  if (args.study_file.empty())
    throw InputError("study", "(none)", "a study file, or --plot-only DIR");
  study::SweepOptions& opt = args.options;
  opt.study_file = args.study_file;
  opt.out_dir = args.out_dir;
  opt.sets = args.sets;
  opt.plots = !args.no_plots;
  opt.tools_dir = MILLSIM_TOOLS_DIR;
  opt.check_scenario = [](const config::Config& cfg) { (void)sim::build_scenario(cfg); };
  return study::run_sweep(opt);
}

}  // namespace millsim::app
