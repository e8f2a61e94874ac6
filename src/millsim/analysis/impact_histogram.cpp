// Logarithmic collision-energy bins per collision kind.
#include "millsim/analysis/impact_histogram.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "millsim/core/error.hpp"

namespace millsim::analysis {

namespace {

// A bin count this close below a whole number is that whole number: log10 of a ratio of round
// numbers (10 / 1e-8) is not exact in binary.
constexpr double kBinCountRoundOff = 1e-9;

void check_settings(const ImpactHistogramSettings& s) {
  if (!(s.min_energy_J > 0.0) || !std::isfinite(s.min_energy_J)) {
    throw Error(fmt::format(
        "ImpactHistogram: min_energy_J = {}: expected a positive, finite energy", s.min_energy_J));
  }
  if (!(s.max_energy_J > s.min_energy_J) || !std::isfinite(s.max_energy_J)) {
    throw Error(
        fmt::format("ImpactHistogram: max_energy_J = {}: expected a finite energy above "
                    "min_energy_J = {}",
                    s.max_energy_J, s.min_energy_J));
  }
  if (s.bins_per_decade < 1) {
    throw Error(fmt::format("ImpactHistogram: bins_per_decade = {}: expected at least 1",
                            s.bins_per_decade));
  }
}

void check_kinds(const std::vector<std::string>& kinds) {
  if (kinds.empty()) throw Error("ImpactHistogram: needs at least one collision kind");
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    if (kinds[i].empty())
      throw Error(fmt::format("ImpactHistogram: collision kind {} has no name", i));
    if (std::find(kinds.begin(), kinds.begin() + static_cast<std::ptrdiff_t>(i), kinds[i]) !=
        kinds.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw Error(fmt::format("ImpactHistogram: collision kind \"{}\" is listed twice", kinds[i]));
    }
  }
}

template <typename T>
void check_size(const char* name, const std::vector<T>& v, std::size_t expected) {
  if (v.size() != expected) {
    throw Error(
        fmt::format("ImpactHistogram::restore: {} holds {} values, this histogram needs {} "
                    "(a checkpoint of another histogram layout?)",
                    name, v.size(), expected));
  }
}

}  // namespace

ImpactHistogram::ImpactHistogram(std::vector<std::string> kinds, ImpactHistogramSettings settings)
    : kinds_(std::move(kinds)), settings_(settings) {
  check_settings(settings_);
  check_kinds(kinds_);

  const double bpd = settings_.bins_per_decade;
  const double nominal_bins = std::log10(settings_.max_energy_J / settings_.min_energy_J) * bpd;
  if (!(nominal_bins <= static_cast<double>(kMaxBins))) {
    throw Error(
        fmt::format("ImpactHistogram: {} to {} J at {} bins per decade needs {:.0f} bins, "
                    "more than the {} allowed",
                    settings_.min_energy_J, settings_.max_energy_J, settings_.bins_per_decade,
                    std::ceil(nominal_bins), kMaxBins));
  }
  const auto bins = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::ceil(nominal_bins - kBinCountRoundOff)));

  edges_J_.resize(bins + 1);
  for (std::size_t b = 0; b < bins; ++b) {
    edges_J_[b] = settings_.min_energy_J * std::pow(10.0, static_cast<double>(b) / bpd);
  }
  edges_J_[bins] = settings_.max_energy_J;  // clipped: exactly max, whatever the round-off

  const std::size_t k = kinds_.size();
  state_.counts.assign(k * bins, 0);
  state_.energy_sums_J.assign(k * bins, 0.0);
  state_.below.assign(k, 0);
  state_.above.assign(k, 0);
  state_.rejected.assign(k, 0);
  state_.below_energy_sums_J.assign(k, 0.0);
  state_.above_energy_sums_J.assign(k, 0.0);
}

