// Multi-rate stepping of the balls (DEM) and the pulp (SPH) on one clock (docs/theory.md sec. 14).
// One SPH step of Δt_s = n Δt holds n DEM steps of Δt. The fluid's load on the balls comes as two
// half kicks (coupling::SphDemCoupling): before the first of the n DEM steps, from the SPH
// evaluation at the start of the SPH step, and after the SPH step, from its evaluation at the end
// (r-RESPA): the balls gain exactly the momentum the fluid's kick-drift-kick gives up. The SPH
// step sees the balls where the n DEM steps left them.
#pragma once

#include <functional>

#include "millsim/coupling/sph_dem.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/sph/system.hpp"

namespace millsim::sim {

class SphDemStepper {
 public:
  // The systems are owned elsewhere and must outlive the stepper. dem_steps_per_sph_step >= 1.
  // Over ranks (dem and sph distributed on the ranks of one Comm) the coupling places every
  // ball's surface from all balls, gathered to every rank at each SPH step, and the fluid's load
  // on a ball is summed over the ranks (coupling::SphDemCoupling::sum_loads).
  SphDemStepper(dem::DemSystem& dem, sph::SphSystem& sph, coupling::SphDemCoupling& coupling,
                int dem_steps_per_sph_step, const Comm* comm = nullptr);

  // The first evaluation of the fluid with the ball surfaces where the balls are (sph.initialise()
  // is called here, after the other walls were placed), and the fluid's load on the balls.
  void initialise();
  // After a restore of both systems from a checkpoint: the fluid's load of the last SPH
  // evaluation, recomputed from the restored state.
  void restore_loads();

  // What the owner adds to a step: the SPH system's other walls placed at the SPH step's end
  // time (move_walls, just before the SPH step), the DEM step itself when the balls are stepped
  // with more than the DEM (advance_balls, e.g. the DEM-FEM stepper; default dem.step with the
  // wall motion given), and what reads the fluid's new state (after_sph, e.g. its load on the
  // FE structure).
  struct Hooks {
    std::function<void()> move_walls, advance_balls, after_sph;
  };
  // One DEM step to the wall motion given; every n-th also the SPH step that ends with it.
  void step(double wall_angle_rad, double wall_omega_rad_s, const Hooks& hooks);

  int dem_steps_per_sph_step() const { return n_; }
  double sph_dt_s() const { return n_ * dem_.dt_s(); }
  // Whether the last step() ended an SPH step (the pulp's state is current).
  bool sph_stepped() const { return sph_stepped_; }

  struct Timing {
    double dem_s = 0.0, sph_s = 0.0, coupling_s = 0.0;
  };
  const Timing& timing() const { return timing_; }

 private:
  // Every ball (gathered over ranks; one rank: the DEM's own).
  const dem::Balls& all_balls();
  void place_balls();  // the balls' surfaces in the fluid where the balls are
  void gather_loads();
  void kick(double pair_dt_s, double correction_dt_s);

  dem::DemSystem& dem_;
  sph::SphSystem& sph_;
  coupling::SphDemCoupling& coupling_;
  const Comm* comm_ = nullptr;  // over ranks; null on one
  dem::Balls all_;              // over ranks: every ball, of the last gather
  std::vector<Index> held_id_;
  std::vector<std::uint8_t> held_owned_;
  int n_ = 1;
  bool sph_stepped_ = false;
  Timing timing_;
};

}  // namespace millsim::sim
