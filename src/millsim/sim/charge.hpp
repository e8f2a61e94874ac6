// The ball charge of a scenario: its initial non-overlapping placement in the mill (the sizes are
// in sim/charge_sizes.hpp).
#pragma once

#include <string>
#include <vector>

#include "millsim/dem/balls.hpp"
#include "millsim/sim/charge_sizes.hpp"
#include "millsim/sim/scenario.hpp"

namespace millsim::sim {

// Number of sites of the initial lattice for balls of largest diameter d_max_m (without building
// it): the most balls the lattice placement can hold.
double lattice_site_count(const Scenario& s, double d_max_m);

// The placement charge.placement asks for, "auto" resolved: the lattice where it has a site for
// every ball, close-packed layers (sim/charge_layers.hpp) where not.
Placement placement_for(const Scenario& s, const std::vector<double>& diameters_m);

// Places the balls at rest, as placement_for says: on a jittered cubic lattice of spacing
// (1 + gap) d_max inside the free radius, lowest sites first, or in close-packed layers. Throws
// InputError when the charge does not fit.
dem::Balls place_charge(const Scenario& s, const std::vector<double>& diameters_m);

}  // namespace millsim::sim
