// Balls in an SPH fluid held by walls of its own, coupled both ways and stepped by the Scheduler
// with the mill at rest: the set-up of the pulp-ball verification cases.
#pragma once

#include "millsim/core/comm.hpp"
#include "millsim/sim/couplings/couplings.hpp"
#include "millsim/sim/scheduler.hpp"

namespace millsim::sim {

class BallsInFluid {
 public:
  // The systems must outlive this; dem's step is the run's, sph steps every n of them.
  BallsInFluid(dem::DemSystem& dem, sph::SphSystem& sph, coupling::SphDemCoupling& coupling,
               int dem_steps_per_sph_step)
      : balls_(dem, at_rest_, comm_),
        fluid_(sph, dem_steps_per_sph_step * dem.dt_s()),
        scheduler_({&balls_, &fluid_}),
        coupling_(balls_, fluid_, sph, coupling, scheduler_.step_of_s(fluid_), comm_) {
    scheduler_.couple({&coupling_});
  }
  // The balls' first force evaluation, then the fluid's with the balls' surfaces placed.
  void initialise() { scheduler_.initialise(0.0); }
  // One DEM step; returns whether it ended an SPH step.
  bool step() { return scheduler_.step(++steps_, {}); }

 private:
  SerialComm comm_;
  DriveProfile at_rest_;
  BallsSystem balls_;
  FluidSystem fluid_;
  Scheduler scheduler_;
  PulpOnBalls coupling_;
  long long steps_ = 0;
};

}  // namespace millsim::sim
