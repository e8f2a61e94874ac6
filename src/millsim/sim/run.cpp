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
#include "millsim/sim/assembly.hpp"
#include "millsim/sim/simulation.hpp"

namespace millsim::sim {

namespace {

// A folder removed when the run ends (the other ranks' scratch outputs).
struct ScratchGuard {
  std::filesystem::path dir;
  ~ScratchGuard() {
    std::error_code e;
    if (!dir.empty()) std::filesystem::remove_all(dir, e);
  }
};

// Every part of the run restored from a checkpoint of the same scenario; a part the checkpoint
// holds and the run lacks (or the reverse) is an error naming it.
void restore_parts(const Checkpoint& c, RunAssembly& a) {
  for (const CheckpointPart& cp : c.parts)
    if (std::none_of(a.parts().begin(), a.parts().end(),
                     [&](const Part* p) { return cp.name == p->name(); }))
      throw Error(fmt::format("the checkpoint holds the state of a {} this scenario does not have",
                              cp.name));
  for (Part* p : a.parts()) load_part(c, *p);
  a.scheduler().after_restore();
}

// When to checkpoint: every checkpoint.interval_s of simulated time and every
// checkpoint.wall_interval_s of wall-clock time (over ranks the ranks agree every 16 steps).
class Checkpointer {
 public:
  Checkpointer(const Scenario& s, const Comm& comm, const RunAssembly& a, std::filesystem::path dir,
               WallClock::time_point start)
      : s_(s), comm_(comm), a_(a), dir_(std::move(dir)), start_(start), last_(start) {}
  bool due(RunClock& clock, double t_s) {
    bool due = false;
    if (s_.checkpoint.interval_s > 0.0 && t_s >= clock.next_checkpoint_s - 1e-12) {
      clock.next_checkpoint_s += s_.checkpoint.interval_s;
      due = true;
    }
    if (s_.checkpoint.wall_interval_s > 0.0) {
      bool wall_due = seconds_since(last_) >= s_.checkpoint.wall_interval_s;
      if (comm_.size() > 1) wall_due = clock.step % 16 == 0 && comm_.any(wall_due);
      due = due || wall_due;
    }
    return due;
  }
  // Over ranks each writes its own state into the run folder (rank 0's is checkpoint.bin).
  void write(const RunClock& clock, double t_s) {
    Checkpoint c;
    c.millsim_version = MILLSIM_VERSION;
    c.scenario_source = s_.source;
    c.scenario_text = s_.canonical_text;
    c.time_s = t_s;
    c.clock = clock;
    c.clock.wall_time_s = clock.wall_time_s + seconds_since(start_);
    for (const Part* p : a_.parts()) save_part(c, *p);
    write_checkpoint(dir_, c, comm_.rank());
    last_ = WallClock::now();
  }

 private:
  const Scenario& s_;
  const Comm& comm_;
  const RunAssembly& a_;
  std::filesystem::path dir_;
  WallClock::time_point start_, last_;
};

// A stop asked for by a signal; over ranks it reaches each at its own step, so they agree every
// 16 steps.
bool stop_now(const RunOptions& options, const Comm& comm, long long step) {
  const bool stop = options.stop_requested && options.stop_requested->load();
  return comm.size() > 1 ? step % 16 == 0 && comm.any(stop) : stop;
}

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
  io::write_file_atomic(out / "scenario.toml",
                        "# Every key of the run's scenario, defaults included (" +
                            s.source.string() + ")\n" + s.canonical_text);
  const auto wall_start = WallClock::now();

  RunAssembly a(s, drive_, comm, folder,
                {dem_.get(), fe_.get(), pulp_.get(), contact_.get(), &probes_, info_.pulp_particles,
                 structure_settled_});
  Scheduler& scheduler = a.scheduler();
  const double dt = scheduler.dt_s();
  RunClock clock;
  if (resuming) {
    restore_parts(*resume_, a);
    clock = resume_->clock;
    ++clock.restarts;
    resume_.reset();
  }
  for (Observer* o : a.observers()) o->open();
  if (!resuming) {
    scheduler.initialise(0.0);
    for (Observer* o : a.observers()) o->start();
    clock.next_checkpoint_s = s.checkpoint.interval_s;
  }
  if (s.checkpoint.interval_s > 0.0 && clock.next_checkpoint_s <= 0.0)
    clock.next_checkpoint_s = static_cast<double>(clock.step) * dt + s.checkpoint.interval_s;

  Checkpointer checkpoints(s, comm, a, options.out_dir, wall_start);
  const long long total_steps = info_.steps;
  const long long first_step = clock.step;
  const bool report = options.progress && options.report;
  bool interrupted = false;
  double t = static_cast<double>(clock.step) * dt;
  while (clock.step < total_steps) {
    if (stop_now(options, comm, clock.step)) {
      interrupted = true;
      break;
    }
    ++clock.step;
    t = static_cast<double>(clock.step) * dt;
    const bool outer_stepped = scheduler.step(clock.step, a.observers());
    for (Part* p : a.physics()) p->after_run_step(t, dt);
    const double angle = drive_.angle_at(t);
    for (Observer* o : a.observers()) o->observe(t, angle, outer_stepped);
    if (checkpoints.due(clock, t) && clock.step < total_steps) checkpoints.write(clock, t);
    if (report)
      options.report(
          {Progress::Stage::running, clock.step, first_step, total_steps, t, s.end_time_s});
  }
  if (report)
    options.report({Progress::Stage::done, clock.step, first_step, total_steps, t, s.end_time_s});
  // The checkpoint comes before the closing rows and frame, so that a resumed run drops them and
  // its files continue exactly as an uninterrupted run's would.
  if (s.checkpoint.at_end) checkpoints.write(clock, t);
  for (Observer* o : a.observers()) o->finish(t);

  nlohmann::json j;
  summarise_build(j);
  j["completed"] = !interrupted;
  j["end_time_s"] = t;
  j["steps"] = clock.step;
  j["dt_s"] = dt;
  j["wall_time_s"] = clock.wall_time_s + seconds_since(wall_start);
  j["restarts"] = clock.restarts;
  // Throughput of this part of the run (a resumed run's earlier parts are not timed here).
  const double elapsed_s = std::max(seconds_since(wall_start), 1e-9);
  const double steps_done = static_cast<double>(clock.step - first_step);
  j["ball_steps_per_s"] = steps_done * static_cast<double>(info_.balls) / elapsed_s;
  if (fe_)
    j["element_steps_per_s"] =
        steps_done * fe_substeps_ * static_cast<double>(info_.fe_elements) / elapsed_s;
  if (pulp_)
    j["pulp_particle_steps_per_s"] =
        steps_done / a.pulp_rate() * static_cast<double>(info_.pulp_particles) / elapsed_s;
  if (a.coupled()) j["time_split_s"] = scheduler.timing();
  for (const Part* p : a.parts()) p->summarise(j);
  io::write_json_atomic(out / "summary.json", j);
  return j;
}

}  // namespace millsim::sim
