#include "millsim/dem/state_fields.hpp"
#include "millsim/sim/observers/observers.hpp"

namespace millsim::sim {

analysis::Ledgers EnergyRecord::ledgers() const {
  analysis::Ledgers l;
  for (const Part* part : p_.all) part->add_to_ledgers(l);
  return l;
}

// The ledgers the parts keep decide the columns (before the first evaluation, so without asking
// the parts for their values).
void EnergyRecord::open() {
  analysis::Ledgers kept;
  if (p_.structure) kept.structure = fem::FeEnergy{};
  if (p_.balls_on_structure) kept.exchange_J = 0.0;
  if (p_.pulp) kept.pulp = sph::SphEnergy{};
  csv_ = p_.folder.open_csv("energy.csv", balance_.columns(kept), mark_);
}

void EnergyRecord::start() {
  const bool at_rest = p_.structure && p_.structure->at_rest();
  const analysis::Ledgers l = ledgers();
  balance_.start(l, at_rest, p_.scenario.drive.start_time_s <= 0.0);
  csv_->write_row(balance_.row(0.0, l));
  next_row_s_ = p_.scenario.output.energy_interval_s;
}

void EnergyRecord::observe(double t_s, double /*angle_rad*/, bool /*outer_stepped*/) {
  if (!balance_.drive_started() && t_s >= p_.scenario.drive.start_time_s)
    balance_.start_drive(ledgers());
  if (t_s >= next_row_s_ - 1e-12) {
    csv_->write_row(balance_.row(t_s, ledgers()));
    next_row_s_ += p_.scenario.output.energy_interval_s;
  }
}

void EnergyRecord::finish(double t_s) {
  csv_->write_row(balance_.row(t_s, ledgers()));
  csv_->flush();
}

void EnergyRecord::save(io::ArchiveWriter& a) const {
  a.field("references", balance_.references());
  a.field("next_row_s", next_row_s_);
  a.field("csv", io::mark_of(*csv_));
}

void EnergyRecord::load(io::ArchiveReader& a) {
  analysis::EnergyReferences refs;
  a.field("references", refs);
  balance_.restore(refs);
  a.field("next_row_s", next_row_s_);
  a.field("csv", mark_);
}

void EnergyRecord::summarise(nlohmann::json& j) const {
  const analysis::Ledgers l = ledgers();
  const dem::EnergyBudget& e = l.charge;
  const dem::EnergyBudget& s = balance_.references().drive_start;
  j["energy_balance_error"] = balance_.balance_error(l);
  if (l.exchange_J) j["charge_energy_balance_error"] = balance_.charge_balance_error(l);
  j["energy_J"] = {{"drive_work", e.drive_work_J - s.drive_work_J},
                   {"kinetic_change", e.kinetic_J - s.kinetic_J},
                   {"potential_change", e.potential_J - s.potential_J},
                   {"elastic_change", e.elastic_J - s.elastic_J},
                   {"dissipated_normal", e.dissipated_normal_J - s.dissipated_normal_J},
                   {"dissipated_tangential", e.dissipated_tangential_J - s.dissipated_tangential_J},
                   {"dissipated_rolling", e.dissipated_rolling_J - s.dissipated_rolling_J}};
  if (l.pulp) {
    const sph::SphEnergy& pe = *l.pulp;
    j["pulp_energy_J"] = {
        {"kinetic", pe.kinetic_J},
        {"potential_change", pe.potential_J - balance_.references().pulp_potential0_J},
        {"internal", pe.internal_J},
        {"wall_work", pe.wall_work_J},
        {"dissipated", pe.dissipated_J}};
  }
}

}  // namespace millsim::sim
