// The parts a run is composed of. A System (balls, pulp, structure) reports its stable step and
// steps itself; a Coupling joins two systems at the exchange points of the step; an Observer
// reads them after each step (torque meter, energy balance, probes, writers). The Scheduler
// (sim/scheduler.hpp) calls them in a fixed order, the same for every combination of parts.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "millsim/analysis/energy_balance.hpp"
#include "millsim/io/archive.hpp"

namespace millsim::sim {

// The interval of one step of a system: from start_s to end_s (end_s − start_s is its step).
struct StepTime {
  double start_s = 0.0, end_s = 0.0;
  double dt_s = 0.0;
};

// What every part gives a checkpoint: its state under its name.
class Part {
 public:
  virtual ~Part() = default;
  virtual const char* name() const = 0;
  virtual void save(io::ArchiveWriter& a) const = 0;
  virtual void load(io::ArchiveReader& a) = 0;
  // The part's results in summary.json (called once, at the end of the run).
  virtual void summarise(nlohmann::json& /*summary*/) const {}
  // Its entries in the energy ledgers (analysis/energy_balance.hpp).
  virtual void add_to_ledgers(analysis::Ledgers& /*ledgers*/) const {}
  // After every run step ending at t_s, whether or not the part stepped in it (diagnostics,
  // averages over the window).
  virtual void after_run_step(double /*t_s*/, double /*dt_s*/) {}
};

// How a system takes part in the multi-rate stepping (docs/architecture.md sec. 3). The run's step is the
// step of the system that sets the clock (the balls, whose contacts the torque resolves), or
// else the smallest one; a system with a larger stable step takes one step every n run steps,
// one with a smaller step takes n sub-steps in each.
class System : public Part {
 public:
  virtual double stable_dt_s() const = 0;
  virtual bool sets_clock() const { return false; }
  // Steps at its own stable step as sub-steps of the run's step, never a longer one.
  virtual bool sub_steps() const { return false; }

  // The first evaluation, at the run's start, in two halves around the couplings'.
  virtual void begin_initialise(double /*t0_s*/) {}
  virtual void end_initialise(double /*t0_s*/) {}
  // One step, in two halves around the couplings' force exchange (Coupling::exchange).
  virtual void begin_step(const StepTime& /*step*/) {}
  virtual void end_step(const StepTime& step) = 0;
  // After the sub-steps of one run step (the systems that sub-step: their mean drive torque).
  virtual void end_substeps(int /*substeps*/) {}
  // The torque about the mill axis the drive supplies through this system (N m), last step.
  virtual double drive_torque_Nm() const { return 0.0; }
};

// A coupling between two systems: the force exchange at the exchange points of their steps,
// its own ledger and state. Each hook receives the system being stepped; a coupling acts only
// where that system is one of its two.
class Coupling : public Part {
 public:
  // The first evaluation: between the halves of a system's initialisation, and after it.
  virtual void exchange_initial(const System& /*system*/, double /*t0_s*/) {}
  virtual void after_initialise(const System& /*system*/) {}
  // After a checkpoint was restored: the held loads, recomputed from the restored state.
  virtual void after_restore() {}
  // Before the first run step of a slower system's step (k run steps per step).
  virtual void open_period(const System& /*slower*/, long long /*step*/) {}
  // Between the halves of a system's step (forces from the positions at its end), and after it.
  virtual void exchange(const System& /*system*/, const StepTime& /*step*/, int /*substep*/) {}
  virtual void after_step(const System& /*system*/, const StepTime& /*step*/, int /*substep*/) {}
  // After the sub-steps of one run step.
  virtual void end_substeps(const System& /*system*/) {}
};

// Reads the parts after each step; the writers, meters and balances of the run.
class Observer : public Part {
 public:
  // Opens the observer's files: new ones, or after load() those of the checkpointed run.
  virtual void open() {}
  // At the run's start (not when it resumes from a checkpoint), after the first evaluation.
  virtual void start() {}
  // After a structure sub-step that started at t_s (probes at the structure's rate).
  virtual void after_substep(double /*t_s*/) {}
  // After every run step ending at t_s, the mill at angle_rad. outer_stepped: a slower system
  // stepped with it (its state is new).
  virtual void observe(double /*t_s*/, double /*angle_rad*/, bool /*outer_stepped*/) {}
  // At the end of the run, before the summary (closing rows, files derived from the records).
  virtual void finish(double /*t_s*/) {}
};

}  // namespace millsim::sim
