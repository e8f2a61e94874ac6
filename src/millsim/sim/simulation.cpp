#include "millsim/sim/simulation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "millsim/core/error.hpp"
#include "millsim/parallel/mpi.hpp"

namespace millsim::sim {

Simulation::Simulation(Scenario scenario)
    : scenario_(std::move(scenario)), comm_(&parallel::world()) {
  const Scenario& s = scenario_;
  drive_ = DriveProfile{s.omega_rad_s(), s.drive.start_time_s, s.drive.ramp_time_s};
  info_.critical_speed_rpm = s.drive.critical_speed_rpm;
  info_.speed_rpm = s.drive.speed_rpm;
  // Over ranks the FE lining's ties would join nodes of the first and the last slab.
  if (s.drum.periodic && s.structure.fe && comm_->size() > 1)
    throw InputError("mill.axial_boundary", "\"periodic\"",
                     fmt::format("\"end_walls\" with the FE lining (structure.model = \"fe\") "
                                 "on {} ranks: a periodic slice on the FE lining runs on one rank "
                                 "(use threads: run.threads)",
                                 comm_->size()));
  if (s.charge_enabled) build_dem();
  if (s.structure.fe) build_structure();
  if (dem_ && fe_) build_coupling();
  if (s.pulp.enabled) build_pulp();
  if (fe_ && comm_->size() > 1) spread_structure();
}

Simulation::~Simulation() = default;

void Simulation::resume_from(Checkpoint checkpoint) {
  resume_ = std::move(checkpoint);
}

}  // namespace millsim::sim
