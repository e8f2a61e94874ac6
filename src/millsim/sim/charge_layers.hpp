// Close-packed layers: a placement that holds any charge the mill can: the balls sorted by size,
// largest first, in horizontal layers from the bottom of the free cylinder up, each a triangular
// lattice spaced by (1 + gap) × its largest ball; a layer of the same spacing as the one below
// sits on its hollows (hexagonal close packing, solid fraction 0.74 / (1 + gap)³).
#pragma once

#include <vector>

#include "millsim/dem/balls.hpp"
#include "millsim/sim/scenario.hpp"

namespace millsim::sim {

// The balls of diameters_m (in that order) at rest in close-packed layers. Throws InputError,
// naming the key that sets the ball count and how many balls fitted, when the layers reach the
// top of the free radius first.
dem::Balls place_in_layers(const Scenario& s, const std::vector<double>& diameters_m);

}  // namespace millsim::sim
