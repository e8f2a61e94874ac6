// Simulation::run: the parts of the scenario composed into a Scheduler and its observers, the
// step loop with interruption and checkpoints, and the summary.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <optional>

#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/core/wall_clock.hpp"
#include "millsim/io/files.hpp"
#include "millsim/io/json_file.hpp"
#include "millsim/sim/observers/observers.hpp"
#include "millsim/sim/simulation.hpp"

namespace millsim::sim {

namespace {

// Every part of a run, built over what the Simulation owns: the systems, their couplings and
// the observers, in the order they act.
struct Assembly {
  std::optional<BallsSystem> balls;
  std::optional<StructureSystem> structure;
  std::optional<PulpSystem> pulp;
  std::optional<BallsOnStructure> balls_on_structure;
  std::optional<PulpOnBalls> pulp_on_balls;
  std::optional<PulpOnStructure> pulp_on_structure;
  std::optional<Scheduler> scheduler;
  std::optional<RunParts> parts;
  std::vector<std::unique_ptr<Observer>> observers;
  std::vector<Observer*> observer_list;
  std::vector<Part*> everything;  // systems, couplings, observers: the checkpoint's parts
};

// A folder removed when the run ends (the other ranks' scratch outputs).
struct ScratchGuard {
  std::filesystem::path dir;
  ~ScratchGuard() {
    std::error_code e;
    if (!dir.empty()) std::filesystem::remove_all(dir, e);
  }
};

}  // namespace

nlohmann::json Simulation::run(const RunOptions& options) {
  namespace fs = std::filesystem;
  const Scenario& s = scenario_;
  if (pulp_ && dem_ && !resume_) settle_charge_for_pulp(options);
  // Over several ranks every rank runs the same loop (the reductions are collective) and rank 0
  // writes the run's files; the others write theirs into a scratch folder removed at the end.
  const Comm& comm = *comm_;
  const bool root = comm.rank() == 0;
  const fs::path out =
      root ? options.out_dir : options.out_dir / fmt::format(".rank{}", comm.rank());
  ScratchGuard scratch{root ? fs::path() : out};
  const bool resuming = resume_.has_value();
  const io::RunFolder folder(out, resuming && root);
  // A stale summary from an earlier run must not pass for this run's result, nor its
  // checkpoints for this run's.
  std::error_code ec;
  fs::remove(out / "summary.json", ec);
  if (!resuming) {
    fs::remove(options.out_dir / checkpoint_file_name(comm.rank()), ec);
    fs::remove(options.out_dir / checkpoint_file_name(comm.rank(), true), ec);
  }
  io::write_file_atomic(out / "scenario.toml", "# Every key of the run's scenario, defaults included (" +
                                                   s.source.string() + ")\n" + s.canonical_text);
  const auto wall_start = WallClock::now();

  // The systems (in the order their torques add up), the couplings, the observers.
  const double settling = s.torque.settling_time_s;
  Assembly a;
  std::vector<System*> systems;
  if (dem_) systems.push_back(&a.balls.emplace(*dem_, drive_, comm));
  if (pulp_)
    systems.push_back(&a.pulp.emplace(*pulp_, drive_, comm, info_.pulp_particles, settling,
                                      s.pulp.max_leaked_fraction));
  if (fe_) systems.push_back(&a.structure.emplace(*fe_, drive_, comm, settling, structure_settled_));
  Scheduler& scheduler = a.scheduler.emplace(systems);
  std::vector<Coupling*> couplings;
  if (contact_)
    couplings.push_back(
        &a.balls_on_structure.emplace(*a.balls, *a.structure, *contact_, drive_, settling));
  if (a.pulp && a.balls)
    couplings.push_back(&a.pulp_on_balls.emplace(*a.balls, *a.pulp, pulp_->mutable_system(),
                                                 *pulp_->ball_coupling(),
                                                 scheduler.step_of_s(*a.pulp), comm, &*pulp_));
  if (a.pulp && a.structure && a.balls)
    couplings.push_back(&a.pulp_on_structure.emplace(*a.pulp, *a.structure,
                                                     *pulp_->structure_coupling(), drive_,
                                                     scheduler.step_of_s(*a.pulp), comm));
  scheduler.couple(couplings);
  RunParts& parts = a.parts.emplace(
      RunParts{s, drive_, comm, folder, scheduler, nullptr, nullptr, nullptr, nullptr, {}});
  parts.balls = a.balls ? &*a.balls : nullptr;
  parts.structure = a.structure ? &*a.structure : nullptr;
  parts.pulp = a.pulp ? &*a.pulp : nullptr;
  parts.balls_on_structure = a.balls_on_structure ? &*a.balls_on_structure : nullptr;
  parts.all.assign(systems.begin(), systems.end());
  parts.all.insert(parts.all.end(), couplings.begin(), couplings.end());
  a.observers.push_back(std::make_unique<TorqueRecord>(parts));
  a.observers.push_back(std::make_unique<ImpactRecord>(parts));
  a.observers.push_back(std::make_unique<EnergyRecord>(parts));
  a.observers.push_back(std::make_unique<ShapeRecord>(parts));
  a.observers.push_back(std::make_unique<ProbeRecord>(parts, probes_));
  a.observers.push_back(std::make_unique<FrameRecord>(parts));
  for (auto& o : a.observers) a.observer_list.push_back(o.get());
  a.everything = parts.all;
  a.everything.insert(a.everything.end(), a.observer_list.begin(), a.observer_list.end());

  RunClock clock;
  if (resuming) {
    const Checkpoint& c = *resume_;
    for (const CheckpointPart& cp : c.parts)
      if (std::none_of(a.everything.begin(), a.everything.end(),
                       [&](const Part* p) { return cp.name == p->name(); }))
        throw Error(fmt::format("the checkpoint holds the state of a {} this scenario does not have",
                                cp.name));
    for (Part* p : a.everything) load_part(c, *p);
    clock = c.clock;
    scheduler.after_restore();
    ++clock.restarts;
  }
  for (Observer* o : a.observer_list) o->open();
  if (!resuming) {
    scheduler.initialise(0.0);
    for (Observer* o : a.observer_list) o->start();
    clock.next_checkpoint_s = s.checkpoint.interval_s;
  }
  const double dt = scheduler.dt_s();
  if (s.checkpoint.interval_s > 0.0 && clock.next_checkpoint_s <= 0.0)
    clock.next_checkpoint_s = static_cast<double>(clock.step) * dt + s.checkpoint.interval_s;
  resume_.reset();

  auto last_checkpoint = wall_start;
  auto write_checkpoint_now = [&](double t) {
    Checkpoint c;
    c.millsim_version = MILLSIM_VERSION;
    c.scenario_source = s.source;
    c.scenario_text = s.canonical_text;
    c.time_s = t;
    c.clock = clock;
    c.clock.wall_time_s = clock.wall_time_s + seconds_since(wall_start);
    for (const Part* p : a.everything) save_part(c, *p);
    // Over ranks each writes its own state into the run folder (rank 0's is checkpoint.bin).
    write_checkpoint(options.out_dir, c, comm.rank());
    last_checkpoint = WallClock::now();
  };

  const long long total_steps = info_.steps;
  const long long first_step = clock.step;
  const bool spread = comm.size() > 1;
  const bool report = options.progress && options.report;
  bool interrupted = false;
  double t = static_cast<double>(clock.step) * dt;
  while (clock.step < total_steps) {
    bool stop = options.stop_requested && options.stop_requested->load();
    // Over ranks the signal reaches each at its own step: they agree every 16 steps.
    if (spread) stop = clock.step % 16 == 0 && comm.any(stop);
    if (stop) {
      interrupted = true;
      break;
    }
    ++clock.step;
    t = static_cast<double>(clock.step) * dt;
    const bool outer_stepped = scheduler.step(clock.step, a.observer_list);
    for (Part* p : parts.all) p->after_run_step(t, dt);
    const double angle = drive_.angle_at(t);
    for (Observer* o : a.observer_list) o->observe(t, angle, outer_stepped);
    bool checkpoint_due = false;
    if (s.checkpoint.interval_s > 0.0 && t >= clock.next_checkpoint_s - 1e-12) {
      clock.next_checkpoint_s += s.checkpoint.interval_s;
      checkpoint_due = true;
    }
    if (s.checkpoint.wall_interval_s > 0.0) {
      bool wall_due = seconds_since(last_checkpoint) >= s.checkpoint.wall_interval_s;
      // Each rank has its own clock: over ranks they agree every 16 steps.
      if (spread) wall_due = clock.step % 16 == 0 && comm.any(wall_due);
      if (wall_due) checkpoint_due = true;
    }
    if (checkpoint_due && clock.step < total_steps) write_checkpoint_now(t);
    if (report)
      options.report({Progress::Stage::running, clock.step, first_step, total_steps, t,
                      s.end_time_s});
  }
  if (report)
    options.report({Progress::Stage::done, clock.step, first_step, total_steps, t, s.end_time_s});
  // The checkpoint comes before the closing rows and frame, so that a resumed run drops them and
  // its files continue exactly as an uninterrupted run's would.
  if (s.checkpoint.at_end) write_checkpoint_now(t);
  for (Observer* o : a.observer_list) o->finish(t);

  const double elapsed_s = std::max(seconds_since(wall_start), 1e-9);
  nlohmann::json j;
  summarise_build(j);
  j["completed"] = !interrupted;
  j["end_time_s"] = t;
  j["steps"] = clock.step;
  j["dt_s"] = dt;
  j["wall_time_s"] = clock.wall_time_s + seconds_since(wall_start);
  j["restarts"] = clock.restarts;
  // Throughput of this part of the run (a resumed run's earlier parts are not timed here).
  const double steps_done = static_cast<double>(clock.step - first_step);
  j["ball_steps_per_s"] = steps_done * static_cast<double>(info_.balls) / elapsed_s;
  if (fe_)
    j["element_steps_per_s"] = steps_done * fe_substeps_ * static_cast<double>(info_.fe_elements) /
                               elapsed_s;
  if (pulp_)
    j["pulp_particle_steps_per_s"] = steps_done / scheduler.rate(*a.pulp) *
                                     static_cast<double>(info_.pulp_particles) / elapsed_s;
  if (!couplings.empty()) j["time_split_s"] = scheduler.timing();
  for (const Part* p : a.everything) p->summarise(j);
  io::write_json_atomic(out / "summary.json", j);
  return j;
}

}  // namespace millsim::sim
