// The verification cases of the SPH pulp as runnable scenarios (cases/verification/*.toml,
// `millsim verify`): each builds its published set-up, runs it and compares with its reference,
// returning the comparisons as checks with their gates. The verification tests run the same
// scenario files, so what a user runs is what CI checks.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "millsim/config/config.hpp"
#include "millsim/core/comm.hpp"
#include "millsim/sph/kernel.hpp"
#include "millsim/sph/system.hpp"

namespace millsim::sim::verify {

// One comparison with its gate.
struct Check {
  enum class Kind { abs_at_most, at_most, at_least };
  std::string what;  // e.g. "floor load / (rho g H) - 1"
  double value = 0.0;
  double limit = 0.0;
  Kind kind = Kind::abs_at_most;
  bool passed() const;
  std::string gate_text() const;  // "|x| <= 0.01" etc.
};

Check abs_at_most(std::string what, double value, double limit);  // |value| <= limit
Check at_most(std::string what, double value, double limit);      // value <= limit
Check at_least(std::string what, double value, double limit);     // value >= limit

struct Report {
  std::string title;               // the case and its resolution
  std::string reference;           // what it is compared with
  std::vector<std::string> lines;  // the details, one line each
  std::vector<Check> checks;
  nlohmann::json series = nlohmann::json::object();  // curves for plots, e.g. {"T": [...]}
  bool passed() const;
  nlohmann::json to_json() const;
};

// Runs the case a verification scenario names (schema: config::verification_schema()).
Report run(const config::Config& cfg);

Report hydrostatic_tank(sph::KernelType kernel, int refine);
Report poiseuille(int refine);
// Over the ranks of comm (null: one rank), in slabs along the tank: the front crosses the cut.
Report dam_break(int dimension, int refine, const Comm* comm = nullptr);
Report drum_spin_up(int refine);
Report conservation(int dimension, int refine);

// Pulp and balls (SPH-DEM, docs/theory.md sec. 14): a ball held fixed in liquid at rest
// (buoyancy), a ball lighter than the liquid floating free (its depth), and a ball moving
// through liquid in a periodic box without gravity (momentum of ball and fluid together).
Report ball_buoyancy(double spacings);
Report ball_floating(double spacings);
// The depth a sphere of radius R floats at, density_ratio = rho_b / rho_f in (0, 1).
double floating_depth(double R, double density_ratio);
Report ball_momentum(double spacings);
// The settling sphere of ten Cate et al. (2002), case E1: terminal speed against the measured.
Report ball_settling(double spacings);
// Its Stokes-regime trend (CI): in a four times more viscous liquid the speed doubles with the
// excess weight.
Report ball_settling_stokes(double spacings);

// Pulp on the structure (SPH-FEM, docs/theory.md sec. 15): an elastic plate clamped at both
// ends under a water column (O'Connor & Rogers 2021), its mid-span deflection against plate
// theory.
Report elastic_plate(int refine);

// The closed tank of the conservation case (a dam break against the far wall), run for `steps`
// steps on the current thread count: its state, for comparisons across thread counts.
sph::SphState closed_tank_state(int dimension, int cells_per_a, long steps);

}  // namespace millsim::sim::verify
