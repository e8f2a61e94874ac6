// Buoyancy of a ball held fixed in liquid at rest (cases/verification/sph-dem-buoyancy.toml)
// against Archimedes.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "millsim/core/constants.hpp"
#include "millsim/verification/ball_tank.hpp"
#include "millsim/verification/case_config.hpp"
#include "millsim/verification/cases.hpp"

namespace millsim::verification {

// Buoyancy: a ball held fixed at mid-depth in liquid at rest feels ρ_f g V upward (Archimedes),
// with ρ_f the liquid's density at the ball's depth. The tank is 3 D wide and the liquid 3 D
// deep, so the ball has one diameter of liquid on every side (more than the kernel's reach of
// 3 dp at D ≥ 3 dp). The liquid is 0.05 Pa·s: viscous enough
// that the small rearrangement of the lattice around the ball dies out within the settling time
// (dp²/ν = 0.2 s at dp = D/6) and thin enough that its step limit does not fall below the
// acoustic one; a liquid at rest carries the same pressure whatever its viscosity.
Report ball_buoyancy(double spacings) {
  const double D = kBallDiameter_m, R = 0.5 * D;
  const double dp = D / spacings;
  const double W = 3.0 * D, H = 3.0 * D;
  const Vec3 lo(0.0, 0.0, 0.0), hi(W, H + D, W);
  dem::Balls balls;
  balls.add(Vec3(0.5 * W, 0.5 * H, 0.5 * W), R, 7800.0);
  sph::SphSettings st = liquid_settings(dp, H, 0.05);
  BallTank t = ball_tank(lo, hi, H, balls, st, false);
  sph::SphSystem& sys = *t.sph;
  sys.initialise();
  t.coupling->gather(sys, balls);
  const double dt = sys.stable_dt_s(0.1 * std::sqrt(kStandardGravity_m_s2 * H));
  const double settle_s = 0.5, measure_s = 0.25;
  const long settle = std::lround(settle_s / dt), measure = std::lround(measure_s / dt);
  double fy = 0.0, fx = 0.0, fz = 0.0, vmax = 0.0;
  for (long k = 0; k < settle + measure; ++k) {
    sys.step(dt);
    if (k < settle) continue;
    t.coupling->gather(sys, balls);
    const coupling::BallLoad& p = t.coupling->pair_loads()[0];
    const coupling::BallLoad& c = t.coupling->correction_loads()[0];
    fx += p.force_N[0] + c.force_N[0];
    fy += p.force_N[1] + c.force_N[1];
    fz += p.force_N[2] + c.force_N[2];
    vmax = std::max(vmax, sys.max_speed_m_s());
  }
  fx /= static_cast<double>(measure);
  fy /= static_cast<double>(measure);
  fz /= static_cast<double>(measure);
  // The liquid's surface is half a spacing above its top particles at the start; the ball's
  // centre lies H/2 below it.
  const double g = kStandardGravity_m_s2;
  const double rho_f = st.eos.density(st.eos.rho0_kg_m3 * g * 0.5 * H);
  const double V = 4.0 / 3.0 * kPi * R * R * R;
  const double expected = rho_f * g * V;
  Report rep;
  rep.title =
      fmt::format("Buoyancy of a ball held fixed in liquid at rest, 3-D, D = {:.3g} dp", D / dp);
  rep.reference = "Archimedes: F = rho_f g V upward";
  rep.lines.push_back(fmt::format(
      "{} fluid and {} boundary particles ({} in the ball); mean over {:.2f} s after {:.2f} s: "
      "F = ({:.5g}, {:.5g}, {:.5g}) N, rho_f g V = {:.5g} N ({:+.2f} %); max speed {:.3g} m/s",
      sys.fluid().size(), sys.walls().size(), t.coupling->wall_particles().size(), measure_s,
      settle_s, fx, fy, fz, expected, 100.0 * (fy / expected - 1.0), vmax));
  // The SPH–DEM coupling's acceptance: within 3 % of ρ_f g V.
  rep.checks.push_back(abs_at_most("F_y / (rho_f g V) - 1", fy / expected - 1.0, 0.03));
  // By symmetry no sideways force; 3 % of the buoyancy as for the vertical.
  rep.checks.push_back(
      at_most("|F_horizontal| / (rho_f g V)", std::hypot(fx, fz) / expected, 0.03));
  rep.checks.push_back(at_most(
      "fluid particles inside the ball",
      static_cast<double>(t.coupling->fluid_inside(sys.fluid().position_m, balls, 0.5 * dp)), 0.0));
  return rep;
}

Report run_sph_dem_buoyancy(const config::Config& cfg) {
  return ball_buoyancy(ball_spacings_from(cfg));
}

}  // namespace millsim::verification
