// The settling sphere's Stokes-regime trend (cases/verification/sph-dem-settling.toml): the
// speed doubles with the excess weight.
#include <fmt/format.h>
#include <algorithm>

#include "millsim/verification/case_config.hpp"
#include "millsim/verification/cases.hpp"
#include "millsim/verification/settling_sphere.hpp"

namespace millsim::verification {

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

Report run_sph_dem_settling_stokes(const config::Config& cfg) {
  return ball_settling_stokes(ball_spacings_from(cfg));
}

}  // namespace millsim::verification
