// The progress display of a run on stderr: the settling of the charge, then a bar with the
// simulated time, the rate and the time left; one line each on a terminal, redrawn in place.
#pragma once

#include <string>

#include "millsim/sim/simulation.hpp"

namespace millsim::app {

// "1h02m", "3m05s", "42s"; "?" for an unknown duration.
std::string duration_text(double seconds);

// The text of one report; tty: redrawn in place on a terminal, else one line each.
std::string progress_text(const sim::Progress& p, bool tty);

// Prints reports to stderr (sim::RunOptions::report).
void print_progress(const sim::Progress& p);

}  // namespace millsim::app
