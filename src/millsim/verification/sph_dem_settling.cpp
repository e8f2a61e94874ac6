// The settling sphere of ten Cate et al. (2002), case E1
// (cases/verification/sph-dem-settling-fine.toml): its terminal speed against the measured.
#include <fmt/format.h>

#include "millsim/verification/case_config.hpp"
#include "millsim/verification/cases.hpp"
#include "millsim/verification/settling_sphere.hpp"

namespace millsim::verification {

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
  // The SPH–DEM coupling's acceptance: within 10 % of the measurement.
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

Report run_sph_dem_settling(const config::Config& cfg) {
  return ball_settling(ball_spacings_from(cfg));
}

}  // namespace millsim::verification
