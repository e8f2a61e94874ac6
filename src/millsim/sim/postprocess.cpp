#include "millsim/sim/postprocess.hpp"

#include <fmt/format.h>

#include <cmath>

#include "millsim/analysis/torque_meter.hpp"
#include "millsim/config/config.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/io/csv.hpp"
#include "millsim/io/json_file.hpp"
#include "millsim/io/torque_csv.hpp"
#include "millsim/sim/analysis_settings.hpp"
#include "millsim/sim/summary_keys.hpp"

namespace millsim::sim {

nlohmann::json postprocess_run(const std::filesystem::path& run_dir,
                               const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  for (const auto& o : overrides)
    if (o.rfind("analysis.", 0) != 0)
      throw InputError("--set", o, "an analysis.* key: post only recomputes the analysis");
  const fs::path scenario = run_dir / "scenario.toml";
  const fs::path full = run_dir / "torque_full.csv";
  if (!fs::exists(scenario))
    throw InputError("run folder", run_dir.string(),
                     "a millsim run folder (scenario.toml missing)");
  // The full-rate series where the run wrote it, otherwise its sampled torque.csv.
  const bool full_rate = fs::exists(full);
  const fs::path source = full_rate ? full : run_dir / "torque.csv";
  if (!fs::exists(source))
    throw InputError("run folder", run_dir.string(),
                     "a run with torque_full.csv or torque.csv (neither is there)");
  const config::Config cfg = config::load_config(scenario, overrides);

  // The run's checks of the analysis keys hold for the new ones too (the settling time between
  // full speed and the end of the run).
  const AnalysisSettings keys = analysis_settings(cfg);
  const analysis::TorqueMeterSettings& settings = keys.torque;

  // Replay the torque, each row a step ending at its time; the wrapped angle is unwrapped step by
  // step (a step turns the mill by far less than half a turn). A row of torque.csv is the mean
  // over its sampling interval: resampled at its own rate or a divisor of it, the means and bins
  // are those of the run; a finer rate than the file's cannot be had from it.
  const io::CsvTable table = io::read_csv(source);
  if (!full_rate && table.rows.size() >= 2) {
    const std::size_t c_time = table.column("time_s");
    const double file_rate_hz = 1.0 / (table.rows[1][c_time] - table.rows[0][c_time]);
    if (settings.sample_rate_hz > file_rate_hz * (1.0 + 1e-6))
      throw InputError("analysis.sample_rate_hz", fmt::format("{}", settings.sample_rate_hz),
                       fmt::format("at most the {:.6g} Hz of torque.csv: the run wrote no "
                                   "torque_full.csv (output.torque_full_rate = false)",
                                   file_rate_hz));
  }
  const std::size_t ct = table.column("time_s"), ca = table.column("angle_deg"),
                    cq = table.column("torque_Nm");
  analysis::TorqueMeter meter(settings);
  meter.start(0.0, 0.0);
  double t_prev = 0.0, wrapped_prev = 0.0, angle_deg = 0.0;
  for (const auto& row : table.rows) {
    double d = row[ca] - wrapped_prev;
    d -= 360.0 * std::round(d / 360.0);
    angle_deg += d;
    wrapped_prev = row[ca];
    meter.add(row[ct], row[ct] - t_prev, angle_deg * kRadPerDeg, row[cq]);
    t_prev = row[ct];
  }
  const analysis::TorqueResult r = meter.result();
  if (full_rate) io::write_torque_samples(run_dir / "torque.csv", meter.samples());
  io::write_torque_by_angle(run_dir / "torque_by_angle.csv", r);

  nlohmann::json summary = fs::exists(run_dir / "summary.json")
                               ? io::read_json(run_dir / "summary.json")
                               : nlohmann::json::object();
  put_torque_result(summary, r, cfg.real("mill.length_m"));
  summary["postprocessed"] = {
      {"sample_rate_hz", settings.sample_rate_hz},
      {"angle_bins", settings.angle_bins},
      {"settling_time_s",
       settings.settling_auto ? nlohmann::json("auto") : nlohmann::json(settings.settling_time_s)},
      {"sampling", keys.sampling},
      {"source", source.filename().string()}};
  io::write_json_atomic(run_dir / "summary.json", summary);
  return summary;
}

}  // namespace millsim::sim
