// The millsim command line: run a scenario, describe what it builds, print the input reference.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "millsim/config/config.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/geometry/stl.hpp"
#include "millsim/parallel/mpi.hpp"
#include "millsim/sim/checkpoint.hpp"
#include "millsim/sim/postprocess.hpp"
#include "millsim/sim/power_reference.hpp"
#include "millsim/sim/scenario.hpp"
#include "millsim/sim/simulation.hpp"
#include "millsim/study/runner.hpp"
#include "millsim/verification/registry.hpp"
#include "millsim/verification/schema.hpp"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) {
  g_stop.store(true);
}

void print_info(const millsim::sim::Simulation& sim, int ranks) {
  const auto& i = sim.info();
  const auto& s = sim.scenario();
  const int threads = s.threads > 0 ? s.threads : millsim::thread_count();
  fmt::print("scenario            {}\n", s.source.string());
  fmt::print("mill                D = {:.4g} m, L = {:.4g} m, {} lifters, {} wall triangles\n",
             s.drum.inner_diameter_m, s.drum.length_m,
             s.liner_stl.empty() ? s.drum.lifters.count : 0, i.wall_triangles);
  if (sim.has_dem()) {
    fmt::print("charge              {} balls, {:.4g} kg, d = {:.4g}..{:.4g} m (mean {:.4g} m)\n",
               i.balls, i.ball_mass_kg, i.diameter_min_m, i.diameter_max_m, i.diameter_mean_m);
    fmt::print("filling             J = {:.4f} (bed porosity {:.2f})\n", i.filling_fraction,
               s.charge.bed_porosity);
  } else {
    fmt::print("charge              none (charge.enabled = false)\n");
  }
  fmt::print("critical speed      {:.2f} rpm ({})\n", i.critical_speed_rpm,
             s.drive.critical_speed_basis);
  fmt::print("speed               {:.2f} rpm = {:.1f} % of critical\n", i.speed_rpm,
             100.0 * i.speed_rpm / i.critical_speed_rpm);
  if (sim.has_dem()) {
    fmt::print("contact time        {:.3g} s at {:.3g} m/s (stiffest pair, Hertz)\n",
               i.contact_time_s, i.reference_speed_m_s);
    fmt::print("time step           {:.3g} s ({:.1f} steps per contact)\n", i.dt_s,
               i.contact_time_s / i.dt_s);
  }
  if ((sim.has_dem() || sim.has_pulp() || sim.has_structure()) && ranks > 1) {
    const millsim::sim::SlabLoad load = sim.slab_load(ranks);
    // "a / b" per rank, and how far the most loaded rank is above the mean.
    auto per_rank = [](const std::vector<std::size_t>& v, std::size_t total) {
      std::string text;
      std::size_t most = 0;
      for (std::size_t r = 0; r < v.size(); ++r) {
        text += fmt::format("{}{}", r ? " / " : "", v[r]);
        most = std::max(most, v[r]);
      }
      const double mean = static_cast<double>(total) / static_cast<double>(v.size());
      return std::make_pair(text,
                            mean > 0.0 ? 100.0 * (static_cast<double>(most) / mean - 1.0) : 0.0);
    };
    std::string cuts;
    for (double c : load.cuts_m) cuts += fmt::format("{}{:.4g}", cuts.empty() ? "" : ", ", c);
    fmt::print("decomposition       {} ranks, slabs along the axis cut at z = {} m\n", ranks, cuts);
    if (sim.has_dem()) {
      const auto [balls, above] = per_rank(load.balls, i.balls);
      fmt::print(
          "load balance        balls per rank {} (the largest {:.1f} % above the mean); ghosts per "
          "rank {} (within {:.3g} m of a slab)\n",
          balls, above, per_rank(load.ghosts, 0).first, load.halo_m);
    }
    if (sim.has_pulp()) {
      const auto [pulp, above] = per_rank(load.pulp, i.pulp_particles);
      fmt::print(
          "pulp balance        particles per rank {} (the largest {:.1f} % above the mean); ghosts "
          "per rank {} (within {:.3g} m of a slab){}\n",
          pulp, above, per_rank(load.pulp_ghosts, 0).first, load.pulp_halo_m,
          sim.has_dem() ? ", as filled in before the charge settles" : "");
    }
    if (sim.has_structure()) {
      const auto [elements, above] = per_rank(load.elements, i.fe_elements);
      fmt::print(
          "structure balance   elements per rank {} (the largest {:.1f} % above the mean); nodes "
          "per rank {}, and {} held from other slabs (within {:.3g} m of a slab)\n",
          elements, above, per_rank(load.nodes, 0).first, per_rank(load.node_ghosts, 0).first,
          load.structure_halo_m);
    }
  }
  if (sim.has_structure()) {
    const auto& st = s.structure;
    fmt::print(
        "structure           {} elements, {} nodes, {:.4g} kg ({}, {}; lining {}, lifters "
        "{})\n",
        i.fe_elements, i.fe_nodes, i.fe_mass_kg,
        st.mesh_file.empty() ? "generated mesh" : st.mesh_file.string(),
        st.settings.hex == millsim::fem::HexFormulation::reduced ? "hex8_reduced" : "hex8_full",
        millsim::fem::model_name(st.lining.model), millsim::fem::model_name(st.lifters.model));
    fmt::print("structure step      {:.3g} s ({} per run step; critical element {})\n", i.fe_dt_s,
               i.fe_substeps, sim.structure().critical_element());
    if (i.coupled)
      fmt::print("coupling            balls on the FE structure (DEM-FEM), {}: {}\n",
                 i.lockstep ? "lock-step" : "multi-rate",
                 i.lockstep ? "the balls take the structure's step"
                            : fmt::format("{} structure sub-steps per DEM step, contact loads held",
                                          i.fe_substeps));
    fmt::print("probes              ");
    for (const auto& p : sim.probes()) fmt::print("{} ", p.name);
    fmt::print("\n");
  }
  if (sim.has_pulp()) {
    const auto& ps = sim.pulp().system().settings();
    fmt::print(
        "pulp                {} particles, {:.4g} kg, {:.4g} L ({:.1f} % of the free {:.4g} L), "
        "{} boundary particles\n",
        i.pulp_particles, i.pulp_mass_kg, 1e3 * i.pulp_volume_m3,
        100.0 * i.pulp_volume_m3 / i.pulp_free_volume_m3, 1e3 * i.pulp_free_volume_m3,
        i.pulp_wall_particles);
    fmt::print(
        "pulp model          dp = {:.4g} m, h = {:.4g} m ({}), rho0 = {:.4g} kg/m3, "
        "mu = {:.3g} Pa s, c0 = {:.4g} m/s\n",
        i.pulp_dp_m, i.pulp_h_m, millsim::sph::kernel_name(ps.kernel), ps.eos.rho0_kg_m3,
        ps.viscosity_Pa_s, i.pulp_c0_m_s);
    fmt::print(
        "pulp time step      {:.3g} s (acoustic, viscous and gravity limits; flow speed "
        "up to {:.3g} m/s expected)\n",
        i.pulp_dt_s, sim.pulp().expected_speed_m_s());
    fmt::print("pulp probes         ");
    for (const auto& p : sim.pulp().probes()) fmt::print("{} ", p.name);
    fmt::print("\n");
    if (sim.has_dem()) {
      fmt::print(
          "pulp-ball coupling  SPH-DEM both ways: smallest ball D = {:.3g} dp, {} DEM steps per "
          "SPH step of {:.3g} s\n",
          i.pulp_ball_resolution, i.pulp_dem_steps, i.pulp_dt_s);
      if (i.pulp_ball_resolution < millsim::coupling::kMinBallDiameterInSpacings)
        fmt::print(stderr,
                   "millsim: warning: the smallest ball is {:.3g} pulp spacings across, below the "
                   "{:.0f} the pulp-ball coupling needs for the buoyancy within 3 % "
                   "(docs/theory.md sec. 14); the pulp's forces on the balls are approximate "
                   "(refine pulp.dp_m to {:.3g} m or less)\n",
                   i.pulp_ball_resolution, millsim::coupling::kMinBallDiameterInSpacings,
                   i.diameter_min_m / millsim::coupling::kMinBallDiameterInSpacings);
    }
    if (sim.has_structure())
      fmt::print(
          "pulp-lining coupling SPH-FEM both ways: the pulp on the FE lining and lifters, a kick "
          "of the SPH step's load at the first structure step of each SPH step\n");
  }
  if (const auto in = millsim::sim::mill_power_input(s, i)) {
    const auto ref = millsim::sim::power_reference(*in);
    if (ref.morrell)
      fmt::print(
          "power, Morrell      {:.4g} W net = {:.3g} x {:.4g} W charge motion (C-model; toe {:.0f} "
          "deg, shoulder {:.0f} deg from his correlations, {})\n",
          ref.morrell->net_W, ref.morrell->loss_factor, ref.morrell->charge_motion_W,
          ref.morrell->toe_deg, ref.morrell->shoulder_deg,
          in->slurry_density_kg_m3 > 0.0
              ? fmt::format("pulp {:.0f} kg/m3 in {:.0f} % of the voids", in->slurry_density_kg_m3,
                            100.0 * in->interstitial_filling)
              : std::string("dry"));
    if (ref.hogg_fuerstenau)
      fmt::print("power, Hogg-Fuerst. {:.4g} W (torque arm {:.3g} m, repose {:.0f} deg)\n",
                 ref.hogg_fuerstenau->net_W,
                 ref.hogg_fuerstenau->centroid_radius_m *
                     std::sin(ref.hogg_fuerstenau->repose_angle_deg * millsim::kRadPerDeg),
                 ref.hogg_fuerstenau->repose_angle_deg);
    if (ref.bond_rowland)
      fmt::print(
          "power, Bond/Rowland {:.4g} W{}\n", ref.bond_rowland->net_W,
          in->mill_diameter_m < 1.0 ? " (an industrial correlation, extrapolated below 1 m)" : "");
    for (const auto& note : ref.notes) fmt::print("power models        {}\n", note);
  }
  fmt::print("steps               {} to t = {:.3g} s\n", i.steps, s.end_time_s);
  fmt::print(
      "estimated cost      {:.3g} ball-steps, {:.3g} element-steps, {:.3g} pulp particle-steps, "
      "about {:.0f} s on {} thread(s)\n",
      static_cast<double>(i.steps) * static_cast<double>(i.balls),
      static_cast<double>(i.steps) * i.fe_substeps * static_cast<double>(i.fe_elements),
      static_cast<double>(i.steps) / std::max(1, i.pulp_dem_steps) *
          static_cast<double>(i.pulp_particles),
      i.estimated_wall_time_s, threads);
}

}  // namespace

