// The ball charge of a scenario: the ball sizes (from a filling fraction or an explicit list) and
// their initial non-overlapping placement in the lower part of the mill.
#pragma once

#include <string>
#include <vector>

#include "millsim/dem/balls.hpp"
#include "millsim/sim/scenario.hpp"

namespace millsim::sim {

// Ball count for a filling fraction J: N = J (1 − φ) V_drum / E[V_ball] (or the sum of a list's
// counts). Saturates at the largest long long for absurdly small balls.
long long ball_count_for_filling(const Scenario& s);

// The same before rounding, as a double that may exceed any integer (for the size checks).
double ball_count_estimate(const Scenario& s);

// The key that sets the number of balls (charge.filling_fraction, or charge.counts for a list),
// and its value as the user wrote it: for messages.
std::string count_key(const ChargeSpec& c);
std::string count_value(const ChargeSpec& c);

// Number of sites of the initial lattice for balls of largest diameter d_max_m (without building
// it): the most balls place_charge can place.
double lattice_site_count(const Scenario& s, double d_max_m);

// Diameters of every ball, largest first is not implied (random order for a distribution).
std::vector<double> ball_diameters(const Scenario& s);

// Places the balls on a jittered cubic lattice of spacing (1 + gap) d_max inside the free radius,
// lowest sites first, at rest. Throws InputError when the charge does not fit.
dem::Balls place_charge(const Scenario& s, const std::vector<double>& diameters_m);

}  // namespace millsim::sim
