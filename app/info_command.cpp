// millsim info: what a scenario builds (counts, masses, time steps, cost), without running it.
#include "commands.hpp"
#include "millsim/core/error.hpp"
#include "millsim/parallel/mpi.hpp"
#include "millsim/sim/scenario_keys.hpp"
#include "millsim/sim/simulation.hpp"
#include "scenario_info.hpp"

namespace millsim::app {

CLI::App* add_info(CLI::App& app, InfoArgs& args) {
  auto* info = app.add_subcommand("info", "Print what a scenario builds, without running it");
  info->add_option("case", args.case_file, "Scenario file (TOML)")->required();
  info->add_option("--set", args.sets, "Override a scenario key: --set key=value (repeatable)");
  info->add_option("--ranks", args.ranks,
                   "Show the decomposition over N ranks (default: the ranks of mpirun, else 1)")
      ->check(CLI::Range(1, 4096));
  return info;
}

int run_info(const InfoArgs& args) try {
  const config::Config cfg = config::load_config(args.case_file, args.sets);
  sim::Simulation simulation(load_scenario(cfg, 0, ""));
  if (parallel::world().rank() == 0)
    print_info(simulation, args.ranks > 0 ? args.ranks : parallel::world().size());
  return kExitOk;
} catch (const Error& e) {
  // The modules name the parameters to change in their terms: here they become scenario keys.
  sim::rethrow_with_scenario_keys(e);
}

}  // namespace millsim::app
