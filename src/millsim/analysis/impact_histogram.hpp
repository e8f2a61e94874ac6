// ImpactHistogram: the collision (impact) energy spectrum of a DEM charge, counts of collisions per
// logarithmic energy bin for each kind of collision (ball–ball, ball–liner, ...), the classical DEM
// mill result that links charge motion to breakage.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace millsim::analysis {

struct ImpactHistogramSettings {
  double min_energy_J = 1e-8;  // lower edge of the first bin
  double max_energy_J = 10.0;  // upper edge of the last bin
  int bins_per_decade = 5;
};

// Bins are half-open, [low, high): an energy on an edge belongs to the bin above it. Edges are
// geometric, low(b) = min·10^(b/bins_per_decade); there are ⌈decades·bins_per_decade⌉ bins over
// decades = log10(max/min), and the last bin's upper edge is clipped to max exactly, so that bin
// is narrower when the range is not a whole number of bins. (A shortfall within 1e-9 of a bin is
// taken as round-off: 1e-8 to 10 J at 5 per decade gives 45 bins, not 46.)
// Per kind, an energy below min counts as "below", one at or above max as "above"; negative and
// non-finite energies are not collisions one can bin: they are counted as "rejected" only.
class ImpactHistogram {
 public:
  // Throws millsim::Error for min ≤ 0, max ≤ min, either not finite, bins_per_decade < 1, more
  // than kMaxBins bins, no kinds, or a kind name that is empty or repeated.
  explicit ImpactHistogram(std::vector<std::string> kinds, ImpactHistogramSettings settings = {});

  static constexpr std::size_t kMaxBins = 100000;  // guards against a runaway range or density

  // One collision of kind `kind` (an index into kinds()) that dissipated or carried energy_J.
  // Throws millsim::Error for a kind out of range.
  void add(std::size_t kind, double energy_J);

  std::size_t bin_count() const { return edges_J_.size() - 1; }
  double lower_edge_J(std::size_t bin) const;
  double upper_edge_J(std::size_t bin) const;

  std::uint64_t count(std::size_t kind, std::size_t bin) const;
  double energy_sum_J(std::size_t kind, std::size_t bin) const;  // sum of the energies binned there
  std::uint64_t below(std::size_t kind) const;
  std::uint64_t above(std::size_t kind) const;
  double below_energy_J(std::size_t kind) const;  // sum of the energies below min
  double above_energy_J(std::size_t kind) const;  // sum of the energies at or above max
  std::uint64_t rejected(std::size_t kind) const;
  // Every collision of a kind: the bins plus below and above (rejected ones are not included).
  std::uint64_t total(std::size_t kind) const;

  const std::vector<std::string>& kinds() const { return kinds_; }
  std::size_t kind_index(const std::string& name) const;  // throws millsim::Error if unknown
  const ImpactHistogramSettings& settings() const { return settings_; }

  // Plain state for checkpoints. counts and energy_sums_J are kind-major: [kind·bin_count() + bin];
  // the other vectors hold one value per kind.
  struct State {
    std::vector<std::uint64_t> counts;
    std::vector<double> energy_sums_J;
    std::vector<std::uint64_t> below, above, rejected;
    std::vector<double> below_energy_sums_J, above_energy_sums_J;
  };
  const State& state() const { return state_; }
  // Throws millsim::Error when a vector's size does not match this histogram's kinds and bins.
  void restore(State state);

 private:
  void check_kind(std::size_t kind) const;
  std::size_t slot(std::size_t kind, std::size_t bin) const;  // index into counts, checked

  std::vector<std::string> kinds_;
  ImpactHistogramSettings settings_;
  std::vector<double> edges_J_;  // bin_count() + 1 edges, edges_J_.back() == max_energy_J
  State state_;
};

}  // namespace millsim::analysis
