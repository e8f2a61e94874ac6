// spectra.csv: amplitude spectra of several signals on one frequency axis (structure probes,
// torque), as analysis::amplitude_spectrum gives them.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace millsim::io {

// Columns frequency_Hz, then one column per name holding amplitudes[i] (the signal's own unit).
// Throws millsim::Error, before writing anything, when names and amplitudes differ in number, a
// spectrum's length differs from frequency_Hz's, or a name is repeated or is "frequency_Hz".
// Written atomically.
void write_spectra_csv(const std::filesystem::path& path, const std::vector<double>& frequency_Hz,
                       const std::vector<std::string>& names,
                       const std::vector<std::vector<double>>& amplitudes);

}  // namespace millsim::io
