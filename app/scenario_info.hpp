// `millsim info` (and the head of `millsim run`): what a scenario builds, printed on stdout.
#pragma once

#include "millsim/sim/simulation.hpp"

namespace millsim::app {

// Mill, charge, speeds, time steps, the decomposition over `ranks` (when more than one), the
// structure and pulp when present, the power models' estimates, and the cost of the run.
void print_info(const sim::Simulation& sim, int ranks);

}  // namespace millsim::app
