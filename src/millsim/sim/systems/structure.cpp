#include <algorithm>

#include "millsim/fem/state_fields.hpp"
#include "millsim/sim/systems/systems.hpp"

namespace millsim::sim {

void StructureSystem::begin_initialise(double t0_s) {
  if (!at_rest_) fe_.initialise(drive_.angle_at(t0_s), drive_.omega_at(t0_s));
}

// The driven surface follows the drive to the sub-step's end, at the speed of its start.
void StructureSystem::end_step(const StepTime& step) {
  fe_.step(step.dt_s, drive_.angle_at(step.end_s), drive_.omega_at(step.start_s));
  torque_sum_Nm_ += fe_.drive_torque_Nm();
}

void StructureSystem::end_substeps(int substeps) {
  torque_Nm_ = torque_sum_Nm_ / substeps;
  torque_sum_Nm_ = 0.0;
}

void StructureSystem::after_run_step(double t_s, double /*dt_s*/) {
  if (!peaks_reset_ && t_s >= settling_time_s_) {
    fe_.reset_peaks();  // lifter peaks over the averaging window, not the start-up
    peaks_reset_ = true;
  }
}

void StructureSystem::save(io::ArchiveWriter& a) const {
  a.field("fe", fe_.state());
  a.field("peaks_reset", peaks_reset_);
}

void StructureSystem::load(io::ArchiveReader& a) {
  fem::FeState s;
  a.field("fe", s);
  fe_.restore(std::move(s));
  a.field("peaks_reset", peaks_reset_);
}

void StructureSystem::summarise(nlohmann::json& j) const {
  // Peak von Mises stress of the lifters (and per lifter) since the averaging window opened
  // (analysis.settling_time_s), or since the start if the run ended before it.
  std::vector<double> per_lifter;
  double lining_peak = 0.0;
  for (std::size_t e = 0; e < fe_.element_count(); ++e) {
    if (!fe_.owns_element(e)) continue;  // over ranks: the maxima below are over the ranks'
    const double vm = fe_.von_mises_peak_Pa()[e];
    if (fe_.region(e) == fem::Region::lining) {
      lining_peak = std::max(lining_peak, vm);
      continue;
    }
    const std::size_t k = static_cast<std::size_t>(std::max(0, fe_.lifter(e)));
    if (per_lifter.size() <= k) per_lifter.resize(k + 1, 0.0);
    per_lifter[k] = std::max(per_lifter[k], vm);
  }
  if (comm_.size() > 1) {
    // A rank owns elements of every lifter only where the lifters span the slabs: size the list
    // alike everywhere first.
    int lifters = 0;
    for (std::size_t e = 0; e < fe_.element_count(); ++e)
      if (fe_.region(e) != fem::Region::lining)
        lifters = std::max(lifters, std::max(0, fe_.lifter(e)) + 1);
    per_lifter.resize(static_cast<std::size_t>(lifters), 0.0);
    for (double& p : per_lifter) p = comm_.max(p);
    lining_peak = comm_.max(lining_peak);
  }
  j["lifter_von_mises_max_Pa"] =
      per_lifter.empty() ? 0.0 : *std::max_element(per_lifter.begin(), per_lifter.end());
  j["lifter_von_mises_max_per_lifter_Pa"] = per_lifter;
  j["lining_von_mises_max_Pa"] = lining_peak;
  j["von_mises_peak_window"] = peaks_reset_ ? "averaging window" : "whole run";
  const fem::FeEnergy f = fe_.energy();
  j["structure_energy_J"] = {{"kinetic", f.kinetic_J},
                             {"strain", f.strain_J},
                             {"hourglass", f.hourglass_J},
                             {"damping", f.damping_J},
                             {"external_work", f.external_work_J},
                             {"drive_work", f.drive_work_J}};
  j["hourglass_energy_fraction"] =
      f.strain_J + f.hourglass_J > 0.0 ? f.hourglass_J / (f.strain_J + f.hourglass_J) : 0.0;
}

}  // namespace millsim::sim
