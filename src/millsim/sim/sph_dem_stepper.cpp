#include "millsim/sim/sph_dem_stepper.hpp"

#include "millsim/core/error.hpp"
#include "millsim/core/wall_clock.hpp"

namespace millsim::sim {

SphDemStepper::SphDemStepper(dem::DemSystem& dem, sph::SphSystem& sph,
                             coupling::SphDemCoupling& coupling, int dem_steps_per_sph_step,
                             const Comm* comm)
    : dem_(dem),
      sph_(sph),
      coupling_(coupling),
      comm_(comm && comm->size() > 1 ? comm : nullptr),
      n_(dem_steps_per_sph_step) {
  if (n_ < 1) throw Error("SPH-DEM stepping: at least one DEM step per SPH step");
  if (comm_ && !(dem_.distributed() && sph_.distributed()))
    throw Error("SPH-DEM stepping over ranks: the balls and the pulp must both be spread");
}

const dem::Balls& SphDemStepper::all_balls() {
  if (!comm_) return dem_.balls();
  all_ = dem_.gather_balls(-1);
  return all_;
}

void SphDemStepper::place_balls() {
  coupling_.move_surfaces(all_balls(), sph_);
}

// With the balls where the last placement put them (the fluid's evaluation saw them there).
void SphDemStepper::gather_loads() {
  coupling_.gather(sph_, comm_ ? all_ : dem_.balls());
  if (comm_) coupling_.sum_loads(*comm_);
}

void SphDemStepper::kick(double pair_dt_s, double correction_dt_s) {
  if (!comm_) {
    coupling_.kick(dem_.mutable_balls(), pair_dt_s, correction_dt_s);
    return;
  }
  const std::size_t n = dem_.balls().size();
  held_id_.resize(n);
  held_owned_.resize(n);
  for (std::size_t b = 0; b < n; ++b) {
    held_id_[b] = dem_.global_id(b);
    held_owned_[b] = dem_.is_owned(b) ? 1 : 0;
  }
  coupling_.kick_held(dem_.mutable_balls(), held_id_, held_owned_, *comm_, pair_dt_s,
                      correction_dt_s);
}

void SphDemStepper::initialise() {
  place_balls();
  sph_.initialise();
  gather_loads();
}

void SphDemStepper::restore_loads() {
  if (comm_) all_balls();
  gather_loads();
}

void SphDemStepper::step(double wall_angle_rad, double wall_omega_rad_s, const Hooks& hooks) {
  const long long phase = dem_.steps() % n_;
  const double dt_sph = sph_dt_s();
  auto t0 = WallClock::now();
  if (phase == 0) kick(0.5 * dt_sph, 0.0);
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
  place_balls();
  if (hooks.move_walls) hooks.move_walls();
  timing_.coupling_s += seconds_since(t0);
  t0 = WallClock::now();
  sph_.step(dt_sph);
  timing_.sph_s += seconds_since(t0);
  t0 = WallClock::now();
  gather_loads();
  kick(0.5 * dt_sph, dt_sph);
  if (hooks.after_sph) hooks.after_sph();
  timing_.coupling_s += seconds_since(t0);
}

}  // namespace millsim::sim
