// The millsim command line: run a scenario, describe what it builds, print the input reference.
// Each subcommand lives in its own file (commands.hpp); this one builds the CLI and dispatches.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <string>

#include "commands.hpp"
#include "exit_code.hpp"
#include "millsim/core/error.hpp"
#include "millsim/parallel/mpi.hpp"

namespace {

int millsim_main(int argc, char** argv) {
  using namespace millsim::app;
  CLI::App app{
      "millsim: simulator of tumbling (ball) mills: DEM charge, rotating mill, torque "
      "processed like the laboratory experiment"};
  app.set_version_flag("--version", std::string("millsim ") + MILLSIM_VERSION);
  app.require_subcommand(1);

  RunArgs run_args;
  InfoArgs info_args;
  GeometryArgs geometry_args;
  PostArgs post_args;
  KeysArgs keys_args;
  VerifyArgs verify_args;
  SweepArgs sweep_args;
  WearCycleArgs wear_cycle_args;
  // In this order in --help.
  const CLI::App* run = add_run(app, run_args);
  const CLI::App* info = add_info(app, info_args);
  const CLI::App* geometry = add_geometry(app, geometry_args);
  const CLI::App* post = add_post(app, post_args);
  const CLI::App* keys = add_keys(app, keys_args);
  const CLI::App* verify = add_verify(app, verify_args);
  const CLI::App* sweep = add_sweep(app, sweep_args);
  const CLI::App* wear_cycle = add_wear_cycle(app, wear_cycle_args);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : millsim::kExitInputError;
  }

  return exit_code_of([&] {
    // Only a run (and its info) is spread over ranks; every other command would have its ranks
    // write the same files at once.
    if (millsim::parallel::world().size() > 1 && !*run && !*info)
      throw millsim::InputError(
          "mpirun", fmt::format("{} ranks", millsim::parallel::world().size()),
          "one rank for this command: only `millsim run` and `millsim info` run over ranks "
          "(docs/parallel.md)");
    if (*keys) return run_keys(keys_args);
    if (*sweep) return run_sweep(sweep_args);
    if (*wear_cycle) return run_wear_cycle(wear_cycle_args);
    if (*verify) return run_verify(verify_args);
    if (*post) return run_post(post_args);
    if (*info) return run_info(info_args);
    if (*geometry) return run_geometry(geometry_args);
    return run_run(run_args);
  });
}

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun: MPI for the run's ranks (docs/parallel.md); otherwise one rank without MPI.
  millsim::parallel::Environment mpi(argc, argv);
  const int code = millsim_main(argc, argv);
  // A rank that failed alone would leave the others waiting in their next collective: end them
  // all with its exit code. An interrupted run stops on every rank at the same step.
  if (millsim::parallel::world().size() > 1 && code != millsim::kExitOk &&
      code != millsim::kExitInterrupted)
    millsim::parallel::abort_run(code);
  return code;
}
