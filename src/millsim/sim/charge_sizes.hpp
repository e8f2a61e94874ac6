// The ball sizes of a charge: how many balls a filling holds and the diameter of each, for every
// size distribution of [charge] (mono, uniform by number, a list, Gaudin–Schuhmann and
// Rosin–Rammler by mass).
#pragma once

#include <string>
#include <vector>

#include "millsim/sim/scenario.hpp"

namespace millsim::sim {

// Ball count for a filling fraction J: N = J (1 − φ) V_drum / E[V_ball] (or the sum of a list's
// counts; for a list by mass, the sum of each size's share). Saturates at the largest long long
// for absurdly small balls.
long long ball_count_for_filling(const Scenario& s);

// The same before rounding, as a double that may exceed any integer (for the size checks).
double ball_count_estimate(const Scenario& s);

// Volume of the charge's balls (m³): J (1 − φ) V_drum for a filling, the sum over a list.
double charge_solid_volume_m3(const Scenario& s);

// Number-mean ball diameter of the charge's distribution (m).
double mean_diameter_m(const Scenario& s);

// The key that sets the number of balls (charge.filling_fraction, or charge.counts for a list),
// and its value as the user wrote it: for messages.
std::string count_key(const ChargeSpec& c);
std::string count_value(const ChargeSpec& c);

// Diameters of every ball, in no particular order (random for a distribution).
std::vector<double> ball_diameters(const Scenario& s);

}  // namespace millsim::sim
