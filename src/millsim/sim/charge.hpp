// The ball charge of a scenario: the ball sizes (from a filling fraction or an explicit list) and
// their initial non-overlapping placement in the lower part of the mill.
#pragma once

#include <vector>

#include "millsim/dem/balls.hpp"
#include "millsim/sim/scenario.hpp"

namespace millsim::sim {

// Ball count for a filling fraction J: N = J (1 − φ) V_drum / E[V_ball].
long long ball_count_for_filling(const Scenario& s);

// Diameters of every ball, largest first is not implied (random order for a distribution).
std::vector<double> ball_diameters(const Scenario& s);

// Places the balls on a jittered cubic lattice of spacing (1 + gap) d_max inside the free radius,
// lowest sites first, at rest. Throws InputError when the charge does not fit.
dem::Balls place_charge(const Scenario& s, const std::vector<double>& diameters_m);

}  // namespace millsim::sim
