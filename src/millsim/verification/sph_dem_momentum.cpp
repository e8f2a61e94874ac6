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

namespace {

struct MomentumRun {
  std::size_t fluid = 0;
  long sph_steps = 0;
  double dt_s = 0.0, speed_before = 0.0, speed_after = 0.0, took = 0.0, worst = 0.0;
  std::size_t inside = 0;   // largest count of fluid particles inside the ball
  double z_travel_m = 0.0;  // how far the ball went along z, unwrapped
  bool wrapped = false;     // its centre crossed the seam at z = W and came back at z = 0
};

// A steel ball shot with a spin through liquid at rest filling a periodic box (no walls, no
// gravity), with four DEM steps per SPH step. across_seam: the ball starts a quarter diameter
// below the box's top face and goes along z, the DEM wrapping its centre at the face, so it
// crosses the seam with its boundary particles; otherwise it goes along x in a box long enough
// for it never to reach the face (the DEM does not wrap x).
MomentumRun shoot_ball(double spacings, bool across_seam) {
  const double D = kBallDiameter_m, R = 0.5 * D;
  const double dp = D / spacings;
  const double W = 3.0 * D;
  // Long along the ball's way: in x it never reaches the face; along z the DEM's periodic grid
  // needs three cells of 2.1 R.
  const Vec3 lo(0.0, 0.0, 0.0), hi = across_seam ? Vec3(W, W, 1.5 * W) : Vec3(1.5 * W, W, W);
  dem::Balls balls;
  const double v0 = 0.2;
  const Vec3 start =
      across_seam ? Vec3(0.5 * W, 0.5 * W, hi.z() - 0.25 * D) : Vec3(D, 0.5 * W, 0.5 * W);
  const Vec3 v = across_seam ? Vec3(0.0, 0.2 * v0, v0) : Vec3(v0, 0.2 * v0, 0.0);
  balls.add(start, R, 7800.0, v, Vec3(0.0, 0.0, 20.0));
  sph::SphSettings st = liquid_settings(dp, W, 1e-3);
  st.gravity_m_s2 = Vec3::Zero();
  st.eos.c0_m_s = 10.0 * v0;
  BallTank t = ball_tank(lo, hi, 2.0 * W, balls, st, true);
  const double dt = t.sph->stable_dt_s(v0);
  const int n = 4;
  Vec3 dem_lo = lo - Vec3::Constant(W), dem_hi = hi + Vec3::Constant(W);
  if (across_seam) {
    dem_lo.z() = lo.z();
    dem_hi.z() = hi.z();
  }
  dem::DemSystem dem =
      free_balls(balls, dt / n, Vec3::Zero(), dem_lo, dem_hi, across_seam ? hi.z() : 0.0);
  sim::BallsInFluid stepper(dem, *t.sph, *t.coupling, n);
  stepper.initialise();
  auto momentum = [&] {
    const dem::Balls& b = dem.balls();
    return Vec3(t.sph->total_momentum() + b.mass_kg[0] * b.velocity_m_s[0]);
  };
  const Vec3 p0 = momentum();
  MomentumRun run;
  run.fluid = t.sph->fluid().size();
  run.sph_steps = 300;
  run.dt_s = dt;
  run.speed_before = v.norm();
  const double scale = balls.mass_kg[0] * v0;
  const Vec3 axis = v.normalized();
  double z_last = start.z();
  for (long k = 0; k < run.sph_steps * n; ++k) {
    const bool sph_step = stepper.step();
    const double z = dem.balls().position_m[0].z();
    double dz = z - z_last;
    if (across_seam && std::abs(dz) > 0.5 * hi.z()) {
      run.wrapped = true;
      dz -= hi.z() * std::round(dz / hi.z());
    }
    run.z_travel_m += dz;
    z_last = z;
    if (!sph_step) continue;
    run.worst = std::max(run.worst, (momentum() - p0).norm() / scale);
    run.inside = std::max(
        run.inside, t.coupling->fluid_inside(t.sph->fluid().position_m, dem.balls(), 0.5 * dp));
  }
  const Vec3& vb = dem.balls().velocity_m_s[0];
  run.speed_after = vb.norm();
  run.took = 1.0 - vb.dot(axis) / v0;
  return run;
}

}  // namespace

// Momentum of a ball and the fluid together: it exchanges momentum with the fluid only through
// the coupling, so Σ m v of both together stays where it started to round-off, in the box and
// across its periodic seam.
Report ball_momentum(double spacings) {
  const double D = kBallDiameter_m;
  Report rep;
  rep.title = fmt::format(
      "Momentum of a ball moving through liquid in a periodic box, 3-D, D = {:.3g} dp", spacings);
  rep.reference = "conservation: m_b v_b + sum m v = const";
  for (const bool seam : {false, true}) {
    const MomentumRun r = shoot_ball(spacings, seam);
    const std::string where = seam ? "across the seam" : "in the box";
    rep.lines.push_back(fmt::format(
        "{}: {} fluid particles, {} SPH steps of {:.3g} s with 4 DEM steps each: ball speed "
        "{:.4g} -> {:.4g} m/s (the fluid took {:.3g} % of its momentum); largest |P - P0| {:.2e} "
        "of m_b v0{}",
        where, r.fluid, r.sph_steps, r.dt_s, r.speed_before, r.speed_after, 100.0 * r.took, r.worst,
        seam ? fmt::format("; the centre went {:.3g} D along z, through the seam", r.z_travel_m / D)
             : std::string()));
    // Round-off: Σ over ~10⁴ particles of terms of the size of the ball's momentum, in doubles.
    rep.checks.push_back(at_most(where + ": largest |P - P0| / (m_b v0)", r.worst, 1e-12));
    // The exchange is real: the fluid drags the ball (a check that the test is not trivially met).
    rep.checks.push_back(at_least(where + ": momentum the fluid took / (m_b v0)", r.took, 1e-3));
    rep.checks.push_back(at_most(where + ": fluid particles inside the ball (largest count)",
                                 static_cast<double>(r.inside), 0.0));
    if (seam) {
      // The ball's whole body passes the seam: its centre wraps and it travels past its radius.
      rep.checks.push_back(
          at_least("across the seam: the centre wrapped (1 = yes)", r.wrapped ? 1.0 : 0.0, 1.0));
      rep.checks.push_back(at_least("across the seam: travel along z / D", r.z_travel_m / D, 0.5));
    }
  }
  return rep;
}

Report run_sph_dem_momentum(const config::Config& cfg) {
  return ball_momentum(ball_spacings_from(cfg));
}

}  // namespace millsim::verification
