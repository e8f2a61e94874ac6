#include <fmt/format.h>

#include "millsim/core/error.hpp"
#include "millsim/coupling/state_fields.hpp"
#include "millsim/sim/couplings/couplings.hpp"

namespace millsim::sim {

void BallsOnStructure::evaluate(double t_s) {
  dem::DemSystem& dem = balls_.dem();
  fem::FeSystem& fe = structure_.fe();
  geometry::Surface& surface = fe.contact_surface();
  surface.clear_forces();
  try {
    contact_.evaluate(dem, surface, drive_.angle_at(t_s), drive_.omega_at(t_s), dem.dt_s(),
                      dem.external_force_N(), dem.external_torque_Nm());
  } catch (const InstabilityError& e) {
    // The contact's diagnosis does not know the clock: name the time here.
    throw InstabilityError(
        fmt::format("at t = {:.6g} s (step {}): {}", t_s, dem.steps(), e.what()));
  }
  fe.gather_surface_loads(surface.forces_N);  // over ranks: each share to the nodes' owners
  held_N_ = surface.forces_N;
}

void BallsOnStructure::exchange_initial(const System& system, double t0_s) {
  if (&system == &balls_) evaluate(t0_s);
}

void BallsOnStructure::after_restore() {
  // The contact state holds each contact's force and weights: the nodal loads rebuilt from them
  // with the same arithmetic as the evaluation (the restored surface is where the step left it).
  fem::FeSystem& fe = structure_.fe();
  geometry::Surface& surface = fe.contact_surface();
  surface.clear_forces();
  contact_.reapply_loads(surface);
  fe.gather_surface_loads(surface.forces_N);
  held_N_ = surface.forces_N;
}

void BallsOnStructure::exchange(const System& system, const StepTime& step, int /*substep*/) {
  if (&system == &structure_)
    structure_.fe().contact_surface().forces_N = held_N_;
  else if (&system == &balls_)
    evaluate(step.end_s);
}

void BallsOnStructure::after_step(const System& system, const StepTime& /*step*/, int /*substep*/) {
  if (&system == &balls_) contact_.book_step(balls_.dem().balls(), balls_.dem().dt_s());
}

void BallsOnStructure::after_run_step(double t_s, double dt_s) {
  if (t_s > settling_time_s_) {
    structure_torque_integral_Nms_ += structure_.drive_torque_Nm() * dt_s;
    contact_torque_integral_Nms_ += contact_.drive_torque_Nm() * dt_s;
    window_s_ += dt_s;
  }
}

// The contacts count as the charge's wall contacts: their springs, their dissipation and the
// work the moving structure does on the balls.
void BallsOnStructure::add_to_ledgers(analysis::Ledgers& l) const {
  const coupling::DemFemEnergy c = contact_.energy();
  l.charge.elastic_J += c.elastic_J;
  l.charge.dissipated_normal_J += c.dissipated_normal_J;
  l.charge.dissipated_tangential_J += c.dissipated_tangential_J;
  l.charge.dissipated_rolling_J += c.dissipated_rolling_J;
  l.charge.drive_work_J += c.work_on_balls_J;
  l.exchange_J = contact_.energy().work_on_balls_J + structure_.fe().energy().coupling_work_J;
}

void BallsOnStructure::save(io::ArchiveWriter& a) const {
  a.field("contact", contact_.state());
  a.field("structure_torque_integral_Nms", structure_torque_integral_Nms_);
  a.field("contact_torque_integral_Nms", contact_torque_integral_Nms_);
  a.field("window_s", window_s_);
}

void BallsOnStructure::load(io::ArchiveReader& a) {
  coupling::DemFemState s;
  a.field("contact", s);
  contact_.restore(std::move(s));
  a.field("structure_torque_integral_Nms", structure_torque_integral_Nms_);
  a.field("contact_torque_integral_Nms", contact_torque_integral_Nms_);
  a.field("window_s", window_s_);
}

void BallsOnStructure::summarise(nlohmann::json& j) const {
  // The torque the structure's driven surface takes against the torque of the contact forces
  // the charge puts on it, averaged over the window: equal when the structure holds no changing
  // angular momentum (docs/theory.md sec. 12).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  j["torque_structure_drive_mean_Nm"] =
      window_s_ > 0.0 ? structure_torque_integral_Nms_ / window_s_ : nan;
  j["torque_structure_contact_mean_Nm"] =
      window_s_ > 0.0 ? contact_torque_integral_Nms_ / window_s_ : nan;
  j["structure_contacts"] = contact_.contacts();
}

}  // namespace millsim::sim
