// Checkpoints: the complete state of a run (every system, its contact histories, the analysis
// accumulators and the run loop's schedules and output positions), written in a versioned,
// checksummed binary file (io/binary.hpp) so that `millsim run --resume DIR` continues the run
// with the same results as if it had never stopped.
//
// Files in the run folder: checkpoint.bin (the latest) and checkpoint.prev.bin (the one before).
// checkpoint.bin is replaced atomically (temp file, fsync, rename), so a crash or a full disk
// while writing leaves the previous checkpoint in place; the previous one is kept as well, in case
// the latest is damaged later.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "millsim/analysis/impact_histogram.hpp"
#include "millsim/analysis/torque_meter.hpp"
#include "millsim/config/config.hpp"
#include "millsim/coupling/dem_fem.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/fem/system.hpp"
#include "millsim/io/vtk.hpp"
#include "millsim/sph/system.hpp"

namespace millsim::sim {

// 2: the FE structure, the probes file and their schedules.
// 3: the DEM-FEM contacts, the collision energy histogram, impact energies of wall contacts.
// 4: the pulp (SPH fluid, boundary particles, neighbour lists) and its probes.
// 5: the pulp's no-penetration corrections of the last step and their count.
// 6: the wet mill (the pulp's work on the balls), the pulp's probe and torque averages.
// 7: the wet mill on the FE structure (the pulp's work on the structure).
// 8: the pulp's fluid pairs listed once (half list).
// 9: the DEM over ranks (per-rank files).
inline constexpr std::uint32_t kCheckpointFormatVersion = 11;  // 11: DEM-FEM contacts over ranks
inline constexpr const char* kCheckpointFile = "checkpoint.bin";
inline constexpr const char* kPreviousCheckpointFile = "checkpoint.prev.bin";

// Where a growing CSV file stood at the checkpoint.
struct FileMark {
  std::uint64_t bytes = 0;
  std::uint64_t rows = 0;
};

// The run loop's own state: step count, output schedules and counters, energy references.
struct RunState {
  long long step = 0;
  int frame = 0;  // VTK frames written
  double next_energy_s = 0.0, next_frame_s = 0.0, next_shape_s = 0.0, next_checkpoint_s = 0.0;
  std::uint64_t written_samples = 0;  // torque samples already in torque.csv
  double pair_contacts_sum = 0.0;
  long long contact_samples = 0;
  dem::EnergyBudget e0, e_drive_start;
  bool drive_started = false;
  double wall_time_s = 0.0;  // wall-clock time of the run's parts before this one
  int restarts = 0;          // how often the run was resumed
  std::vector<io::PvdEntry> series;
  FileMark torque_csv, torque_full_csv, energy_csv, probes_csv;
  double next_probe_s = 0.0;
  double fe_kinetic0_J = 0.0;  // the structure's kinetic energy at the start (energy balance)
  bool peaks_reset = false;    // the lifter stress peaks restarted at the averaging window
  // The coupled mill: total energy ledgers at the drive start, and the torque integrals of the
  // averaging window (structure drive and contact forces on the structure).
  double total_supplied_start_J = 0.0, total_residual_start_J = 0.0;
  double structure_torque_integral_Nms = 0.0, contact_torque_integral_Nms = 0.0;
  double coupled_torque_window_s = 0.0;
  std::vector<double> probe_deflection_max_m;  // per probe, in the averaging window
  double pulp_potential0_J = 0.0;              // the pulp's potential energy at the start
  double pulp_pressure_max_Pa = 0.0;           // largest particle pressure at the probe times
  // The averaging window's pulp probes (sums per probe) and the pulp's torque on the mill.
  std::vector<double> pulp_probe_sum_Pa;
  long long pulp_probe_samples = 0;
  double pulp_torque_integral_Nms = 0.0, pulp_torque_window_s = 0.0;
  double pulp_work_on_balls_J = 0.0;  // the wet mill: the pulp's work on the balls
  // The wet mill on the FE structure: the pulp's copy of the structure surface.
  std::vector<Vec3> pulp_structure_wall_m, pulp_structure_wall_velocity_m_s, pulp_structure_body_m;
  double pulp_structure_omega_rad_s = 0.0, pulp_work_on_structure_J = 0.0;
};

struct Checkpoint {
  std::string millsim_version;
  std::filesystem::path scenario_source;  // the scenario file the run started from
  std::string scenario_text;              // its canonical text (every key)
  double time_s = 0.0;
  RunState run;
  dem::DemState dem;  // empty without balls
  bool has_structure = false;
  fem::FeState structure;
  bool has_contact = false;
  coupling::DemFemState contact;
  bool has_pulp = false;
  sph::SphState pulp;
  analysis::ImpactHistogram::State impacts;
  analysis::TorqueMeterState torque;
  std::vector<double> shape_occupancy;
  int shape_snapshots = 0;
};

// The checkpoint files of a rank: checkpoint.bin and checkpoint.prev.bin for rank 0 (and a run on
// one rank), checkpoint.rank<r>.bin and checkpoint.rank<r>.prev.bin for rank r of a run over
// several (each rank writes its own state, all in the run folder).
std::string checkpoint_file_name(int rank, bool previous = false);

// Writes dir/checkpoint.bin crash-safely, keeping the former one as checkpoint.prev.bin (rank r:
// the rank's files).
void write_checkpoint(const std::filesystem::path& dir, const Checkpoint& checkpoint, int rank = 0);
// Reads one checkpoint file; throws millsim::Error saying what is wrong with it.
Checkpoint read_checkpoint(const std::filesystem::path& file);
// The latest readable checkpoint of a run folder: checkpoint.bin, or checkpoint.prev.bin when the
// former is missing or damaged (a warning names the reason). Throws millsim::Error when neither
// can be read.
// With previous_only, the previous checkpoint alone (the ranks of a run fall back together when
// their latest ones are of different steps).
Checkpoint read_latest_checkpoint(const std::filesystem::path& dir, int rank = 0,
                                  bool previous_only = false);

// The keys a resumed run may change with --set (none changes the physics of what is already
// simulated): the end time, the thread count, the progress and checkpoint intervals.
const std::vector<std::string>& resumable_keys();

// The scenario of a resumed run: the checkpoint's own, with the overrides applied. An override of
// any other key than resumable_keys() is an InputError.
config::Config resume_config(const Checkpoint& checkpoint,
                             const std::vector<std::string>& overrides);

}  // namespace millsim::sim
