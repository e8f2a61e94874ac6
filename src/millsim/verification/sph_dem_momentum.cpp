// Momentum of a ball and the liquid together in a periodic box
// (cases/verification/sph-dem-momentum.toml): conserved to round-off.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "millsim/sim/balls_in_fluid.hpp"
#include "millsim/verification/ball_tank.hpp"
#include "millsim/verification/case_config.hpp"
#include "millsim/verification/cases.hpp"

namespace millsim::verification {

// Momentum of a ball and the fluid together: a steel ball shot at 0.2 m/s with a spin through
// liquid at rest filling a periodic box (no walls, no gravity) exchanges momentum with the fluid
// only through the coupling, so Σ m v of both together stays where it started to round-off, with
// four DEM steps per SPH step.
Report ball_momentum(double spacings) {
  const double D = kBallDiameter_m, R = 0.5 * D;
  const double dp = D / spacings;
  const double W = 3.0 * D;
  // Long in x: the ball, which the DEM does not wrap, stays inside the box over the run.
  const Vec3 lo(0.0, 0.0, 0.0), hi(1.5 * W, W, W);
  dem::Balls balls;
  const double v0 = 0.2;
  balls.add(Vec3(D, 0.5 * W, 0.5 * W), R, 7800.0, Vec3(v0, 0.2 * v0, 0.0), Vec3(0.0, 0.0, 20.0));
  sph::SphSettings st = liquid_settings(dp, W, 1e-3);
  st.gravity_m_s2 = Vec3::Zero();
  st.eos.c0_m_s = 10.0 * v0;
  BallTank t = ball_tank(lo, hi, 2.0 * W, balls, st, true);
  const double dt = t.sph->stable_dt_s(v0);
  const int n = 4;
  dem::DemSystem dem =
      free_balls(balls, dt / n, Vec3::Zero(), lo - Vec3::Constant(W), hi + Vec3::Constant(W));
  sim::BallsInFluid stepper(dem, *t.sph, *t.coupling, n);
  stepper.initialise();
  auto momentum = [&] {
    const dem::Balls& b = dem.balls();
    return Vec3(t.sph->total_momentum() + b.mass_kg[0] * b.velocity_m_s[0]);
  };
  const Vec3 p0 = momentum();
  const double scale = balls.mass_kg[0] * v0;
  double worst = 0.0;
  std::size_t inside = 0;
  const long sph_steps = 300;
  for (long k = 0; k < sph_steps * n; ++k) {
    if (!stepper.step()) continue;
    worst = std::max(worst, (momentum() - p0).norm() / scale);
    inside = std::max(inside,
                      t.coupling->fluid_inside(t.sph->fluid().position_m, dem.balls(), 0.5 * dp));
  }
  const dem::Balls& b = dem.balls();
  Report rep;
  rep.title = fmt::format(
      "Momentum of a ball moving through liquid in a periodic box, 3-D, D = "
      "{:.3g} dp",
      D / dp);
  rep.reference = "conservation: m_b v_b + sum m v = const";
  rep.lines.push_back(fmt::format(
      "{} fluid particles, {} SPH steps of {:.3g} s with {} DEM steps each: ball speed {:.4g} -> "
      "{:.4g} m/s (the fluid took {:.3g} % of its momentum); largest |P - P0| {:.2e} of m_b v0",
      t.sph->fluid().size(), sph_steps, dt, n, v0 * std::hypot(1.0, 0.2), b.velocity_m_s[0].norm(),
      100.0 * (1.0 - b.velocity_m_s[0][0] / v0), worst));
  // Round-off: Σ over ~10⁴ particles of terms of the size of the ball's momentum, in doubles.
  rep.checks.push_back(at_most("largest |P - P0| / (m_b v0)", worst, 1e-12));
  // The exchange is real: the fluid drags the ball (a check that the test is not trivially met).
  rep.checks.push_back(
      at_least("momentum the fluid took / (m_b v0)", 1.0 - b.velocity_m_s[0][0] / v0, 1e-3));
  rep.checks.push_back(
      at_most("fluid particles inside the ball (largest count)", static_cast<double>(inside), 0.0));
  return rep;
}

Report run_sph_dem_momentum(const config::Config& cfg) {
  return ball_momentum(ball_spacings_from(cfg));
}

}  // namespace millsim::verification
