// Verification of the pulp-ball coupling (coupling/sph_dem, stepped by sim/scheduler): buoyancy of a
// ball held fixed, the depth a floating ball settles at, and the momentum of a ball and the fluid
// together. docs/theory.md sec. 14 gives the set-ups and their references.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/wall_clock.hpp"
#include "millsim/coupling/sph_dem.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/geometry/box.hpp"
#include "millsim/sim/balls_in_fluid.hpp"
#include "millsim/sim/verification.hpp"
#include "millsim/sph/lattice.hpp"

namespace millsim::sim::verify {

namespace {

constexpr double kBallDiameter_m = 0.02;  // the SALA mill's balls

// Liquid in a closed tank with balls in it: the tank's walls first, then one surface per ball.
struct BallTank {
  geometry::Surface tank;
  std::unique_ptr<coupling::SphDemCoupling> coupling;
  std::unique_ptr<sph::SphSystem> sph;
};

// Fills [lo, hi] with liquid below `level` (gravity along −y; level > hi.y: full) outside the
// balls, at rest in hydrostatic equilibrium, or at uniform density without gravity.
BallTank ball_tank(const Vec3& lo, const Vec3& hi, double level, const dem::Balls& balls,
                   sph::SphSettings st, bool periodic) {
  BallTank t;
  const double dp = st.dp_m;
  sph::LatticeSpec ls;
  ls.dp_m = dp;
  ls.dimension = 3;
  ls.wall_depth_m = st.support_m();
  std::vector<sph::Lattice> lat;
  sph::Lattice lattice;
  if (periodic) {
    ls.lower_m = lo;
    ls.upper_m = hi;
    ls.periodic = {true, true, true};
    ls.seed_m = lo + Vec3::Constant(0.5 * dp);
    lattice = sph::build_lattice({}, ls);
  } else {
    t.tank = geometry::surface_at_rest(geometry::closed_box(lo, hi, "tank"));
    ls.seed_m = lo + Vec3::Constant(1.5 * dp);
    lattice = sph::build_lattice({&t.tank}, ls);
  }
  coupling::SphDemSettings cs;
  cs.dp_m = dp;
  cs.wall_depth_m = st.support_m();
  const Index first = periodic ? 0 : 1;
  t.coupling = std::make_unique<coupling::SphDemCoupling>(balls, cs, first);
  std::vector<Vec3> points = t.coupling->outside_balls(lattice.fluid_points_m, balls);
  if (level < hi[1]) points = sph::points_in_box(points, lo, Vec3(hi[0], level, hi[2]));
  sph::WallParticles walls = std::move(lattice.walls);
  walls.append(t.coupling->wall_particles());
  std::vector<const geometry::Surface*> surfaces;
  if (!periodic) surfaces.push_back(&t.tank);
  for (const auto& s : t.coupling->surfaces()) surfaces.push_back(&s);
  if (periodic) {
    st.domain_lower_m = lo;
    st.domain_upper_m = hi;
    st.periodic = {true, true, true};
  } else {
    const Vec3 margin = Vec3::Constant(st.support_m() + 2.0 * dp);
    st.domain_lower_m = lo - margin;
    st.domain_upper_m = hi + margin;
  }
  sph::Fluid fluid = st.gravity_m_s2.squaredNorm() > 0.0
                         ? sph::fluid_at_rest(points, lattice.cell_volume, st.eos, st.gravity_m_s2, dp)
                         : sph::fluid_uniform(points, lattice.cell_volume, st.eos.rho0_kg_m3);
  t.sph = std::make_unique<sph::SphSystem>(std::move(fluid), std::move(walls), surfaces, st);
  t.coupling->configure(*t.sph, balls);
  return t;
}


sph::SphSettings liquid_settings(double dp, double depth_m, double viscosity_Pa_s) {
  sph::SphSettings st;
  st.dimension = 3;
  st.dp_m = dp;
  st.viscosity_Pa_s = viscosity_Pa_s;
  st.diffusion = sph::DensityDiffusion::fourtakas;
  // Mach 0.1 at the free-fall speed over the depth: density varies by about 1 %.
  st.eos.c0_m_s = 10.0 * std::sqrt(kStandardGravity_m_s2 * depth_m);
  return st;
}

}  // namespace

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
  rep.title = fmt::format("Buoyancy of a ball held fixed in liquid at rest, 3-D, D = {:.3g} dp",
                          D / dp);
  rep.reference = "Archimedes: F = rho_f g V upward";
  rep.lines.push_back(fmt::format(
      "{} fluid and {} boundary particles ({} in the ball); mean over {:.2f} s after {:.2f} s: "
      "F = ({:.5g}, {:.5g}, {:.5g}) N, rho_f g V = {:.5g} N ({:+.2f} %); max speed {:.3g} m/s",
      sys.fluid().size(), sys.walls().size(), t.coupling->wall_particles().size(), measure_s,
      settle_s, fx, fy, fz, expected, 100.0 * (fy / expected - 1.0), vmax));
  // The gate: within 3 % of ρ_f g V.
  rep.checks.push_back(abs_at_most("F_y / (rho_f g V) - 1", fy / expected - 1.0, 0.03));
  // By symmetry no sideways force; 3 % of the buoyancy as for the vertical.
  rep.checks.push_back(
      at_most("|F_horizontal| / (rho_f g V)", std::hypot(fx, fz) / expected, 0.03));
  rep.checks.push_back(at_most("fluid particles inside the ball",
                               static_cast<double>(t.coupling->fluid_inside(sys.fluid().position_m, balls, 0.5 * dp)), 0.0));
  return rep;
}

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

