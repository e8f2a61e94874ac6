#include "millsim/dem/state_fields.hpp"
#include "millsim/sim/systems/systems.hpp"

namespace millsim::sim {

void BallsSystem::begin_initialise(double t0_s) {
  dem_.set_wall_motion(drive_.angle_at(t0_s), drive_.omega_at(t0_s));
}

void BallsSystem::end_initialise(double /*t0_s*/) {
  dem_.initialise();
}

void BallsSystem::begin_step(const StepTime& step) {
  dem_.begin_step(drive_.angle_at(step.end_s), drive_.omega_at(step.end_s));
}

void BallsSystem::end_step(const StepTime& /*step*/) {
  dem_.end_step();
}

void BallsSystem::add_to_ledgers(analysis::Ledgers& l) const {
  l.charge = dem_.energy();
  l.rigid_wall_work_J = l.charge.drive_work_J;
}

void BallsSystem::save(io::ArchiveWriter& a) const {
  a.field("dem", dem_.state());
}

void BallsSystem::load(io::ArchiveReader& a) {
  dem::DemState s;
  a.field("dem", s);
  dem_.restore(std::move(s));
}

void BallsSystem::summarise(nlohmann::json& j) const {
  if (comm_.size() > 1) {
    std::vector<long long> owned(static_cast<std::size_t>(comm_.size()), 0);
    owned[static_cast<std::size_t>(comm_.rank())] = static_cast<long long>(dem_.owned_count());
    comm_.sum(owned);
    j["rank_balls"] = owned;  // balls each rank owned at the end
    j["rank_slab_cuts_m"] = dem_.slabs().cuts_m();
  }
  j["neighbour_rebuilds"] = dem_.neighbour_rebuilds();
}

}  // namespace millsim::sim
