#include "millsim/sim/sph_dem_stepper.hpp"

#include "millsim/core/error.hpp"
#include "millsim/core/wall_clock.hpp"

namespace millsim::sim {

SphDemStepper::SphDemStepper(dem::DemSystem& dem, sph::SphSystem& sph,
                             coupling::SphDemCoupling& coupling, int dem_steps_per_sph_step)
    : dem_(dem), sph_(sph), coupling_(coupling), n_(dem_steps_per_sph_step) {
  if (n_ < 1) throw Error("SPH-DEM stepping: at least one DEM step per SPH step");
}

void SphDemStepper::initialise() {
  coupling_.move_surfaces(dem_.balls(), sph_);
  sph_.initialise();
  coupling_.gather(sph_, dem_.balls());
}

void SphDemStepper::restore_loads() { coupling_.gather(sph_, dem_.balls()); }

void SphDemStepper::step(double wall_angle_rad, double wall_omega_rad_s, const Hooks& hooks) {
  const long long phase = dem_.steps() % n_;
  const double dt_sph = sph_dt_s();
  auto t0 = WallClock::now();
  if (phase == 0) coupling_.kick(dem_.mutable_balls(), 0.5 * dt_sph, 0.0);
  timing_.coupling_s += seconds_since(t0);
  t0 = WallClock::now();
  if (hooks.advance_balls)
    hooks.advance_balls();
  else
    dem_.step(wall_angle_rad, wall_omega_rad_s);
  timing_.dem_s += seconds_since(t0);
  sph_stepped_ = phase == n_ - 1;
  if (!sph_stepped_) return;
  t0 = WallClock::now();
  coupling_.move_surfaces(dem_.balls(), sph_);
  if (hooks.move_walls) hooks.move_walls();
  timing_.coupling_s += seconds_since(t0);
  t0 = WallClock::now();
  sph_.step(dt_sph);
  timing_.sph_s += seconds_since(t0);
  t0 = WallClock::now();
  coupling_.gather(sph_, dem_.balls());
  coupling_.kick(dem_.mutable_balls(), 0.5 * dt_sph, dt_sph);
  if (hooks.after_sph) hooks.after_sph();
  timing_.coupling_s += seconds_since(t0);
}

}  // namespace millsim::sim
