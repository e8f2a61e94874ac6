// A Simulation: the dry mill built from a Scenario (drum, charge, DEM), the step loop with the
// prescribed drive, and the run's outputs (torque, energy, VTK, summary).
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include <optional>

#include "millsim/dem/system.hpp"
#include "millsim/sim/checkpoint.hpp"
#include "millsim/sim/drive.hpp"
#include "millsim/sim/scenario.hpp"

namespace millsim::sim {

// What a scenario builds, before anything runs (`millsim info`).
struct BuildInfo {
  std::size_t balls = 0;
  double ball_mass_kg = 0.0;
  double diameter_min_m = 0.0, diameter_max_m = 0.0, diameter_mean_m = 0.0;
  double filling_fraction = 0.0;  // realised: N V_ball / ((1 − φ) V_drum)
  double critical_speed_rpm = 0.0;
  double speed_rpm = 0.0;
  double contact_time_s = 0.0;  // shortest Hertz contact time at the reference speed
  double reference_speed_m_s = 0.0;
  double dt_s = 0.0;
  long long steps = 0;
  std::size_t wall_triangles = 0;
  double estimated_wall_time_s = 0.0;  // from a measured cost per ball-step, at the thread count
};

struct RunOptions {
  std::filesystem::path out_dir;
  bool progress = true;
  const std::atomic<bool>* stop_requested = nullptr;  // set by a signal handler: stop cleanly
};

class Simulation {
 public:
  explicit Simulation(Scenario scenario);
  ~Simulation();

  const BuildInfo& info() const { return info_; }
  const Scenario& scenario() const { return scenario_; }
  const dem::DemSystem& dem() const { return *dem_; }
  dem::DemSystem& mutable_dem() { return *dem_; }  // for tests that step the system themselves
  const DriveProfile& drive() const { return drive_; }

  // Makes the next run() continue from a checkpoint of this scenario instead of starting at t = 0.
  // The output files in the run folder are continued from where the checkpoint left them.
  void resume_from(Checkpoint checkpoint);

  // Runs to scenario().end_time_s, writing every output into options.out_dir. Returns the summary
  // (also written to summary.json). An interrupted run has "completed": false and, unless
  // checkpoint.at_end is false, leaves a checkpoint to resume from.
  nlohmann::json run(const RunOptions& options);

 private:
  Scenario scenario_;
  BuildInfo info_;
  DriveProfile drive_;
  std::unique_ptr<dem::DemSystem> dem_;
  std::optional<Checkpoint> resume_;
};

// Measured cost of one ball-step on one core of the reference machine, used for estimates.
inline constexpr double kEstimatedSecondsPerBallStep = 3.2e-7;  // dry SALA mill, docs/performance.md

}  // namespace millsim::sim
