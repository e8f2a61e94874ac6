#include <algorithm>

#include "millsim/analysis/spectrum.hpp"
#include "millsim/io/spectra_csv.hpp"
#include "millsim/sim/observers/observers.hpp"

namespace millsim::sim {

void ProbeRecord::open() {
  const bool structure = p_.structure && !probes_.empty();
  if (!structure && !p_.pulp) return;
  std::vector<std::string> columns = {"time_s"};
  if (p_.pulp)
    for (const PulpProbe& p : p_.pulp->pulp().probes()) columns.push_back(p.name + "_pressure_Pa");
  for (const analysis::StructureProbe& p : probes_)
    for (const char* q : analysis::kStructureProbeQuantities) columns.push_back(p.name + "_" + q);
  csv_ = p_.folder.open_csv("probes.csv", columns, mark_);
}

// At the structure's rate: its probes' readings, with the pulp probes' pressures of the pulp's
// last step (the pulp's state changes once per SPH step).
void ProbeRecord::after_substep(double t_s) {
  if (!csv_ || t_s < next_row_s_ - 1e-12) return;
  write_structure_row(t_s);
  const double interval = p_.scenario.structure.probe_interval_s;
  next_row_s_ += interval > 0 ? interval : p_.scheduler.step_of_s(*p_.structure);
}

void ProbeRecord::write_structure_row(double t_s) {
  std::vector<double> row = {t_s};
  if (p_.pulp) {
    if (pulp_now_Pa_.empty())
      pulp_now_Pa_ = p_.pulp->pulp().probe_pressures_Pa(p_.drive.angle_at(t_s));
    row.insert(row.end(), pulp_now_Pa_.begin(), pulp_now_Pa_.end());
  }
  const fem::FeSystem& fe = p_.structure->fe();
  const double angle = p_.drive.angle_at(t_s);
  std::vector<double> values;
  values.reserve(6 * probes_.size());
  for (const analysis::StructureProbe& p : probes_) {
    const auto v = analysis::read_probe(fe, p, angle);
    values.insert(values.end(), v.begin(), v.end());
  }
  if (p_.comm.size() > 1) p_.comm.sum(values);
  for (std::size_t k = 0; k < probes_.size(); ++k) {
    const double deflection = values[6 * k + 5];
    if (t_s > p_.scenario.torque.settling_time_s) {
      if (deflection_max_m_.size() != probes_.size()) deflection_max_m_.assign(probes_.size(), 0.0);
      deflection_max_m_[k] = std::max(deflection_max_m_[k], deflection);
    }
  }
  row.insert(row.end(), values.begin(), values.end());
  csv_->write_row(row);
}

// The pulp's pressure at each probe (mill-frame probes turned with the mill), into the averages,
// and the largest particle pressure since the start.
void ProbeRecord::sample_pulp(double t_s, double angle_rad) {
  const PulpModel& pulp = p_.pulp->pulp();
  const std::vector<double> pressures = pulp.probe_pressures_Pa(angle_rad);
  if (p_.structure) {
    pulp_now_Pa_ = pressures;  // the structure's rows carry them
  } else {
    std::vector<double> row = {t_s};
    row.insert(row.end(), pressures.begin(), pressures.end());
    csv_->write_row(row);
  }
  if (t_s > p_.scenario.torque.settling_time_s) {
    if (pulp_sum_Pa_.size() != pressures.size()) pulp_sum_Pa_.assign(pressures.size(), 0.0);
    for (std::size_t k = 0; k < pressures.size(); ++k) pulp_sum_Pa_[k] += pressures[k];
    ++pulp_samples_;
  }
  pulp_pressure_max_Pa_ = std::max(pulp_pressure_max_Pa_, pulp.system().max_pressure_Pa());
}

void ProbeRecord::observe(double t_s, double angle_rad, bool outer_stepped) {
  if (!p_.pulp) return;
  if (p_.structure) {
    if (outer_stepped) sample_pulp(t_s, angle_rad);  // at every SPH step
  } else if (csv_ && t_s >= next_row_s_ - 1e-12) {
    sample_pulp(t_s, angle_rad);
    const double interval = p_.scenario.pulp.probe_interval_s;
    next_row_s_ += interval > 0 ? interval : p_.scheduler.dt_s();
  }
}

void ProbeRecord::finish(double t_s) {
  if (!csv_) return;
  csv_->flush();
  spectra_written_ = write_spectra(t_s);
}

// Amplitude spectra of the probes' accelerations after the settling time (the shock waves), from
// the whole record in probes.csv (a resumed run holds its earlier part only there).
bool ProbeRecord::write_spectra(double t_s) const {
  const double settling = p_.scenario.torque.settling_time_s;
  const double window = p_.scenario.structure.spectrum_window_s;
  const io::CsvTable table = io::read_csv(p_.folder / "probes.csv");
  const double from = window > 0.0 ? std::max(settling, t_s - window) : settling;
  std::size_t first_row = 0;
  while (first_row < table.rows.size() && table.rows[first_row][0] < from) ++first_row;
  const std::size_t samples = table.rows.size() - first_row;
  if (samples < 16) return false;
  const double dt_probe =
      (table.rows.back()[0] - table.rows[first_row][0]) / static_cast<double>(samples - 1);
  std::vector<std::string> names;
  std::vector<std::vector<double>> amplitudes;
  std::vector<double> frequency;
  for (std::size_t col = 1; col < table.columns.size(); ++col) {
    const std::string& name = table.columns[col];
    if (name.find("_acc_") == std::string::npos) continue;
    std::vector<double> signal(samples);
    for (std::size_t r = 0; r < samples; ++r) signal[r] = table.rows[first_row + r][col];
    analysis::Spectrum sp = analysis::amplitude_spectrum(signal, dt_probe);
    frequency = sp.frequency_Hz;
    names.push_back(name);
    amplitudes.push_back(std::move(sp.amplitude));
  }
  if (names.empty()) return false;
  io::write_spectra_csv(p_.folder / "spectra.csv", frequency, names, amplitudes);
  return true;
}

void ProbeRecord::save(io::ArchiveWriter& a) const {
  a.field("next_row_s", next_row_s_);
  a.field("deflection_max_m", deflection_max_m_);
  a.field("pulp_sum_Pa", pulp_sum_Pa_);
  a.field("pulp_samples", pulp_samples_);
  a.field("pulp_pressure_max_Pa", pulp_pressure_max_Pa_);
  a.field("csv", csv_ ? io::mark_of(*csv_) : mark_);
}

void ProbeRecord::load(io::ArchiveReader& a) {
  a.field("next_row_s", next_row_s_);
  a.field("deflection_max_m", deflection_max_m_);
  a.field("pulp_sum_Pa", pulp_sum_Pa_);
  a.field("pulp_samples", pulp_samples_);
  a.field("pulp_pressure_max_Pa", pulp_pressure_max_Pa_);
  a.field("csv", mark_);
}

void ProbeRecord::summarise(nlohmann::json& j) const {
  if (p_.structure) {
    j["spectra_written"] = spectra_written_;
    j["probes"] = nlohmann::json::array();
    for (std::size_t k = 0; k < probes_.size(); ++k) {
      const analysis::StructureProbe& p = probes_[k];
      j["probes"].push_back(
          {{"name", p.name},
           {"point_m", {p.point_m.x(), p.point_m.y(), p.point_m.z()}},
           {"element", p.element},
           {"node", p.node},
           // Largest deflection (displacement from the rigidly turned reference) in the window.
           {"deflection_max_m", k < deflection_max_m_.size() ? deflection_max_m_[k] : 0.0}});
    }
  }
  if (!p_.pulp) return;
  const auto& probes = p_.pulp->pulp().probes();
  j["pulp_pressure_max_Pa"] = pulp_pressure_max_Pa_;
  // Averages over the window after analysis.settling_time_s.
  nlohmann::json mean = nlohmann::json::object();
  for (std::size_t k = 0; k < probes.size(); ++k)
    mean[probes[k].name] =
        pulp_samples_ > 0 && k < pulp_sum_Pa_.size()
            ? nlohmann::json(pulp_sum_Pa_[k] / static_cast<double>(pulp_samples_))
            : nlohmann::json(nullptr);
  j["pulp_pressure_mean_Pa"] = mean;
  j["pulp_probes"] = nlohmann::json::array();
  for (const PulpProbe& p : probes)
    j["pulp_probes"].push_back({{"name", p.name},
                                {"point_m", {p.point_m.x(), p.point_m.y(), p.point_m.z()}},
                                {"frame", p.mill_frame ? "mill" : "lab"}});
}

}  // namespace millsim::sim
