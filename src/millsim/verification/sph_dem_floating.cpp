// A ball lighter than the liquid floating free (cases/verification/sph-dem-floating.toml): its
// depth against Archimedes.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>

#include "millsim/core/constants.hpp"
#include "millsim/sim/balls_in_fluid.hpp"
#include "millsim/verification/ball_tank.hpp"
#include "millsim/verification/case_config.hpp"
#include "millsim/verification/cases.hpp"

namespace millsim::verification {

// The depth h a sphere of density ρ_b floats at in liquid of density ρ_f: the submerged cap
// π h² (3R − h) / 3 equals (ρ_b / ρ_f) (4/3) π R³ (bisection; the cap grows monotonically in h).
double floating_depth(double R, double density_ratio) {
  const double target = density_ratio * 4.0 / 3.0 * kPi * R * R * R;
  double a = 0.0, b = 2.0 * R;
  for (int k = 0; k < 200; ++k) {
    const double h = 0.5 * (a + b);
    (kPi * h * h * (3.0 * R - h) / 3.0 < target ? a : b) = h;
  }
  return 0.5 * (a + b);
}

namespace {

// The level of the liquid's free surface, as its pressure sees it: where the hydrostatic
// pressure of the lower half of the liquid, away from the balls, extrapolates to zero,
// L = y + p / (ρ̄ g) averaged over those particles (ρ̄ the mean of the particle's density and
// ρ₀ over the column above it). The particles of the top layer sit about 0.6 dp below that
// level (not the 0.5 dp of the lattice's convention), and move with the surface's small waves.
double free_surface_level(const sph::Fluid& f, const dem::Balls& balls, double rho0, double g,
                          double depth) {
  double sum = 0.0;
  long n = 0;
  for (std::size_t a = 0; a < f.size(); ++a) {
    const Vec3& x = f.position_m[a];
    if (x[1] > 0.5 * depth) continue;
    bool near = false;
    for (std::size_t b = 0; b < balls.size(); ++b)
      near = near || std::hypot(x[0] - balls.position_m[b][0], x[2] - balls.position_m[b][2]) <
                         2.0 * balls.radius_m[b];
    if (near) continue;
    sum += x[1] + f.pressure_Pa[a] / (0.5 * (f.density_kg_m3[a] + rho0) * g);
    ++n;
  }
  return n > 0 ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

// A floating ball: a ball of 0.6 times the liquid's density, released 0.1 D above where it
// floats, comes to rest with its lowest point h below the free surface, where the submerged cap
// holds 0.6 of the ball's volume (h = 1.13 R). It moves freely (DEM, two steps per SPH step) in
// a tank 3 D wide with liquid 2 D deep; the liquid's 0.05 Pa·s and the waves it radiates damp
// its heave. The depth is the mean over the last 0.3 s, measured from the liquid's level away
// from the ball.
Report ball_floating(double spacings) {
  const double D = kBallDiameter_m, R = 0.5 * D;
  const double dp = D / spacings;
  const double W = 3.0 * D, H = 2.0 * D;
  const double ratio = 0.6;
  const double h_ref = floating_depth(R, ratio);
  const Vec3 lo(0.0, 0.0, 0.0), hi(W, H + D, W);
  dem::Balls balls;
  const double rho_f = 1000.0;
  balls.add(Vec3(0.5 * W, H - h_ref + R + 0.1 * D, 0.5 * W), R, ratio * rho_f);
  sph::SphSettings st = liquid_settings(dp, H, 0.05);
  BallTank t = ball_tank(lo, hi, H, balls, st, false);
  const double dt = t.sph->stable_dt_s(0.1 * std::sqrt(kStandardGravity_m_s2 * H));
  const int n = 2;
  dem::DemSystem dem =
      free_balls(balls, dt / n, st.gravity_m_s2, lo - Vec3::Constant(D), hi + Vec3::Constant(D));
  sim::BallsInFluid stepper(dem, *t.sph, *t.coupling, n);
  stepper.initialise();
  const double end_s = 1.2, measure_s = 0.3;
  const long steps = std::lround(end_s / dt) * n;
  double depth_sum = 0.0, speed_max = 0.0;
  long samples = 0;
  std::size_t inside = 0;
  for (long k = 0; k < steps; ++k) {
    if (!stepper.step()) continue;
    const double time = static_cast<double>(k + 1) * dt / n;
    inside = std::max(inside,
                      t.coupling->fluid_inside(t.sph->fluid().position_m, dem.balls(), 0.5 * dp));
    if (time < end_s - measure_s) continue;
    const double level =
        free_surface_level(t.sph->fluid(), dem.balls(), rho_f, kStandardGravity_m_s2, H);
    depth_sum += level - (dem.balls().position_m[0][1] - R);
    speed_max = std::max(speed_max, dem.balls().velocity_m_s[0].norm());
    ++samples;
  }
  const double h = depth_sum / static_cast<double>(samples);
  // The gate has two parts. 3 % of the buoyancy (the buoyancy case's gate) moves a floating ball
  // by 3 % of its submerged volume over its waterline area π (2 R h − h²). And SPH locates a free
  // surface only to a fraction of a spacing: its pressure extrapolates to zero 0.6 dp above the
  // top particles, not the 0.5 dp of the lattice's convention, in these runs, so the level the
  // depth is measured from is uncertain by 0.1 dp. (Measured errors: −0.078 dp at D = 4 dp,
  // −0.06 dp at 5 dp, −0.076 dp at 6 dp: a surface offset of that order, not a buoyancy error.)
  const double tol =
      0.03 * ratio * 4.0 / 3.0 * kPi * R * R * R / (kPi * (2.0 * R * h_ref - h_ref * h_ref)) +
      0.1 * dp;
  Report rep;
  rep.title =
      fmt::format("A ball of 0.6 times the liquid's density floating, 3-D, D = {:.3g} dp", D / dp);
  rep.reference = "Archimedes: submerged cap pi h^2 (3R - h)/3 = (rho_b/rho_f) 4/3 pi R^3";
  rep.lines.push_back(fmt::format(
      "{} fluid particles; depth of the lowest point below the level, mean over the last {:.2f} "
      "s of {:.2f} s: {:.4g} mm (expected {:.4g} mm, {:+.2f} % of D; gate {:.3g} mm); ball speed "
      "up to {:.3g} m/s in that window",
      t.sph->fluid().size(), measure_s, end_s, 1e3 * h, 1e3 * h_ref, 100.0 * (h - h_ref) / D,
      1e3 * tol, speed_max));
  rep.checks.push_back(abs_at_most("depth - expected (m)", h - h_ref, tol));
  rep.checks.push_back(
      at_most("fluid particles inside the ball (largest count)", static_cast<double>(inside), 0.0));
  return rep;
}

Report run_sph_dem_floating(const config::Config& cfg) {
  return ball_floating(ball_spacings_from(cfg));
}

}  // namespace millsim::verification
