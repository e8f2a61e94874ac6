// millsim run: a scenario (or the continuation of a run from its checkpoint) into a run folder.
#include <fmt/format.h>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <utility>

#include "commands.hpp"
#include "millsim/core/error.hpp"
#include "millsim/parallel/mpi.hpp"
#include "millsim/sim/checkpoint.hpp"
#include "millsim/sim/scenario_keys.hpp"
#include "millsim/sim/simulation.hpp"
#include "progress.hpp"
#include "scenario_info.hpp"
#include "stop_signal.hpp"

namespace millsim::app {

namespace {

// The latest checkpoint of the run folder args.resume_dir, the same step on every rank.
sim::Checkpoint read_checkpoint(const RunArgs& args) {
  if (!args.case_file.empty())
    throw InputError("case", args.case_file,
                     "no scenario file with --resume (the run folder's checkpoint "
                     "holds the scenario)");
  if (!args.out_dir.empty())
    throw InputError("--out", args.out_dir,
                     "no --out with --resume (the run continues in its own folder)");
  // Over ranks each reads its own; their steps must agree (a crash while they were writing
  // leaves the latest ones of different steps: then all take their previous ones).
  const Comm& comm = parallel::world();
  sim::Checkpoint checkpoint = sim::read_latest_checkpoint(args.resume_dir, comm.rank());
  const auto agree = [&] {
    const auto step = static_cast<double>(checkpoint.clock.step);
    return comm.min(step) == comm.max(step);
  };
  if (!agree()) {
    checkpoint = sim::read_latest_checkpoint(args.resume_dir, comm.rank(), true);
    if (!agree())
      throw Error("cannot resume " + args.resume_dir +
                  ": the ranks' checkpoints, latest and previous, are of different "
                  "steps");
  }
  if (checkpoint.millsim_version != MILLSIM_VERSION)
    std::cerr << "millsim: warning: the checkpoint was written by millsim "
              << checkpoint.millsim_version << ", this is " << MILLSIM_VERSION
              << ": the continued run may differ from an uninterrupted one\n";
  return checkpoint;
}

// Continues `simulation` from `checkpoint`, which must not be later than the run's end time.
void resume(sim::Simulation& simulation, sim::Checkpoint checkpoint, const RunArgs& args) {
  if (checkpoint.time_s > simulation.scenario().end_time_s + 0.5 * simulation.info().dt_s)
    throw InputError("run.end_time_s", fmt::format("{}", simulation.scenario().end_time_s),
                     fmt::format("at least the checkpoint's time, {} s", checkpoint.time_s));
  if (!args.quiet)
    fmt::print(stderr, "resuming {} from its checkpoint at t = {:.6g} s (step {})\n",
               args.resume_dir, checkpoint.time_s, checkpoint.clock.step);
  simulation.resume_from(std::move(checkpoint));
}

}  // namespace

CLI::App* add_run(CLI::App& app, RunArgs& args) {
  auto* run = app.add_subcommand("run", "Run a scenario and write its results into a run folder");
  run->add_option("case", args.case_file, "Scenario file (TOML); not with --resume");
  run->add_option("--resume", args.resume_dir,
                  "Continue the run in this folder from its latest checkpoint (to its end time, "
                  "or a later one given with --end-time)");
  run->add_option("--out", args.out_dir,
                  "Run folder (default: output.directory, or runs/<case name>)");
  run->add_option("--threads", args.threads, "OpenMP threads (default: run.threads, or all cores)")
      ->check(CLI::Range(1, 1024));
  run->add_option("--end-time", args.end_time_s,
                  "Simulated end time in s (overrides run.end_time_s)")
      ->check(CLI::PositiveNumber);
  run->add_option("--set", args.sets, "Override a scenario key: --set key=value (repeatable)");
  run->add_flag("--quiet", args.quiet, "No progress output");
  return run;
}

int run_run(RunArgs args) try {
  // From here on SIGINT and SIGTERM stop the run cleanly. One that comes while the scenario
  // is built (placing a large charge takes a while) stops the run before its first step,
  // with a checkpoint. Installed before the build, not just before the run loop: a process
  // started in the background of a script inherits SIGINT ignored, and a signal that came
  // before the handler would be lost (a sweep's case would then run to its end).
  install_stop_handlers();
  if (args.end_time_s > 0.0)
    args.sets.push_back(fmt::format("run.end_time_s={:.17g}", args.end_time_s));
  std::optional<sim::Checkpoint> checkpoint;
  if (!args.resume_dir.empty())
    checkpoint = read_checkpoint(args);
  else if (args.case_file.empty())
    throw InputError("case", "(none)", "a scenario file, or --resume DIR");
  const config::Config cfg = checkpoint ? sim::resume_config(*checkpoint, args.sets)
                                        : config::load_config(args.case_file, args.sets);
  sim::Scenario scenario = load_scenario(cfg, args.threads, args.out_dir);
  if (checkpoint) scenario.output.directory = args.resume_dir;
  sim::Simulation simulation(std::move(scenario));
  if (checkpoint) resume(simulation, std::move(*checkpoint), args);

  // A file-size limit (ulimit -f) then fails the write with EFBIG, reported like a full disk,
  // instead of killing the process mid-write.
  std::signal(SIGXFSZ, SIG_IGN);
  // Over several ranks, rank 0 speaks for the run.
  const bool root = parallel::world().rank() == 0;
  if (!args.quiet && root) print_info(simulation, parallel::world().size());
  sim::RunOptions options;
  options.out_dir = simulation.scenario().output.directory;
  options.progress = !args.quiet && root;
  options.report = RunDisplay(simulation.scenario().output.progress_interval_s);
  options.stop_requested = &stop_requested();
  nlohmann::json summary;
  try {
    summary = simulation.run(options);
  } catch (const InstabilityError&) {
    throw;
  } catch (const Error& e) {
    // A full disk or a vanished folder in the middle of a run: the last checkpoint is intact.
    const auto latest = options.out_dir / sim::kCheckpointFile;
    if (!std::filesystem::exists(latest)) throw;
    throw Error(std::string(e.what()) + "; the run's last checkpoint " + latest.string() +
                " is intact: fix the cause and continue with "
                "`millsim run --resume " +
                options.out_dir.string() + "`");
  }
  if (root) {
    std::cout << summary.dump(2) << "\n";
    std::cout << "results in " << options.out_dir.string() << "\n";
  }
  if (!summary.value("completed", false)) {
    std::cerr << "millsim: interrupted; every file written so far is complete (summary.json has "
                 "\"completed\": false)\n";
    return kExitInterrupted;
  }
  return kExitOk;
} catch (const Error& e) {
  // The modules name the parameters to change in their terms: here they become scenario keys.
  sim::rethrow_with_scenario_keys(e);
}

}  // namespace millsim::app
