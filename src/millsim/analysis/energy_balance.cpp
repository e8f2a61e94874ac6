#include "millsim/analysis/energy_balance.hpp"

#include <cmath>
#include <limits>

namespace millsim::analysis {

double charge_residual_J(const dem::EnergyBudget& a, const dem::EnergyBudget& b) {
  const double supplied = b.drive_work_J - a.drive_work_J;
  const double accounted = (b.kinetic_J - a.kinetic_J) + (b.potential_J - a.potential_J) +
                           (b.elastic_J - a.elastic_J) +
                           (b.dissipated_normal_J - a.dissipated_normal_J) +
                           (b.dissipated_tangential_J - a.dissipated_tangential_J) +
                           (b.dissipated_rolling_J - a.dissipated_rolling_J);
  return supplied - accounted;
}

// Work done on the structure (drive, gravity, loads, couplings) less what it holds and
// dissipated: zero up to the time integration error.
double EnergyBalance::structure_residual_J(const fem::FeEnergy& f) const {
  return f.drive_work_J + f.external_work_J - f.kinetic_J - f.strain_J - f.hourglass_J -
         f.damping_J + refs_.structure_kinetic0_J;
}

// The work of the drives (rigid walls and the structure's driven surface) and of gravity on the
// structure. For balls and structure the pulp is an outside supplier, like the drive.
double EnergyBalance::total_supplied_J(const Ledgers& l) {
  double w = l.rigid_wall_work_J;
  if (l.structure)
    w += l.structure->drive_work_J + l.structure->external_work_J - l.structure->coupling_work_J;
  return w;
}

// The coupled mill as one system: supplied less stored and dissipated, since the start.
double EnergyBalance::total_residual_J(const Ledgers& l) const {
  return charge_residual_J(refs_.start, l.charge) + structure_residual_J(*l.structure) -
         *l.exchange_J;
}

void EnergyBalance::start(const Ledgers& l, bool structure_at_rest, bool drive_started) {
  if (l.structure) refs_.structure_kinetic0_J = structure_at_rest ? 0.0 : l.structure->kinetic_J;
  if (l.pulp) refs_.pulp_potential0_J = l.pulp->potential_J;
  refs_.start = l.charge;
  refs_.drive_start = refs_.start;
  refs_.total_supplied_start_J = 0.0;
  refs_.total_residual_start_J = 0.0;
  refs_.drive_started = drive_started;
}

void EnergyBalance::start_drive(const Ledgers& l) {
  refs_.drive_started = true;
  refs_.drive_start = l.charge;
  if (l.exchange_J) {
    refs_.total_supplied_start_J = total_supplied_J(l);
    refs_.total_residual_start_J = total_residual_J(l);
  }
}

std::vector<std::string> EnergyBalance::columns(const Ledgers& l) const {
  std::vector<std::string> c = {"time_s",
                                "drive_work_J",
                                "kinetic_J",
                                "potential_J",
                                "elastic_J",
                                "dissipated_normal_J",
                                "dissipated_tangential_J",
                                "dissipated_rolling_J",
                                "balance_residual_J"};
  if (l.structure)
    for (const char* n : {"fe_kinetic_J", "fe_strain_J", "fe_hourglass_J", "fe_damping_J",
                          "fe_external_work_J", "fe_drive_work_J", "fe_balance_residual_J"})
      c.emplace_back(n);
  if (l.exchange_J)
    for (const char* n : {"coupling_exchange_J", "total_balance_residual_J"}) c.emplace_back(n);
  if (l.pulp)
    for (const char* n : {"pulp_kinetic_J", "pulp_potential_J", "pulp_internal_J",
                          "pulp_wall_work_J", "pulp_dissipated_J"})
      c.emplace_back(n);
  return c;
}

std::vector<double> EnergyBalance::row(double t_s, const Ledgers& l) const {
  const dem::EnergyBudget& e = l.charge;
  const double residual = charge_residual_J(refs_.start, e);
  std::vector<double> r = {t_s,
                           e.drive_work_J,
                           e.kinetic_J,
                           e.potential_J - refs_.start.potential_J,
                           e.elastic_J,
                           e.dissipated_normal_J,
                           e.dissipated_tangential_J,
                           e.dissipated_rolling_J,
                           residual};
  if (l.structure) {
    const fem::FeEnergy& f = *l.structure;
    r.insert(r.end(), {f.kinetic_J, f.strain_J, f.hourglass_J, f.damping_J, f.external_work_J,
                       f.drive_work_J, structure_residual_J(f)});
  }
  if (l.exchange_J)
    r.insert(r.end(),
             {*l.exchange_J, residual + structure_residual_J(*l.structure) - *l.exchange_J});
  if (l.pulp) {
    const sph::SphEnergy& p = *l.pulp;
    r.insert(r.end(), {p.kinetic_J, p.potential_J - refs_.pulp_potential0_J, p.internal_J,
                       p.wall_work_J, p.dissipated_J});
  }
  return r;
}

double EnergyBalance::charge_balance_error(const Ledgers& l) const {
  const double drive_work = l.charge.drive_work_J - refs_.drive_start.drive_work_J;
  return refs_.drive_started && drive_work > 0.0
             ? std::abs(charge_residual_J(refs_.drive_start, l.charge)) / drive_work
             : std::numeric_limits<double>::quiet_NaN();
}

double EnergyBalance::balance_error(const Ledgers& l) const {
  if (!l.exchange_J) return charge_balance_error(l);
  const double supplied = total_supplied_J(l) - refs_.total_supplied_start_J;
  const double res = total_residual_J(l) - refs_.total_residual_start_J;
  return refs_.drive_started && supplied > 0.0 ? std::abs(res) / supplied
                                               : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace millsim::analysis
