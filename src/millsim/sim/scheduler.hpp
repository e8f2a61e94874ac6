// The step loop of every run: one mechanism for any set of systems and couplings
// (docs/architecture.md sec. 3). The Scheduler forms the multi-rate groups from the steps the
// systems report:
// - the run's step Δt is that of the system that sets the clock (the balls), else the smallest;
// - a system that sub-steps (the structure) takes n = ⌈Δt / its step⌉ sub-steps of Δt/n in each
//   run step, first;
// - the clock's system then takes its step;
// - any other system (the pulp) takes one step of n Δt every n run steps, n = ⌊its step / Δt⌋,
//   at the end of the n-th.
// Couplings act at fixed exchange points of each step (sim/part.hpp); observers read after.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "millsim/sim/part.hpp"

namespace millsim::sim {

// Sub-steps of a faster system within a run step, and run steps within a slower system's step.
int substeps_within(double run_dt_s, double fast_dt_s);
int run_steps_per_step(double slow_dt_s, double run_dt_s);

class Scheduler {
 public:
  // systems: in the order their drive torques are summed. They must outlive the scheduler.
  explicit Scheduler(std::vector<System*> systems);
  // The couplings, in the order they act at each exchange point (after the groups are formed:
  // a coupling may need its systems' steps).
  void couple(std::vector<Coupling*> couplings);

  double dt_s() const { return dt_s_; }
  // Sub-steps of a sub-stepping system, run steps per step of a slower one (1 otherwise).
  int rate(const System& system) const;
  double step_of_s(const System& system) const;  // that system's own step in this run

  // The first evaluation of every system and coupling, at t0_s.
  void initialise(double t0_s);
  // After the parts were restored from a checkpoint: the couplings' held loads.
  void after_restore();
  // Run step number `step` (counted from 1), from (step − 1) Δt to step Δt. observers get each
  // sub-step's start time. Returns whether a slower system stepped in it.
  bool step(long long step, const std::vector<Observer*>& observers);

  // The torque the drive supplies through all systems in the last run step (N m).
  double drive_torque_Nm() const;
  // Wall-clock seconds spent in each part (system or coupling) since construction.
  const std::map<std::string, double>& timing() const { return seconds_; }

 private:
  struct Member {
    System* system;
    int rate;  // sub-steps per run step (inner), run steps per step (outer), 1 (clock)
  };
  void step_system(System& s, const StepTime& st, int substep);
  double& seconds_of(const System& s);
  std::vector<System*> systems_;
  std::vector<Coupling*> couplings_;
  std::vector<Member> inner_, outer_;
  System* clock_ = nullptr;
  double dt_s_ = 0.0;
  std::map<std::string, double> seconds_;
  // Each part's entry of seconds_, found once (no lookup by name in the step loop).
  std::vector<double*> system_seconds_, coupling_seconds_;
};

}  // namespace millsim::sim
