// SphSystem's checks (system.hpp): the density limits a weakly compressible fluid cannot pass,
// held or stopping the run, and the state and time-step checks after each step.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "millsim/core/error.hpp"
#include "millsim/sph/system.hpp"

namespace millsim::sph {

namespace {

// Two faces of one surface whose normals differ by more than this angle (cosine of 30°) form a
// corner that can trap a particle (a lifter's face and the shell at 90°; the shell's own facets
// differ by mill.facet_angle_deg, a degree or so).
constexpr double kCornerCosine = 0.8660254037844387;

}  // namespace

Vec3 SphSystem::wall_normal(Index w) const {
  const auto& surf = *surfaces_[walls_.surface[w]];
  const auto& t = surf.triangles[walls_.triangle[w]];
  const Vec3 m =
      (surf.nodes_m[t[1]] - surf.nodes_m[t[0]]).cross(surf.nodes_m[t[2]] - surf.nodes_m[t[0]]);
  const double mn = m.norm();
  return mn > 0.0 ? Vec3(m / mn) : Vec3(Vec3::Zero());
}

// Two states a weakly compressible fluid cannot resolve, held at the hold level
// (pulp.density_hold_variation) instead of stopping the run, and counted (density_holds()):
// - Compression: a particle caught in a gap between two walls narrower than the kernel (a ball
//   closing on the shell or on another ball, at a resolution that cannot resolve the thin film
//   between them) cannot flow out of the gap, and the walls' motion keeps compressing it through
//   the continuity equation: one with boundary particles of two or more surfaces within its
//   kernel is held at ρ₀ (1 + limit). The film's lubrication pressure is beyond the resolution;
//   the DEM contact carries the load.
// - Tension: held at ρ₀ (1 − limit), a pressure floor (a liquid cavitates rather than carry
//   unbounded tension). It happens next to a wall that pulls away from the liquid (the wake of a
//   ball) and in pulp thrown through the air, whose stream stretches in flight: a real slurry
//   opens voids to the air there, while the continuity equation lowers its density.
// Any other particle beyond the stop limit (pulp.max_density_variation, at least the hold level;
// compressed without two walls near) still stops the run (check_state): in the open fluid it
// means the flow is too fast for the speed of sound.
void SphSystem::hold_density_limits() {
  const std::size_t nf = fluid_.size();
  const double rho0 = settings_.eos.rho0_kg_m3;
  // Just inside the hold level, so that the check after the step (|ρ/ρ₀ − 1| > the stop
  // limit, which is at least the hold level) passes it.
  const double v = settings_.density_hold_variation * (1.0 - 1e-9);
  const double hi = rho0 * (1.0 + v), lo = rho0 * (1.0 - v);
  const double support2 = settings_.support_m() * settings_.support_m();
  Fluid& f = fluid_;
  long long held = 0;
  for (std::size_t a = 0; a < nf; ++a) {
    if (!is_owned(a)) continue;  // a ghost: its owner holds it
    const double rho = f.density_kg_m3[a];
    if (rho < lo) {
      f.density_kg_m3[a] = lo;
      ++held;
      continue;
    }
    if (!(rho > hi)) continue;
    // Caught: boundary particles of two surfaces within the kernel (a ball and the shell), or of
    // two faces of one surface that meet at a corner (the shell and a lifter's face).
    Index first = -1;
    Vec3 first_normal = Vec3::Zero();
    bool two = false;
    for (Index k = fw_start_[a]; k < fw_start_[a + 1] && !two; ++k) {
      const Index w = fw_[k];
      if (bins_.separation(f.position_m[a], walls_.position_m[w]).squaredNorm() >= support2)
        continue;
      const Vec3 n = wall_normal(w);
      if (first < 0) {
        first = walls_.surface[w];
        first_normal = n;
      }
      two = walls_.surface[w] != first || n.dot(first_normal) < kCornerCosine;
    }
    if (two) {
      f.density_kg_m3[a] = hi;
      ++held;
    }
  }
  density_holds_ += held;
}

void SphSystem::check_state(double dt_s) const {
  const std::size_t nf = fluid_.size();
  const Fluid& f = fluid_;
  const double rho0 = settings_.eos.rho0_kg_m3;
  double v2max = 0.0, a2max = 0.0;
  for (std::size_t a = 0; a < nf; ++a) {
    if (!is_owned(a)) continue;
    const double v2 = f.velocity_m_s[a].squaredNorm(), a2 = f.acceleration_m_s2[a].squaredNorm();
    const double rho = f.density_kg_m3[a];
    if (!std::isfinite(v2) || !std::isfinite(a2) || !std::isfinite(rho) ||
        !f.position_m[a].allFinite())
      throw InstabilityError(fmt::format(
          "pulp particle {} has a non-finite state at step {} (position {:.4g}, {:.4g}, "
          "{:.4g} m): the SPH integration diverged; reduce the time step ({{sph.courant}})",
          f.id[a], steps_, f.position_m[a][0], f.position_m[a][1], f.position_m[a][2]));
    if (std::abs(rho / rho0 - 1.0) > settings_.max_density_variation)
      throw InstabilityError(fmt::format(
          "pulp particle {} has density {:.6g} kg/m³ at step {} (position {:.4g}, {:.4g}, "
          "{:.4g} m), {:.3g} % from the reference {:.6g}: more than the {:.3g} % a weakly "
          "compressible fluid allows; raise the speed of sound ({{sph.speed_of_sound_m_s}}) or "
          "reduce the time step",
          f.id[a], rho, steps_, f.position_m[a][0], f.position_m[a][1], f.position_m[a][2],
          100.0 * (rho / rho0 - 1.0), rho0, 100.0 * settings_.max_density_variation));
    v2max = std::max(v2max, v2);
    a2max = std::max(a2max, a2);
  }
  if (comm_) {
    v2max = comm_->max(v2max);
    a2max = comm_->max(a2max);
  }
  const double h = settings_.h_m();
  const double tol = settings_.limit_tolerance;
  const double acoustic = settings_.courant * h / (settings_.eos.c0_m_s + std::sqrt(v2max));
  if (dt_s > tol * acoustic)
    throw InstabilityError(fmt::format(
        "SPH time step {:.4g} s exceeds {} times the acoustic limit {:.4g} s at step {} (flow "
        "speed {:.4g} m/s against the speed of sound {:.4g} m/s); raise {{sph.speed_of_sound_m_s}} "
        "or lower {{sph.courant}}",
        dt_s, tol, acoustic, steps_, std::sqrt(v2max), settings_.eos.c0_m_s));
  if (a2max > 0.0) {
    const double force = settings_.force_coefficient * std::sqrt(h / std::sqrt(a2max));
    if (dt_s > tol * force)
      throw InstabilityError(fmt::format(
          "SPH time step {:.4g} s exceeds {} times the force limit {:.4g} s at step {} (particle "
          "acceleration {:.4g} m/s²): the flow is too violent for the step; lower {{sph.courant}}",
          dt_s, tol, force, steps_, std::sqrt(a2max)));
  }
}

}  // namespace millsim::sph
