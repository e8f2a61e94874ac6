#include "millsim/sim/couplings/couplings.hpp"

namespace millsim::sim {

// Over ranks each rank's share of the pulp's load on the structure goes to the nodes' owners.
void PulpOnStructure::gather() {
  fem::FeSystem& fe = structure_.fe();
  coupling_.gather(pulp_.pulp().system(),
                   [&fe](std::vector<Vec3>& loads) { fe.gather_surface_loads(loads); });
}

void PulpOnStructure::after_initialise(const System& system) {
  if (&system == &pulp_) gather();
}

void PulpOnStructure::after_restore() {
  gather();
}

// The first SPH step of the run gives the structure half its kick, as the balls get.
void PulpOnStructure::open_period(const System& slower, long long step) {
  if (&slower == &pulp_) kick_s_ = step == 0 ? 0.5 * sph_dt_s_ : sph_dt_s_;
}

void PulpOnStructure::exchange(const System& system, const StepTime& step, int substep) {
  if (&system == &structure_ && substep == 0 && kick_s_ > 0.0)
    coupling_.apply_kick(structure_.fe().contact_surface(), kick_s_, step.dt_s);
  else if (&system == &pulp_)
    coupling_.move_wall(structure_.fe().contact_surface(), drive_.angle_at(step.end_s),
                        drive_.omega_at(step.end_s), sph_dt_s_);
}

void PulpOnStructure::after_step(const System& system, const StepTime& /*step*/, int substep) {
  if (&system == &structure_ && substep == 0 && kick_s_ > 0.0)
    coupling_.book_kick(structure_.fe().contact_surface(), kick_s_);
  else if (&system == &pulp_)
    gather();
}

void PulpOnStructure::end_substeps(const System& system) {
  if (&system == &structure_) kick_s_ = 0.0;
}

// For balls and structure the pulp is an outside supplier, like the drive.
void PulpOnStructure::add_to_ledgers(analysis::Ledgers& l) const {
  if (l.exchange_J) *l.exchange_J -= comm_.sum(coupling_.work_on_structure_J());
}

void PulpOnStructure::save(io::ArchiveWriter& a) const {
  const coupling::SphFemState s = coupling_.state();
  a.field("wall_m", s.wall_m);
  a.field("wall_velocity_m_s", s.wall_velocity_m_s);
  a.field("body_m", s.body_m);
  a.field("omega_rad_s", s.omega_rad_s);
  a.field("work_on_structure_J", s.work_on_structure_J);
}

void PulpOnStructure::load(io::ArchiveReader& a) {
  coupling::SphFemState s;
  a.field("wall_m", s.wall_m);
  a.field("wall_velocity_m_s", s.wall_velocity_m_s);
  a.field("body_m", s.body_m);
  a.field("omega_rad_s", s.omega_rad_s);
  a.field("work_on_structure_J", s.work_on_structure_J);
  coupling_.restore(std::move(s));
}

void PulpOnStructure::summarise(nlohmann::json& j) const {
  j["pulp_work_on_structure_J"] = comm_.sum(coupling_.work_on_structure_J());
}

}  // namespace millsim::sim
