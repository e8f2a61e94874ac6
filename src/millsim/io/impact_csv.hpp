// impact_energy.csv: the collision energy spectrum of a run (analysis::ImpactHistogram), one row
// per logarithmic energy bin with counts, energies and fractions per collision kind.
#pragma once

#include <filesystem>

#include "millsim/analysis/impact_histogram.hpp"

namespace millsim::io {

// The upper edge written for the "above" row: a finite stand-in for +∞, so the file stays purely
// numeric for every reader.
inline constexpr double kImpactAboveUpperEdge_J = 1e300;

// Columns energy_low_J,energy_high_J,energy_mid_J, then for each kind <kind>_count,
// <kind>_energy_J (sum of the energies in the row) and <kind>_fraction (count / total of that kind,
// 0 when the kind has no collision). energy_mid_J is the geometric mean of the bin's edges.
// The table is rectangular and numeric, with no comment lines: the first row holds the collisions
// below the range, [0, min), with energy_mid_J = min; then one row per bin; the last row holds
// those at or above it, [max, 1e300), with energy_mid_J = max. Rejected (negative or non-finite)
// energies are not written. Written atomically.
void write_impact_csv(const std::filesystem::path& path, const analysis::ImpactHistogram& h);

}  // namespace millsim::io
