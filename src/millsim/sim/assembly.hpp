// The parts of one run, composed over what a Simulation built: the systems (in the order their
// drive torques add up), the couplings between them (in the order they act), the scheduler that
// steps them and the observers that read them. The one place that knows which parts a scenario
// has; nothing downstream branches on the combination.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "millsim/sim/observers/observers.hpp"

namespace millsim::sim {

// What the Simulation built; null where the scenario has none.
struct BuiltParts {
  dem::DemSystem* dem = nullptr;
  fem::FeSystem* fe = nullptr;
  PulpModel* pulp = nullptr;
  coupling::DemFemContact* contact = nullptr;  // balls on the FE structure
  const std::vector<analysis::StructureProbe>* probes = nullptr;
  std::size_t pulp_particles = 0;
  bool structure_at_rest = false;  // the structure settled with the charge before the start
};

class RunAssembly {
 public:
  RunAssembly(const Scenario& s, const DriveProfile& drive, const Comm& comm,
              const io::RunFolder& folder, const BuiltParts& built);
  RunAssembly(const RunAssembly&) = delete;
  RunAssembly& operator=(const RunAssembly&) = delete;

  Scheduler& scheduler() { return *scheduler_; }
  // The systems and couplings (their ledgers' order), and with the observers every part of the
  // run (the checkpoint's).
  const std::vector<Part*>& physics() const { return parts_->all; }
  const std::vector<Part*>& parts() const { return everything_; }
  const std::vector<Observer*>& observers() const { return observers_; }
  bool coupled() const { return coupled_; }
  int pulp_rate() const { return pulp_ ? scheduler_->rate(*pulp_) : 1; }

 private:
  std::optional<BallsSystem> balls_;
  std::optional<StructureSystem> structure_;
  std::optional<PulpSystem> pulp_;
  std::optional<BallsOnStructure> balls_on_structure_;
  std::optional<PulpOnBalls> pulp_on_balls_;
  std::optional<PulpOnStructure> pulp_on_structure_;
  std::optional<Scheduler> scheduler_;
  std::optional<RunParts> parts_;
  std::vector<std::unique_ptr<Observer>> owned_observers_;
  std::vector<Observer*> observers_;
  std::vector<Part*> everything_;
  bool coupled_ = false;
};

}  // namespace millsim::sim
