// Balls on an FE structure at rest, coupled both ways and stepped by the Scheduler (the DEM-FEM
// tests): the structure is initialised by the caller, the balls by initialise().
#pragma once

#include "millsim/core/comm.hpp"
#include "millsim/sim/couplings/couplings.hpp"
#include "millsim/sim/scheduler.hpp"

namespace millsim::test {

class DemFemPair {
 public:
  DemFemPair(dem::DemSystem& dem, fem::FeSystem& fe, coupling::DemFemContact& contact)
      : balls_(dem, at_rest_, comm_),
        structure_(fe, at_rest_, comm_, kNever, /*at_rest=*/true),
        contact_(balls_, structure_, contact, at_rest_, kNever),
        scheduler_({&balls_, &structure_}) {
    scheduler_.couple({&contact_});
  }
  void initialise() { scheduler_.initialise(0.0); }
  void step() { scheduler_.step(++steps_, {}); }
  int substeps() const { return scheduler_.rate(structure_); }

 private:
  static constexpr double kNever = 1e300;
  millsim::SerialComm comm_;
  sim::DriveProfile at_rest_;
  sim::BallsSystem balls_;
  sim::StructureSystem structure_;
  sim::BallsOnStructure contact_;
  sim::Scheduler scheduler_;
  long long steps_ = 0;
};

}  // namespace millsim::test