void ImpactHistogram::add(std::size_t kind, double energy_J) {
  check_kind(kind);
  if (!std::isfinite(energy_J) || energy_J < 0.0) {
    ++state_.rejected[kind];
    return;
  }
  if (energy_J < edges_J_.front()) {
    ++state_.below[kind];
    state_.below_energy_sums_J[kind] += energy_J;
    return;
  }
  if (energy_J >= edges_J_.back()) {
    ++state_.above[kind];
    state_.above_energy_sums_J[kind] += energy_J;
    return;
  }
  // The logarithm gives the bin up to round-off; the stored edges decide, so that an energy equal
  // to an edge always lands in the bin that starts there.
  const std::size_t bins = bin_count();
  const double position = std::log10(energy_J / settings_.min_energy_J) * settings_.bins_per_decade;
  auto b = std::min(bins - 1, static_cast<std::size_t>(std::max(0.0, position)));
  while (b > 0 && energy_J < edges_J_[b]) --b;
  while (b + 1 < bins && energy_J >= edges_J_[b + 1]) ++b;
  ++state_.counts[kind * bins + b];
  state_.energy_sums_J[kind * bins + b] += energy_J;
}

double ImpactHistogram::lower_edge_J(std::size_t bin) const {
  if (bin >= bin_count()) {
    throw Error(fmt::format("ImpactHistogram: bin {} out of range ({} bins)", bin, bin_count()));
  }
  return edges_J_[bin];
}

double ImpactHistogram::upper_edge_J(std::size_t bin) const {
  if (bin >= bin_count()) {
    throw Error(fmt::format("ImpactHistogram: bin {} out of range ({} bins)", bin, bin_count()));
  }
  return edges_J_[bin + 1];
}

std::uint64_t ImpactHistogram::count(std::size_t kind, std::size_t bin) const {
  return state_.counts[slot(kind, bin)];
}

double ImpactHistogram::energy_sum_J(std::size_t kind, std::size_t bin) const {
  return state_.energy_sums_J[slot(kind, bin)];
}

std::uint64_t ImpactHistogram::below(std::size_t kind) const {
  check_kind(kind);
  return state_.below[kind];
}

std::uint64_t ImpactHistogram::above(std::size_t kind) const {
  check_kind(kind);
  return state_.above[kind];
}

double ImpactHistogram::below_energy_J(std::size_t kind) const {
  check_kind(kind);
  return state_.below_energy_sums_J[kind];
}

double ImpactHistogram::above_energy_J(std::size_t kind) const {
  check_kind(kind);
  return state_.above_energy_sums_J[kind];
}

std::uint64_t ImpactHistogram::rejected(std::size_t kind) const {
  check_kind(kind);
  return state_.rejected[kind];
}

std::uint64_t ImpactHistogram::total(std::size_t kind) const {
  check_kind(kind);
  const auto first = state_.counts.begin() + static_cast<std::ptrdiff_t>(kind * bin_count());
  std::uint64_t sum = state_.below[kind] + state_.above[kind];
  for (auto it = first; it != first + static_cast<std::ptrdiff_t>(bin_count()); ++it) sum += *it;
  return sum;
}

std::size_t ImpactHistogram::kind_index(const std::string& name) const {
  const auto it = std::find(kinds_.begin(), kinds_.end(), name);
  if (it == kinds_.end()) {
    throw Error(fmt::format("ImpactHistogram: no collision kind \"{}\"", name));
  }
  return static_cast<std::size_t>(it - kinds_.begin());
}

void ImpactHistogram::restore(State state) {
  const std::size_t k = kinds_.size();
  check_size("counts", state.counts, k * bin_count());
  check_size("energy_sums_J", state.energy_sums_J, k * bin_count());
  check_size("below", state.below, k);
  check_size("above", state.above, k);
  check_size("rejected", state.rejected, k);
  check_size("below_energy_sums_J", state.below_energy_sums_J, k);
  check_size("above_energy_sums_J", state.above_energy_sums_J, k);
  state_ = std::move(state);
}

void ImpactHistogram::check_kind(std::size_t kind) const {
  if (kind >= kinds_.size()) {
    throw Error(fmt::format("ImpactHistogram: collision kind {} out of range ({} kinds)", kind,
                            kinds_.size()));
  }
}

std::size_t ImpactHistogram::slot(std::size_t kind, std::size_t bin) const {
  check_kind(kind);
  if (bin >= bin_count()) {
    throw Error(fmt::format("ImpactHistogram: bin {} out of range ({} bins)", bin, bin_count()));
  }
  return kind * bin_count() + bin;
}

}  // namespace millsim::analysis
