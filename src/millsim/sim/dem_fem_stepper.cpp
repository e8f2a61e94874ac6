#include "millsim/sim/dem_fem_stepper.hpp"

#include <fmt/format.h>

#include "millsim/core/error.hpp"
#include "millsim/core/wall_clock.hpp"

namespace millsim::sim {

DemFemStepper::DemFemStepper(dem::DemSystem& dem, fem::FeSystem& fe,
                             coupling::DemFemContact& contact, DriveProfile drive, int substeps)
    : dem_(dem), fe_(fe), contact_(contact), drive_(drive), substeps_(substeps) {
  if (substeps_ < 1) throw Error("DEM-FEM stepping: at least one structure step per DEM step");
}

void DemFemStepper::evaluate_coupling(double t_s) {
  geometry::Surface& surface = fe_.contact_surface();
  surface.clear_forces();
  try {
    contact_.evaluate(dem_, surface, drive_.angle_at(t_s), drive_.omega_at(t_s), dem_.dt_s(),
                      dem_.external_force_N(), dem_.external_torque_Nm());
  } catch (const InstabilityError& e) {
    // The contact's diagnosis does not know the clock: name the time here.
    throw InstabilityError(
        fmt::format("at t = {:.6g} s (step {}): {}", t_s, dem_.steps(), e.what()));
  }
  fe_.gather_surface_loads(surface.forces_N);  // over ranks: each share to the nodes' owners
  held_N_ = surface.forces_N;
}

void DemFemStepper::initialise(double t0_s) {
  dem_.set_wall_motion(drive_.angle_at(t0_s), drive_.omega_at(t0_s));
  evaluate_coupling(t0_s);
  dem_.initialise();
}

void DemFemStepper::restore_loads() {
  // The contact state holds each contact's force and weights: rebuild the nodal loads from them
  // with the same arithmetic as evaluate() (forces only; the restored surface is where the
  // checkpointed step left it).
  geometry::Surface& surface = fe_.contact_surface();
  surface.clear_forces();
  contact_.reapply_loads(surface);
  fe_.gather_surface_loads(surface.forces_N);
  held_N_ = surface.forces_N;
}

void DemFemStepper::step(double t_s, const std::function<void(double)>& on_substep) {
  const double dt = dem_.dt_s();
  const double dt_fe = dt / substeps_;
  geometry::Surface& surface = fe_.contact_surface();
  double torque = 0.0;
  auto t0 = WallClock::now();
  for (int k = 0; k < substeps_; ++k) {
    const double ta = t_s + k * dt_fe, tb = t_s + (k + 1) * dt_fe;
    surface.forces_N = held_N_;
    const bool kick = kick_ && k == 0;
    if (kick) kick_->apply_kick(surface, kick_s_, dt_fe);
    fe_.step(dt_fe, drive_.angle_at(tb), drive_.omega_at(ta));
    if (kick) kick_->book_kick(surface, kick_s_);
    torque += fe_.drive_torque_Nm();
    if (on_substep) on_substep(ta);
  }
  structure_torque_Nm_ = torque / substeps_;
  kick_ = nullptr;
  timing_.fem_s += seconds_since(t0);
  const double t_end = t_s + dt;
  t0 = WallClock::now();
  dem_.begin_step(drive_.angle_at(t_end), drive_.omega_at(t_end));
  timing_.dem_s += seconds_since(t0);
  t0 = WallClock::now();
  evaluate_coupling(t_end);
  timing_.coupling_s += seconds_since(t0);
  t0 = WallClock::now();
  dem_.end_step();
  timing_.dem_s += seconds_since(t0);
  t0 = WallClock::now();
  contact_.book_step(dem_.balls(), dt);
  timing_.coupling_s += seconds_since(t0);
}

}  // namespace millsim::sim
