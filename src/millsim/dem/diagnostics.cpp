// DemSystem's diagnosis when the per-ball screen after an evaluation (ball_is_sound, in
// integrator.cpp with the gather it follows) flags a ball: a non-finite state, a ball outside the
// walls' enclosure, a step beyond the stability limit of its stiffest contact, an overlap beyond
// the safe fraction.
#include "millsim/dem/system.hpp"

#include <fmt/format.h>
#include <cmath>

#include "millsim/core/error.hpp"

namespace millsim::dem {

void DemSystem::check_state() const {
  const std::size_t n = balls_.size();
  const double t = static_cast<double>(steps_) * settings_.dt_s;
  // Each kind of failure is looked for over all balls (in global order) before the next, so the
  // message names the most basic one: a non-finite state, a ball outside the mill, a step beyond
  // the stability limit, an overlap beyond the safe fraction.
  for (std::size_t q = 0; q < n; ++q) {
    const std::size_t b = by_number(q);
    if (!owned_[b]) continue;  // a ghost is checked by its owner
    const Vec3& x = balls_.position_m[b];
    const Vec3& v = balls_.velocity_m_s[b];
    const Vec3& w = balls_.omega_rad_s[b];
    const Vec3& f = balls_.force_N[b];
    const Vec3& m = balls_.torque_Nm[b];
    const char* what = !x.allFinite()   ? "position"
                       : !v.allFinite() ? "velocity"
                       : !w.allFinite() ? "angular velocity"
                       : !f.allFinite() ? "force"
                       : !m.allFinite() ? "torque"
                                        : nullptr;
    if (what)
      throw InstabilityError(fmt::format(
          "non-finite value: ball {} has a non-finite {} at t = {:.6g} s (step {}): the "
          "integration became unstable; reduce the time step ({{dem.dt_fraction}} or "
          "{{dem.dt_s}})",
          gid_[b], what, t, steps_));
  }
  if (settings_.containment_radius_m > 0.0) {
    for (std::size_t q = 0; q < n; ++q) {
      const std::size_t b = by_number(q);
      if (!owned_[b]) continue;
      const Vec3& x = balls_.position_m[b];
      const double r = balls_.radius_m[b];
      const double rho = std::hypot(x.x(), x.y());
      const bool through_shell = rho > settings_.containment_radius_m + r;
      const bool through_end =
          x.z() < settings_.containment_z_min_m - r || x.z() > settings_.containment_z_max_m + r;
      if (through_shell || through_end)
        throw InstabilityError(fmt::format(
            "ball left the mill: ball {} passed through {} at t = {:.6g} s (step {}), centre at "
            "({:.4g}, {:.4g}, {:.4g}) m, {:.4g} m from the axis (the walls reach {:.4g} m, z in "
            "[{:.4g}, {:.4g}] m): the liner surface has a gap (check {{dem.walls}}), or the "
            "impact was too fast for the contact stiffness and time step (reduce "
            "{{dem.dt_fraction}})",
            gid_[b], through_shell ? "the shell" : "an end wall", t, steps_, x.x(), x.y(), x.z(),
            rho, settings_.containment_radius_m, settings_.containment_z_min_m,
            settings_.containment_z_max_m));
    }
  }
  const double dt = settings_.dt_s;
  const double limit = settings_.stability_fraction * 2.0;
  for (std::size_t q = 0; q < n; ++q) {
    const std::size_t b = by_number(q);
    if (!owned_[b]) continue;
    if (!(dt * dt * contact_omega2_[b] <= limit * limit)) {
      const double omega = std::sqrt(contact_omega2_[b]);
      throw InstabilityError(fmt::format(
          "time step beyond the stability limit: at t = {:.6g} s (step {}) a contact of ball {} "
          "is so stiff (damped normal or tangential spring at its current overlap, effective "
          "omega = {:.4g} rad/s) that velocity Verlet needs dt < 2/omega = {:.4g} s; the run stops "
          "above {} of that ({:.4g} s) and dt is {:.4g} s. The impacts are harder than the time "
          "step was chosen for: raise {{dem.reference_speed_m_s}} to the fastest impact speed, or "
          "reduce {{dem.dt_fraction}} (or {{dem.dt_s}})",
          t, steps_, gid_[b], omega, 2.0 / omega, settings_.stability_fraction, limit / omega, dt));
    }
  }
  for (std::size_t q = 0; q < n; ++q) {
    const std::size_t b = by_number(q);
    if (!owned_[b]) continue;
    if (!(overlap_ratio_[b] <= settings_.max_overlap_fraction)) {
      throw InstabilityError(fmt::format(
          "overlap beyond the safe fraction: ball {} overlaps a neighbour or wall by {:.3g} of its "
          "radius at t = {:.6g} s (step {}; limit {{dem.max_overlap_fraction}} = {}): the contacts "
          "are too soft for the impact speeds or the time step is too large; raise the stiffness "
          "(youngs_modulus_Pa, {{dem.linear_stiffness_N_m}}) or reduce {{dem.dt_fraction}}",
          gid_[b], overlap_ratio_[b], t, steps_, settings_.max_overlap_fraction));
    }
  }
}

}  // namespace millsim::dem
