#include "millsim/sim/assembly.hpp"

namespace millsim::sim {

RunAssembly::RunAssembly(const Scenario& s, const DriveProfile& drive, const Comm& comm,
                         const io::RunFolder& folder, const BuiltParts& b) {
  const double settling = s.torque.settling_time_s;
  std::vector<System*> systems;
  if (b.dem) systems.push_back(&balls_.emplace(*b.dem, drive, comm));
  if (b.pulp)
    systems.push_back(&pulp_.emplace(*b.pulp, drive, comm, b.pulp_particles, settling,
                                     s.pulp.max_leaked_fraction));
  if (b.fe)
    systems.push_back(&structure_.emplace(*b.fe, drive, comm, settling, b.structure_at_rest));
  Scheduler& scheduler = scheduler_.emplace(systems);

  std::vector<Coupling*> couplings;
  if (b.contact)
    couplings.push_back(
        &balls_on_structure_.emplace(*balls_, *structure_, *b.contact, drive, settling));
  if (pulp_ && balls_)
    couplings.push_back(&pulp_on_balls_.emplace(*balls_, *pulp_, b.pulp->mutable_system(),
                                                *b.pulp->ball_coupling(),
                                                scheduler.step_of_s(*pulp_), comm, b.pulp));
  if (pulp_ && structure_ && b.pulp->structure_coupling())
    couplings.push_back(&pulp_on_structure_.emplace(*pulp_, *structure_,
                                                    *b.pulp->structure_coupling(), drive,
                                                    scheduler.step_of_s(*pulp_), comm));
  scheduler.couple(couplings);
  coupled_ = !couplings.empty();

  RunParts& parts = parts_.emplace(
      RunParts{s, drive, comm, folder, scheduler, nullptr, nullptr, nullptr, nullptr, nullptr, {}});
  parts.balls = balls_ ? &*balls_ : nullptr;
  parts.structure = structure_ ? &*structure_ : nullptr;
  parts.pulp = pulp_ ? &*pulp_ : nullptr;
  parts.balls_on_structure = balls_on_structure_ ? &*balls_on_structure_ : nullptr;
  parts.all.assign(systems.begin(), systems.end());
  parts.all.insert(parts.all.end(), couplings.begin(), couplings.end());

  // In the order they read each step and write at the end.
  owned_observers_.push_back(std::make_unique<TorqueRecord>(parts));
  owned_observers_.push_back(std::make_unique<ImpactRecord>(parts));
  owned_observers_.push_back(std::make_unique<EnergyRecord>(parts));
  owned_observers_.push_back(std::make_unique<ShapeRecord>(parts));
  owned_observers_.push_back(std::make_unique<BedRecord>(parts));
  owned_observers_.push_back(std::make_unique<ProbeRecord>(parts, *b.probes));
  if (s.wear.on() && balls_) {
    owned_observers_.push_back(std::make_unique<WearRecord>(parts));
    parts.wear = static_cast<const WearRecord*>(owned_observers_.back().get());
  }
  owned_observers_.push_back(std::make_unique<FrameRecord>(parts));
  for (auto& o : owned_observers_) observers_.push_back(o.get());
  everything_ = parts.all;
  everything_.insert(everything_.end(), observers_.begin(), observers_.end());
}

}  // namespace millsim::sim