dem::DemSystem free_balls(dem::Balls balls, double dt_s, const Vec3& gravity, const Vec3& lo,
                          const Vec3& hi) {
  dem::DemSettings ds;
  ds.gravity_m_s2 = gravity;
  ds.dt_s = dt_s;
  ds.domain_lower_m = lo;
  ds.domain_upper_m = hi;
  return dem::DemSystem(std::move(balls), dem::PairLaw{}, dem::PairLaw{}, {}, ds);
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
  BallsInFluid stepper(dem, *t.sph, *t.coupling, n);
  stepper.initialise();
  const double end_s = 1.2, measure_s = 0.3;
  const long steps = std::lround(end_s / dt) * n;
  double depth_sum = 0.0, speed_max = 0.0;
  long samples = 0;
  std::size_t inside = 0;
  for (long k = 0; k < steps; ++k) {
    if (!stepper.step()) continue;
    const double time = static_cast<double>(k + 1) * dt / n;
    inside = std::max(inside, t.coupling->fluid_inside(t.sph->fluid().position_m, dem.balls(), 0.5 * dp));
    if (time < end_s - measure_s) continue;
    const double level = free_surface_level(t.sph->fluid(), dem.balls(), rho_f, kStandardGravity_m_s2, H);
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
  const double tol = 0.03 * ratio * 4.0 / 3.0 * kPi * R * R * R /
                         (kPi * (2.0 * R * h_ref - h_ref * h_ref)) +
                     0.1 * dp;
  Report rep;
  rep.title = fmt::format("A ball of 0.6 times the liquid's density floating, 3-D, D = {:.3g} dp",
                          D / dp);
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
  balls.add(Vec3(D, 0.5 * W, 0.5 * W), R, 7800.0, Vec3(v0, 0.2 * v0, 0.0),
            Vec3(0.0, 0.0, 20.0));
  sph::SphSettings st = liquid_settings(dp, W, 1e-3);
  st.gravity_m_s2 = Vec3::Zero();
  st.eos.c0_m_s = 10.0 * v0;
  BallTank t = ball_tank(lo, hi, 2.0 * W, balls, st, true);
  const double dt = t.sph->stable_dt_s(v0);
  const int n = 4;
  dem::DemSystem dem = free_balls(balls, dt / n, Vec3::Zero(), lo - Vec3::Constant(W),
                                  hi + Vec3::Constant(W));
  BallsInFluid stepper(dem, *t.sph, *t.coupling, n);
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
    inside = std::max(inside, t.coupling->fluid_inside(t.sph->fluid().position_m, dem.balls(), 0.5 * dp));
  }
  const dem::Balls& b = dem.balls();
  Report rep;
  rep.title = fmt::format("Momentum of a ball moving through liquid in a periodic box, 3-D, D = "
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
  rep.checks.push_back(at_least("momentum the fluid took / (m_b v0)",
                                1.0 - b.velocity_m_s[0][0] / v0, 1e-3));
  rep.checks.push_back(
      at_most("fluid particles inside the ball (largest count)", static_cast<double>(inside), 0.0));
  return rep;
}

// The settling sphere (ten Cate, Nieuwstad, Derksen & Van den Akker 2002, Phys. Fluids 14:4012,
// case E1; docs/theory.md sec. 14): a nylon sphere released from rest in silicone oil in a closed
// box sinks, accelerates and settles at a terminal speed. The fluid's hydrostatic pressure is
// taken out analytically: with p = p' − ρ_f g·x the liquid moves under p' alone (no gravity in
// the SPH fluid) and its hydrostatic force on the ball, Archimedes' buoyancy ρ_f V g (which
// sph_dem_buoyancy verifies to 3 %), goes to the ball's weight: the ball falls under
// g (ρ_p − ρ_f)/ρ_p with its full mass ρ_p V. In an incompressible liquid this is exact; here it
// removes the hydrostatic compression, which at 1 % over the 160 mm box would need c₀ = 12.5 m/s
// and a ten times smaller step, and which over the ball's travel would change ρ_f, and so the
// excess weight (ρ_p − ρ_f) it falls under, by 2 %.
namespace {

struct Settling {
  double diameter_m = 0.015;  // nylon sphere
  double rho_ball_kg_m3 = 1120.0;
  double rho_fluid_kg_m3 = 970.0;  // silicone oil
  double viscosity_Pa_s = 0.373;
  double width_m = 0.100;  // box 100 × 100 mm wide (x, z), 160 mm tall (y)
  double height_m = 0.160;
  double start_m = 0.1275;          // the sphere's centre above the bottom at release
  double weight_factor = 1.0;       // multiplies the excess weight (ρ_p − ρ_f) V g
  double c0_m_s = 0.0;              // sound speed; 0: settling_sound_speed_m_s()
  double expected_speed_m_s = 0.0;  // in the step's acoustic limit; 0: Stokes' speed
  double end_s = 1.0;               // the run's end
  double window_s = 0.4;            // the terminal speed: mean over the last window_s of the run
};

// Stokes' terminal speed in unbounded liquid, u_s = (ρ_p − ρ_f) g d² / (18 μ).
double stokes_speed_m_s(const Settling& c) {
  return c.weight_factor * (c.rho_ball_kg_m3 - c.rho_fluid_kg_m3) * kStandardGravity_m_s2 *
         c.diameter_m * c.diameter_m / (18.0 * c.viscosity_Pa_s);
}

// The sound speed: ten times Stokes' speed (an upper bound of the flow's), and a 1 % density
// variation under the largest pressure the flow can hold up, the excess weight over the sphere's
// cross-section, (4/3) (ρ_p − ρ_f) g R (five times Stokes' surface pressure 3μU/2R).
double settling_sound_speed_m_s(const Settling& c) {
  const double dp_flow_Pa = 4.0 / 3.0 * c.weight_factor * (c.rho_ball_kg_m3 - c.rho_fluid_kg_m3) *
                            kStandardGravity_m_s2 * 0.5 * c.diameter_m;
  return std::max(10.0 * stokes_speed_m_s(c), std::sqrt(dp_flow_Pa / (0.01 * c.rho_fluid_kg_m3)));
}

struct SettlingResult {
  std::vector<double> t_s, speed_m_s, gap_m;  // after each SPH step: sinking speed, gap to bottom
  double terminal_m_s = 0.0;                  // mean sinking speed over the window
  double first_half_m_s = 0.0, second_half_m_s = 0.0;  // over the window's two halves
  double peak_m_s = 0.0;                               // the largest sinking speed of the run
  double gap_end_m = 0.0;  // gap between the sphere and the bottom at the end
  double lateral_m = 0.0;  // sideways drift of the centre at the end
  double dt_s = 0.0, c0_m_s = 0.0;
  std::size_t fluid = 0, walls = 0, inside = 0;
  long steps = 0;
  double wall_s = 0.0;
};

SettlingResult run_settling(const Settling& c, double spacings) {
  const double D = c.diameter_m, R = 0.5 * D;
  const double dp = D / spacings;
  const double W = c.width_m;
  const Vec3 lo(0.0, 0.0, 0.0), hi(W, c.height_m, W);
  const double g = kStandardGravity_m_s2;
  const double excess = c.weight_factor * (c.rho_ball_kg_m3 - c.rho_fluid_kg_m3);
  dem::Balls balls;
  const Vec3 start(0.5 * W, c.start_m, 0.5 * W);
  balls.add(start, R, c.rho_ball_kg_m3);
  sph::SphSettings st = liquid_settings(dp, c.height_m, c.viscosity_Pa_s);
  st.gravity_m_s2 = Vec3::Zero();
  st.eos.rho0_kg_m3 = c.rho_fluid_kg_m3;
  const double u_s = stokes_speed_m_s(c);
  st.eos.c0_m_s = c.c0_m_s > 0.0 ? c.c0_m_s : settling_sound_speed_m_s(c);
  BallTank t = ball_tank(lo, hi, hi[1], balls, st, false);
  const double dt = t.sph->stable_dt_s(c.expected_speed_m_s > 0.0 ? c.expected_speed_m_s : u_s);
  // One DEM step per SPH step: the ball touches nothing, and the fluid's load changes on the
  // SPH step's scale.
  const int n = 1;
  const Vec3 g_ball(0.0, -g * excess / c.rho_ball_kg_m3, 0.0);
  dem::DemSystem dem =
      free_balls(balls, dt / n, g_ball, lo - Vec3::Constant(D), hi + Vec3::Constant(D));
  BallsInFluid stepper(dem, *t.sph, *t.coupling, n);
  const auto t0 = WallClock::now();
  stepper.initialise();
  SettlingResult r;
  r.dt_s = dt;
  r.c0_m_s = st.eos.c0_m_s;
  r.fluid = t.sph->fluid().size();
  r.walls = t.sph->walls().size();
  r.steps = std::lround(c.end_s / dt);
  const double window_start_s = c.end_s - c.window_s, middle_s = c.end_s - 0.5 * c.window_s;
  long in_window = 0, in_first = 0;
  for (long k = 0; k < r.steps * n; ++k) {
    if (!stepper.step()) continue;
    const double time = static_cast<double>(k + 1) * dt / n;
    const dem::Balls& b = dem.balls();
    const double speed = -b.velocity_m_s[0][1];
    r.t_s.push_back(time);
    r.speed_m_s.push_back(speed);
    r.gap_m.push_back(b.position_m[0][1] - R);
    r.peak_m_s = std::max(r.peak_m_s, speed);
    r.inside = std::max(r.inside, t.coupling->fluid_inside(t.sph->fluid().position_m, b, 0.5 * dp));
    if (time <= window_start_s) continue;
    r.terminal_m_s += speed;
    ++in_window;
    if (time <= middle_s) {
      r.first_half_m_s += speed;
      ++in_first;
    } else {
      r.second_half_m_s += speed;
    }
  }
  r.wall_s = seconds_since(t0);
  r.terminal_m_s /= static_cast<double>(std::max(in_window, 1L));
  r.first_half_m_s /= static_cast<double>(std::max(in_first, 1L));
  r.second_half_m_s /= static_cast<double>(std::max(in_window - in_first, 1L));
  const Vec3& x = dem.balls().position_m[0];
  r.gap_end_m = x[1] - R;
  r.lateral_m = std::hypot(x[0] - start[0], x[2] - start[2]);
  return r;
}

std::string settling_line(const SettlingResult& r, const Settling& c, double spacings) {
  const double re = c.rho_fluid_kg_m3 * r.terminal_m_s * c.diameter_m / c.viscosity_Pa_s;
  return fmt::format(
      "d = {:.3g} dp, {} fluid and {} boundary particles, c0 = {:.3g} m/s, {} steps of {:.3g} s "
      "({:.0f} s wall): terminal speed (mean over {:.2f}-{:.2f} s) {:.4g} m/s (Re = {:.3g}; halves "
      "{:.4g}, {:.4g}; peak {:.4g}); gap to the bottom at the end {:.3g} d, sideways drift "
      "{:.2g} d",
      spacings, r.fluid, r.walls, r.c0_m_s, r.steps, r.dt_s, r.wall_s, c.end_s - c.window_s,
      c.end_s, r.terminal_m_s, re, r.first_half_m_s, r.second_half_m_s, r.peak_m_s,
      r.gap_end_m / c.diameter_m, r.lateral_m / c.diameter_m);
}

}  // namespace

// The measured terminal speed of case E1 (ten Cate et al. 2002, table 1: Re = 1.5).
constexpr double kTenCateE1Speed_m_s = 0.038;

// Case E1: the terminal speed is the mean sinking speed over the last 0.4 s of 1.2 s, when the
// sphere has levelled off (at d = 6 dp by 0.7 s, after an overshoot at 0.44 s; docs/theory.md
// sec. 14) and its gap to the bottom is still about 5 d.
Report ball_settling(double spacings) {
  Settling c;
  c.end_s = 1.2;
  c.window_s = 0.4;
  const SettlingResult r = run_settling(c, spacings);
  Report rep;
  rep.title = fmt::format(
      "A sphere settling in a viscous liquid (ten Cate et al. 2002, E1), 3-D, d = {:.3g} dp",
      spacings);
  rep.reference = fmt::format("measured terminal speed {} m/s (Stokes, unbounded: {:.4g} m/s)",
                              kTenCateE1Speed_m_s, stokes_speed_m_s(c));
  rep.lines.push_back(settling_line(r, c, spacings));
  rep.series["t_s"] = r.t_s;
  rep.series["speed_m_s"] = r.speed_m_s;
  rep.series["gap_m"] = r.gap_m;
  // The gate: within 10 % of the measurement.
  rep.checks.push_back(
      abs_at_most("u_T / u_measured - 1", r.terminal_m_s / kTenCateE1Speed_m_s - 1.0, 0.10));
  // Levelled off: the window's two halves agree to 3 %, a third of the gate, so that the mean is
  // a terminal speed and not a point on the way to it.
  rep.checks.push_back(abs_at_most("u(second half) / u(first half) - 1",
                                   r.second_half_m_s / r.first_half_m_s - 1.0, 0.03));
  // Clear of the bottom: the gap at the end at least 2 d.
  rep.checks.push_back(
      at_least("gap to the bottom at the end / d", r.gap_end_m / c.diameter_m, 2.0));
  rep.checks.push_back(at_most("fluid particles inside the ball (largest count)",
                               static_cast<double>(r.inside), 0.0));
  return rep;
}

// The Stokes-regime trend, the settling sphere's CI case: the sphere and box of E1 in a liquid
// four times as viscous (1.49 Pa·s, Re ≈ 0.1), once under E1's excess weight and once under
// twice it (g doubled for the sphere, ρ_p unchanged). Stokes flow is linear, unsteady phase and
// walls included (the Basset and added-mass forces scale with the speed as the drag does), so
// the mean sinking speed over 0.25-0.5 s after release doubles with the weight, whether or not
// it has levelled off.
Report ball_settling_stokes(double spacings) {
  Settling c;
  c.viscosity_Pa_s *= 4.0;
  c.end_s = 0.5;
  c.window_s = 0.25;
  Settling heavy = c;
  heavy.weight_factor = 2.0;
  // The same sound speed and step for both: E1's weight's sound speed (its 1 % density variation
  // is for a pressure five times Stokes' on the sphere, so the heavier run stays below 1 % too),
  // and the heavier's speed in the acoustic limit.
  c.c0_m_s = heavy.c0_m_s = settling_sound_speed_m_s(c);
  c.expected_speed_m_s = heavy.expected_speed_m_s = stokes_speed_m_s(heavy);
  const SettlingResult r1 = run_settling(c, spacings);
  const SettlingResult r2 = run_settling(heavy, spacings);
  const double ratio = r2.terminal_m_s / r1.terminal_m_s;
  const double u_s = stokes_speed_m_s(c);
  const double re1 = c.rho_fluid_kg_m3 * r1.terminal_m_s * c.diameter_m / c.viscosity_Pa_s;
  const double re2 = 2.0 * re1;
  Report rep;
  rep.title = fmt::format(
      "Stokes-regime trend of a settling sphere (ten Cate's E1 sphere and box, 4 times the "
      "viscosity), 3-D, d = {:.3g} dp",
      spacings);
  rep.reference = fmt::format(
      "Stokes: speed proportional to the excess weight; below Stokes' unbounded {:.4g} m/s", u_s);
  rep.lines.push_back("weight x1: " + settling_line(r1, c, spacings));
  rep.lines.push_back("weight x2: " + settling_line(r2, heavy, spacings));
  rep.lines.push_back(fmt::format(
      "speed ratio {:.4f} (Stokes 2; Oseen's (3/16) Re lowers it by {:.2g} %); u / u_Stokes = "
      "{:.3f}",
      ratio, 100.0 * (1.0 - (1.0 + 3.0 / 16.0 * re1) / (1.0 + 3.0 / 16.0 * re2)),
      r1.terminal_m_s / u_s));
  rep.series["t_s"] = r1.t_s;
  rep.series["speed_m_s"] = r1.speed_m_s;
  rep.series["speed_twice_weight_m_s"] = r2.speed_m_s;
  // Linearity within 5 %: inertia (Oseen's (3/16) Re, Re ≈ 0.1 and 0.2) takes about 2 % off the
  // ratio, and the lid, which the heavier sphere leaves twice as fast, adds about 2 % (Lorentz's
  // (9/8) R/h for a sphere moving away from a wall, h ≈ 2.5 d against 2.7 d); the rest is margin.
  rep.checks.push_back(abs_at_most("speed ratio / 2 - 1", 0.5 * ratio - 1.0, 0.05));
  // Walls, the unsteady approach and inertia only slow the sphere: below Stokes' unbounded speed.
  rep.checks.push_back(at_most("u / u_Stokes (weight x1)", r1.terminal_m_s / u_s, 1.0));
  // And not over-damped: above half of it. At the terminal speed the side walls alone leave 0.69
  // of it (the inscribed cylinder, Haberman & Sayre 1958, d/D = 0.15, an upper bound of their
  // effect) and the lid 0.8 (1/(1 + 9/8 R/h) at h = 2.2 d).
  rep.checks.push_back(at_least("u / u_Stokes (weight x1)", r1.terminal_m_s / u_s, 0.5));
  rep.checks.push_back(at_most("fluid particles inside the ball (largest count)",
                               static_cast<double>(std::max(r1.inside, r2.inside)), 0.0));
  return rep;
}

}  // namespace millsim::sim::verify