namespace {

int millsim_main(int argc, char** argv) {
  CLI::App app{
      "millsim: simulator of tumbling (ball) mills: DEM charge, rotating mill, torque "
      "processed like the laboratory experiment"};
  app.set_version_flag("--version", std::string("millsim ") + MILLSIM_VERSION);
  app.require_subcommand(1);

  std::string case_file;
  std::string out_dir;
  int threads = 0;
  double end_time = 0.0;
  std::vector<std::string> sets;
  bool quiet = false;

  std::string resume_dir;
  auto* run = app.add_subcommand("run", "Run a scenario and write its results into a run folder");
  run->add_option("case", case_file, "Scenario file (TOML); not with --resume");
  run->add_option("--resume", resume_dir,
                  "Continue the run in this folder from its latest checkpoint (to its end time, "
                  "or a later one given with --end-time)");
  run->add_option("--out", out_dir, "Run folder (default: output.directory, or runs/<case name>)");
  run->add_option("--threads", threads, "OpenMP threads (default: run.threads, or all cores)")
      ->check(CLI::Range(1, 1024));
  run->add_option("--end-time", end_time, "Simulated end time in s (overrides run.end_time_s)")
      ->check(CLI::PositiveNumber);
  run->add_option("--set", sets, "Override a scenario key: --set key=value (repeatable)");
  run->add_flag("--quiet", quiet, "No progress output");

  auto* info = app.add_subcommand("info", "Print what a scenario builds, without running it");
  info->add_option("case", case_file, "Scenario file (TOML)")->required();
  info->add_option("--set", sets, "Override a scenario key: --set key=value (repeatable)");
  int info_ranks = 0;
  info->add_option("--ranks", info_ranks,
                   "Show the decomposition over N ranks (default: the ranks of mpirun, else 1)")
      ->check(CLI::Range(1, 4096));

  auto* geometry = app.add_subcommand(
      "geometry", "Write the scenario's mill surfaces as binary STL files (in metres, mill frame)");
  geometry->add_option("case", case_file, "Scenario file (TOML)")->required();
  geometry->add_option("--out", out_dir, "Folder for the STL files")->required();
  geometry->add_option("--set", sets, "Override a scenario key: --set key=value (repeatable)");

  std::string run_dir;
  bool no_plots = false;
  auto* post = app.add_subcommand(
      "post",
      "Recompute the torque analysis and the plots of a finished run (from torque_full.csv)");
  post->add_option("dir", run_dir, "Run folder")->required();
  post->add_option("--set", sets,
                   "Override an analysis key, e.g. --set analysis.settling_time_s=2");
  post->add_flag("--no-plots", no_plots, "Do not run tools/plot_run.py");
  std::string compare_dir;
  post->add_option("--compare", compare_dir,
                   "Another run folder (e.g. the dry mill of the same charge): plot both runs' "
                   "torque against angle and time side by side (compare_torque.png)")
      ->check(CLI::ExistingDirectory);

  auto* keys = app.add_subcommand("keys", "Print the scenario input reference (Markdown)");
  bool verification_keys = false;
  keys->add_flag("--verification", verification_keys,
                 "The keys of the verification scenarios (cases/verification/) instead");

  auto* verify = app.add_subcommand(
      "verify",
      "Run a verification scenario (cases/verification/*.toml) and compare it with its reference; "
      "exit code 0 when every check passes, 1 when one fails");
  verify->add_option("case", case_file, "Verification scenario file (TOML)")->required();
  verify->add_option("--out", out_dir,
                     "Folder for verification.json (the checks, details and curves)");
  verify->add_option("--threads", threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  verify->add_option("--set", sets, "Override a key: --set verification.refine=2 (repeatable)");

  millsim::study::SweepOptions sweep_opt;
  std::string study_file, plot_only_dir;
  auto* sweep = app.add_subcommand(
      "sweep",
      "Run a parameter study (docs/studies.md): its cases several at once, resuming what an "
      "interrupted sweep left; study.csv and plots in the study folder");
  sweep->add_option("study", study_file, "Study file (TOML)");
  sweep->add_option("--out", out_dir, "Study folder (default: runs/studies/<study.name>)");
  sweep
      ->add_option("--jobs", sweep_opt.jobs,
                   "Cases at once (default: study.jobs; 0: cores / threads per case)")
      ->check(CLI::Range(0, 1024));
  sweep
      ->add_option("--threads-per-case", sweep_opt.threads_per_case,
                   "OpenMP threads of each case (default: study.threads_per_case)")
      ->check(CLI::Range(1, 1024));
  sweep->add_option("--set", sets,
                    "Override a scenario key in every case: --set key=value (repeatable)");
  sweep->add_option(
      "--plot-only", plot_only_dir,
      "Only rewrite study.csv and the plots of this study folder from its case folders");
  sweep->add_flag("--no-plots", no_plots, "Do not run tools/plot_study.py");
  sweep->add_flag("--dry-run", sweep_opt.dry_run,
                  "Check the study and every case's scenario and list the cases; run nothing");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : millsim::kExitInputError;
  }

  try {
    // Only a run (and its info) is spread over ranks; every other command would have its ranks
    // write the same files at once.
    if (millsim::parallel::world().size() > 1 && !*run && !*info)
      throw millsim::InputError(
          "mpirun", fmt::format("{} ranks", millsim::parallel::world().size()),
          "one rank for this command: only `millsim run` and `millsim info` run over ranks "
          "(docs/parallel.md)");
    if (*keys) {
      std::cout << (verification_keys ? millsim::verification::schema()
                                      : millsim::config::scenario_schema())
                       .markdown();
      return millsim::kExitOk;
    }
    if (*sweep) {
      if (!plot_only_dir.empty()) {
        if (!study_file.empty())
          throw millsim::InputError("study", study_file, "no study file with --plot-only DIR");
        return millsim::study::replot(plot_only_dir, MILLSIM_TOOLS_DIR);
      }
      if (study_file.empty())
        throw millsim::InputError("study", "(none)", "a study file, or --plot-only DIR");
      sweep_opt.study_file = study_file;
      sweep_opt.out_dir = out_dir;
      sweep_opt.sets = sets;
      sweep_opt.plots = !no_plots;
      sweep_opt.tools_dir = MILLSIM_TOOLS_DIR;
      sweep_opt.check_scenario = [](const millsim::config::Config& cfg) {
        (void)millsim::sim::build_scenario(cfg);
      };
      return millsim::study::run_sweep(sweep_opt);
    }
    if (*verify) {
      const auto cfg =
          millsim::config::load_config(case_file, sets, millsim::verification::schema());
      if (!out_dir.empty()) std::filesystem::create_directories(out_dir);
      if (threads > 0) millsim::set_thread_count(threads);
      const millsim::verification::Report rep = millsim::verification::run(cfg);
      fmt::print("{}\nreference: {}\n", rep.title, rep.reference);
      for (const auto& line : rep.lines) fmt::print("  {}\n", line);
      for (const auto& c : rep.checks)
        fmt::print("[{}] {} = {:.4g} ({})\n", c.passed() ? "pass" : "FAIL", c.what, c.value,
                   c.gate_text());
      fmt::print("{}\n", rep.passed() ? "PASSED" : "FAILED");
      if (!out_dir.empty()) {
        const auto path = std::filesystem::path(out_dir) / "verification.json";
        std::ofstream out(path);
        out << rep.to_json().dump(2) << "\n";
        if (!out) throw millsim::Error("cannot write " + path.string());
        fmt::print("results in {}\n", path.string());
      }
      return rep.passed() ? millsim::kExitOk : millsim::kExitRuntimeError;
    }
    if (*post) {
      const auto summary = millsim::sim::postprocess_run(run_dir, sets);
      fmt::print("torque_mean_Nm = {}\npower_net_W = {}\nrevolutions_averaged = {}\n",
                 summary.value("torque_mean_Nm", 0.0), summary.value("power_net_W", 0.0),
                 summary.value("revolutions_averaged", 0));
      if (!no_plots) {
        const std::string script = std::string(MILLSIM_TOOLS_DIR) + "/plot_run.py";
        if (!std::filesystem::exists(script) || !std::filesystem::exists("/usr/bin/python3")) {
          std::cerr << "millsim: plots skipped (" << script << " or /usr/bin/python3 not found)\n";
        } else if (std::system(("/usr/bin/python3 '" + script + "' '" + run_dir + "'" +
                                (compare_dir.empty() ? "" : " --compare '" + compare_dir + "'"))
                                   .c_str()) != 0) {
          std::cerr << "millsim: plotting failed (see the message above); the analysis files are "
                       "written\n";
          return millsim::kExitRuntimeError;
        }
      }
      return millsim::kExitOk;
    }
    if (*run) {
      // From here on SIGINT and SIGTERM stop the run cleanly. One that comes while the scenario
      // is built (placing a large charge takes a while) stops the run before its first step,
      // with a checkpoint. Installed before the build, not just before the run loop: a process
      // started in the background of a script inherits SIGINT ignored, and a signal that came
      // before the handler would be lost (the case of a sweep ran to its end).
      std::signal(SIGINT, on_signal);
      std::signal(SIGTERM, on_signal);
    }
    if (end_time > 0.0) sets.push_back(fmt::format("run.end_time_s={:.17g}", end_time));
    std::optional<millsim::sim::Checkpoint> checkpoint;
    if (*run && !resume_dir.empty()) {
      if (!case_file.empty())
        throw millsim::InputError("case", case_file,
                                  "no scenario file with --resume (the run folder's checkpoint "
                                  "holds the scenario)");
      if (!out_dir.empty())
        throw millsim::InputError("--out", out_dir,
                                  "no --out with --resume (the run continues in its own folder)");
      // Over ranks each reads its own; their steps must agree (a crash while they were writing
      // leaves the latest ones of different steps: then all take their previous ones).
      const millsim::Comm& comm = millsim::parallel::world();
      checkpoint = millsim::sim::read_latest_checkpoint(resume_dir, comm.rank());
      const auto agree = [&] {
        const auto step = static_cast<double>(checkpoint->run.step);
        return comm.min(step) == comm.max(step);
      };
      if (!agree()) {
        checkpoint = millsim::sim::read_latest_checkpoint(resume_dir, comm.rank(), true);
        if (!agree())
          throw millsim::Error("cannot resume " + resume_dir +
                               ": the ranks' checkpoints, latest and previous, are of different "
                               "steps");
      }
      if (checkpoint->millsim_version != MILLSIM_VERSION)
        std::cerr << "millsim: warning: the checkpoint was written by millsim "
                  << checkpoint->millsim_version << ", this is " << MILLSIM_VERSION
                  << ": the continued run may differ from an uninterrupted one\n";
    } else if (case_file.empty()) {
      throw millsim::InputError("case", "(none)", "a scenario file, or --resume DIR");
    }
    const millsim::config::Config cfg = checkpoint ? millsim::sim::resume_config(*checkpoint, sets)
                                                   : millsim::config::load_config(case_file, sets);
    millsim::sim::Scenario scenario = millsim::sim::build_scenario(cfg);
    if (threads > 0) scenario.threads = threads;
    millsim::set_thread_count(scenario.threads);
    if (!out_dir.empty()) scenario.output.directory = out_dir;
    if (checkpoint) scenario.output.directory = resume_dir;
    millsim::sim::Simulation sim(std::move(scenario));
    if (checkpoint) {
      if (checkpoint->time_s > sim.scenario().end_time_s + 0.5 * sim.info().dt_s)
        throw millsim::InputError(
            "run.end_time_s", fmt::format("{}", sim.scenario().end_time_s),
            fmt::format("at least the checkpoint's time, {} s", checkpoint->time_s));
      if (!quiet)
        fmt::print(stderr, "resuming {} from its checkpoint at t = {:.6g} s (step {})\n",
                   resume_dir, checkpoint->time_s, checkpoint->run.step);
      sim.resume_from(std::move(*checkpoint));
    }
    if (*info) {
      if (millsim::parallel::world().rank() == 0)
        print_info(sim, info_ranks > 0 ? info_ranks : millsim::parallel::world().size());
      return millsim::kExitOk;
    }
    if (*geometry) {
      std::filesystem::create_directories(out_dir);
      if (!sim.has_dem())
        throw millsim::InputError(
            "--geometry", "(no balls)",
            "a scenario with a charge: the rigid walls are built for the balls");
      for (const auto& mesh : sim.dem().walls_body_frame()) {
        const auto path = std::filesystem::path(out_dir) / fmt::format("{}.stl", mesh.name);
        millsim::geometry::write_stl_binary(mesh, path);
        fmt::print("{} ({} triangles)\n", path.string(), mesh.triangles.size());
      }
      return millsim::kExitOk;
    }

    // A file-size limit (ulimit -f) then fails the write with EFBIG, reported like a full disk,
    // instead of killing the process mid-write.
    std::signal(SIGXFSZ, SIG_IGN);
    // Over several ranks, rank 0 speaks for the run.
    const bool root = millsim::parallel::world().rank() == 0;
    if (!quiet && root) print_info(sim, millsim::parallel::world().size());
    millsim::sim::RunOptions options;
    options.out_dir = sim.scenario().output.directory;
    options.progress = !quiet && root;
    options.stop_requested = &g_stop;
    nlohmann::json summary;
    try {
      summary = sim.run(options);
    } catch (const millsim::InstabilityError&) {
      throw;
    } catch (const millsim::Error& e) {
      // A full disk or a vanished folder in the middle of a run: the last checkpoint is intact.
      const auto latest = options.out_dir / millsim::sim::kCheckpointFile;
      if (!std::filesystem::exists(latest)) throw;
      throw millsim::Error(std::string(e.what()) + "; the run's last checkpoint " +
                           latest.string() +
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
      return millsim::kExitInterrupted;
    }
    return millsim::kExitOk;
  } catch (const millsim::InputError& e) {
    std::cerr << "millsim: input error: " << e.what() << "\n";
    return millsim::kExitInputError;
  } catch (const millsim::InstabilityError& e) {
    std::cerr << "millsim: the run became unstable: " << e.what() << "\n";
    return millsim::kExitInstability;
  } catch (const std::exception& e) {
    std::cerr << "millsim: error: " << e.what() << "\n";
    return millsim::kExitRuntimeError;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun: MPI for the run's ranks (DESIGN.md §8); otherwise one rank without MPI.
  millsim::parallel::Environment mpi(argc, argv);
  const int code = millsim_main(argc, argv);
  // A rank that failed alone would leave the others waiting in their next collective: end them
  // all with its exit code. An interrupted run stops on every rank at the same step.
  if (millsim::parallel::world().size() > 1 && code != millsim::kExitOk &&
      code != millsim::kExitInterrupted)
    millsim::parallel::abort_run(code);
  return code;
}
