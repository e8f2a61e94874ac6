// Multi-rate stepping of the balls (DEM) and the structure (FEM) on one clock (DESIGN.md sec. 4,
// docs/theory.md sec. 12). One macro step of the DEM, of length Δt, holds n structure sub-steps
// of Δt/n. The coupling forces are evaluated once per macro step, at its end, from both systems'
// positions at that time, and held constant over the next macro step's sub-steps (zero-order
// hold). The impulse the structure receives, Σ F Δt/n over n sub-steps, equals the balls'
// impulse F Δt exactly, so linear and angular momentum are exchanged without error; what the hold
// changes is only when, within Δt, the structure feels the load. Lock-step is n = 1 with Δt the
// smaller of the two stable steps.
#pragma once

#include <functional>
#include <vector>

#include "millsim/coupling/dem_fem.hpp"
#include "millsim/coupling/sph_fem.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/fem/system.hpp"
#include "millsim/sim/drive.hpp"

namespace millsim::sim {

class DemFemStepper {
 public:
  // The systems are owned elsewhere and must outlive the stepper. substeps >= 1.
  DemFemStepper(dem::DemSystem& dem, fem::FeSystem& fe, coupling::DemFemContact& contact,
                DriveProfile drive, int substeps);

  // The first coupling evaluation and the DEM's first force evaluation at time t0, with both
  // systems at their initial states (fe.initialise() already called). Not after a restore: the
  // held loads are then recomputed by restore_loads().
  void initialise(double t0_s);
  // After both systems and the contact were restored from a checkpoint taken after a macro step:
  // the held loads of that step, recomputed from the restored contact state.
  void restore_loads();

  // One macro step from t to t + Δt (Δt = dem.dt_s()). on_substep(t_a) runs after each structure
  // sub-step that started at t_a (probes).
  void step(double t_s, const std::function<void(double)>& on_substep = {});

  // The pulp's kick on the structure (coupling::SphFemCoupling::apply_kick, kick_s seconds of
  // its held load) in the first sub-step of the next step() only.
  void kick_next_step(coupling::SphFemCoupling* pulp, double kick_s) {
    kick_ = pulp;
    kick_s_ = kick_s;
  }

  int substeps() const { return substeps_; }
  // The structure's drive torque averaged over the last macro step's sub-steps (N m).
  double structure_drive_torque_Nm() const { return structure_torque_Nm_; }
  // Wall-clock seconds spent in each part since construction (the benchmark's time split).
  struct Timing {
    double dem_s = 0.0, fem_s = 0.0, coupling_s = 0.0;
  };
  const Timing& timing() const { return timing_; }

 private:
  void evaluate_coupling(double t_s);

  dem::DemSystem& dem_;
  fem::FeSystem& fe_;
  coupling::DemFemContact& contact_;
  DriveProfile drive_;
  int substeps_ = 1;
  std::vector<Vec3> held_N_;  // coupling loads on the surface nodes, held over the sub-steps
  coupling::SphFemCoupling* kick_ = nullptr;
  double kick_s_ = 0.0;
  double structure_torque_Nm_ = 0.0;
  Timing timing_;
};

}  // namespace millsim::sim
