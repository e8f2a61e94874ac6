// spectra.csv from a frequency axis and named amplitude spectra.
#include "millsim/io/spectra_csv.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "millsim/core/error.hpp"
#include "millsim/io/csv.hpp"

namespace millsim::io {

void write_spectra_csv(const std::filesystem::path& path, const std::vector<double>& frequency_Hz,
                       const std::vector<std::string>& names,
                       const std::vector<std::vector<double>>& amplitudes) {
  if (names.size() != amplitudes.size()) {
    throw Error(fmt::format("{}: {} spectrum names for {} spectra", path.string(), names.size(),
                            amplitudes.size()));
  }
  std::vector<std::string> columns = {"frequency_Hz"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (amplitudes[i].size() != frequency_Hz.size()) {
      throw Error(fmt::format("{}: spectrum \"{}\" has {} values for {} frequencies", path.string(),
                              names[i], amplitudes[i].size(), frequency_Hz.size()));
    }
    if (std::find(columns.begin(), columns.end(), names[i]) != columns.end()) {
      throw Error(fmt::format("{}: spectrum name \"{}\" is used twice (or is the frequency column)",
                              path.string(), names[i]));
    }
    columns.push_back(names[i]);
  }

  std::vector<std::vector<double>> rows(frequency_Hz.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    rows[r].reserve(columns.size());
    rows[r].push_back(frequency_Hz[r]);
    for (const auto& spectrum : amplitudes) rows[r].push_back(spectrum[r]);
  }
  write_csv_atomic(path, columns, rows);
}

}  // namespace millsim::io
