// impact_energy.csv from an ImpactHistogram.
#include "millsim/io/impact_csv.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "millsim/io/csv.hpp"

namespace millsim::io {

void write_impact_csv(const std::filesystem::path& path, const analysis::ImpactHistogram& h) {
  const std::size_t kinds = h.kinds().size();
  std::vector<std::string> columns = {"energy_low_J", "energy_high_J", "energy_mid_J"};
  for (const auto& kind : h.kinds()) {
    columns.push_back(kind + "_count");
    columns.push_back(kind + "_energy_J");
    columns.push_back(kind + "_fraction");
  }

  std::vector<double> totals(kinds);
  for (std::size_t k = 0; k < kinds; ++k) totals[k] = static_cast<double>(h.total(k));
  std::vector<std::vector<double>> rows;
  rows.reserve(h.bin_count() + 2);
  // One row: the edges, then per kind its count (from count_of) and energy (from energy_of).
  const auto add_row = [&](double low_J, double high_J, double mid_J, auto count_of,
                           auto energy_of) {
    std::vector<double> row = {low_J, high_J, mid_J};
    for (std::size_t k = 0; k < kinds; ++k) {
      const auto n = static_cast<double>(count_of(k));
      row.push_back(n);
      row.push_back(energy_of(k));
      row.push_back(totals[k] > 0.0 ? n / totals[k] : 0.0);
    }
    rows.push_back(std::move(row));
  };

  const double min_J = h.settings().min_energy_J;
  const double max_J = h.settings().max_energy_J;
  add_row(
      0.0, min_J, min_J, [&](std::size_t k) { return h.below(k); },
      [&](std::size_t k) { return h.below_energy_J(k); });
  for (std::size_t b = 0; b < h.bin_count(); ++b) {
    const double low_J = h.lower_edge_J(b);
    const double high_J = h.upper_edge_J(b);
    add_row(
        low_J, high_J, std::sqrt(low_J * high_J), [&](std::size_t k) { return h.count(k, b); },
        [&](std::size_t k) { return h.energy_sum_J(k, b); });
  }
  add_row(
      max_J, kImpactAboveUpperEdge_J, max_J, [&](std::size_t k) { return h.above(k); },
      [&](std::size_t k) { return h.above_energy_J(k); });

  write_csv_atomic(path, columns, rows);
}

}  // namespace millsim::io
