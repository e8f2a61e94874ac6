// The energy balance of a run: the ledgers of the balls (with the work their couplings do on
// them), the structure, the exchange between the two and the pulp, the columns of energy.csv,
// and the balance residuals (docs/theory.md, energy balance).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "millsim/dem/system.hpp"
#include "millsim/fem/system.hpp"
#include "millsim/sph/system.hpp"

namespace millsim::analysis {

// What the parts of a run hold at one instant. The charge's budget is the DEM's, with the
// contacts on the FE structure counted as wall contacts and the pulp's work on the balls booked
// as work supplied to the charge.
struct Ledgers {
  dem::EnergyBudget charge;
  double rigid_wall_work_J = 0.0;  // the rigid walls' drive work alone (the DEM's own)
  std::optional<fem::FeEnergy> structure;
  // Balls on the FE structure: the two sides' views of the contact work (they cancel up to the
  // multi-rate exchange error), less the pulp's work on the structure.
  std::optional<double> exchange_J;
  std::optional<sph::SphEnergy> pulp;
};

// Supplied less accounted energy of the charge between two instants.
double charge_residual_J(const dem::EnergyBudget& from, const dem::EnergyBudget& to);

// The references the balance is measured from, kept in checkpoints.
struct EnergyReferences {
  dem::EnergyBudget start, drive_start;
  bool drive_started = false;
  double structure_kinetic0_J = 0.0;  // the structure's kinetic energy at the start
  double pulp_potential0_J = 0.0;
  double total_supplied_start_J = 0.0, total_residual_start_J = 0.0;
};

class EnergyBalance {
 public:
  // At the run's start. structure_at_rest: the structure's initial kinetic energy is not counted
  // (it settled with the charge before the start). drive_started: the drive runs from the start.
  void start(const Ledgers& l, bool structure_at_rest, bool drive_started);
  // When the drive starts (the balance errors are measured from there).
  void start_drive(const Ledgers& l);
  bool drive_started() const { return refs_.drive_started; }

  std::vector<std::string> columns(const Ledgers& l) const;
  std::vector<double> row(double t_s, const Ledgers& l) const;
  // Relative balance error since the drive started (NaN before it or without drive work): of
  // the coupled mill as one system when balls run on the structure, else of the charge.
  double balance_error(const Ledgers& l) const;
  double charge_balance_error(const Ledgers& l) const;

  const EnergyReferences& references() const { return refs_; }
  void restore(const EnergyReferences& refs) { refs_ = refs; }

 private:
  double structure_residual_J(const fem::FeEnergy& f) const;
  static double total_supplied_J(const Ledgers& l);
  double total_residual_J(const Ledgers& l) const;
  EnergyReferences refs_;
};

template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, EnergyReferences>
void members(A& a, S& r) {
  a.field("start", r.start);
  a.field("drive_start", r.drive_start);
  a.field("drive_started", r.drive_started);
  a.field("structure_kinetic0_J", r.structure_kinetic0_J);
  a.field("pulp_potential0_J", r.pulp_potential0_J);
  a.field("total_supplied_start_J", r.total_supplied_start_J);
  a.field("total_residual_start_J", r.total_residual_start_J);
}

}  // namespace millsim::analysis
