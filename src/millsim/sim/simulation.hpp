// A Simulation: the mill a Scenario describes, built (balls, FE structure, pulp and their
// couplings), and run through the Scheduler with its observers into a run folder.
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include <optional>

#include <functional>
#include "millsim/core/comm.hpp"

#include "millsim/analysis/structure_probes.hpp"
#include "millsim/coupling/dem_fem.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/fem/system.hpp"
#include "millsim/sim/checkpoint.hpp"
#include "millsim/sim/drive.hpp"
#include "millsim/sim/pulp.hpp"
#include "millsim/sim/scenario.hpp"

namespace millsim::sim {

// What a scenario builds, before anything runs (`millsim info`).
struct BuildInfo {
  std::size_t balls = 0;
  double ball_mass_kg = 0.0;
  double diameter_min_m = 0.0, diameter_max_m = 0.0, diameter_mean_m = 0.0;
  double filling_fraction = 0.0;  // realised: N V_ball / ((1 − φ) V_drum)
  std::string placement;          // "lattice" or "layers" (sim/charge.hpp)
  double placement_wall_s = 0.0;  // wall-clock time the placement took
  double critical_speed_rpm = 0.0;
  double speed_rpm = 0.0;
  double contact_time_s = 0.0;  // shortest Hertz contact time at the reference speed
  double reference_speed_m_s = 0.0;
  double dt_s = 0.0;
  long long steps = 0;
  std::size_t wall_triangles = 0;
  double estimated_wall_time_s = 0.0;  // from measured costs per ball- and element-step
  // The FE structure (structure.model = "fe"); zero otherwise.
  std::size_t fe_elements = 0, fe_nodes = 0;
  double fe_mass_kg = 0.0;
  double fe_dt_s = 0.0;  // the structure's step
  int fe_substeps = 0;   // structure steps per run step
  bool coupled = false;  // balls on the FE structure (DEM–FEM coupling)
  bool lockstep = false;
  // The pulp (pulp.enabled); zero otherwise.
  std::size_t pulp_particles = 0, pulp_wall_particles = 0;
  double pulp_mass_kg = 0.0, pulp_volume_m3 = 0.0, pulp_free_volume_m3 = 0.0;
  double pulp_dp_m = 0.0, pulp_dt_s = 0.0, pulp_c0_m_s = 0.0, pulp_h_m = 0.0;
  // The wet mill (pulp with balls): DEM steps per SPH step, and spacings across the smallest ball
  // (below coupling::kMinBallDiameterInSpacings the buoyancy is not resolved to 3 %).
  int pulp_dem_steps = 0;
  double pulp_ball_resolution = 0.0;
};

using Probe = analysis::StructureProbe;

// The charge over slabs along the axis (runs over ranks): where the cuts lie, and how many balls
// each slab owns and holds as ghosts at the start.
struct SlabLoad {
  std::vector<double> cuts_m;
  std::vector<std::size_t> balls, ghosts;
  double halo_m = 0.0;  // ghosts are the other slabs' balls within this of the slab
  // The pulp as filled in (before the charge settles, for the wet mill): particles per slab, and
  // the other slabs' particles within the pulp's halo (twice the SPH list radius).
  std::vector<std::size_t> pulp, pulp_ghosts;
  double pulp_halo_m = 0.0;
  // The FE structure: elements per slab (by reference centroid), nodes per slab, and the other
  // slabs' nodes a rank holds within the structure's halo (their state sent to it every step).
  std::vector<std::size_t> elements, nodes, node_ghosts;
  double structure_halo_m = 0.0;
};

// Where a run stands, after each step, for its progress display (the command line throttles
// and prints it).
struct Progress {
  enum class Stage { settling, running, done };
  Stage stage = Stage::running;
  long long step = 0, first_step = 0, total_steps = 0;  // this stage's steps
  double t_s = 0.0, end_time_s = 0.0;  // simulated time reached, and this stage's end
};

struct RunOptions {
  std::filesystem::path out_dir;
  bool progress = true;
  // Called after every step and at the end, if progress.
  std::function<void(const Progress&)> report;
  const std::atomic<bool>* stop_requested = nullptr;  // set by a signal handler: stop cleanly
};

class Simulation {
 public:
  explicit Simulation(Scenario scenario);
  ~Simulation();

  const BuildInfo& info() const { return info_; }
  const Scenario& scenario() const { return scenario_; }
  bool has_dem() const { return dem_ != nullptr; }
  const dem::DemSystem& dem() const { return *dem_; }
  dem::DemSystem& mutable_dem() { return *dem_; }  // for tests that step the system themselves
  bool has_structure() const { return fe_ != nullptr; }
  const fem::FeSystem& structure() const { return *fe_; }
  bool coupled() const { return contact_ != nullptr; }
  const std::vector<Probe>& probes() const { return probes_; }
  const DriveProfile& drive() const { return drive_; }
  // The initial charge cut into `ranks` slabs of equal length (millsim info; docs/parallel.md).
  SlabLoad slab_load(int ranks) const;
  bool has_pulp() const { return pulp_ != nullptr; }
  const PulpModel& pulp() const { return *pulp_; }

  // Makes the next run() continue from a checkpoint of this scenario instead of starting at t = 0.
  // The output files in the run folder are continued from where the checkpoint left them.
  void resume_from(Checkpoint checkpoint);

  // Runs to scenario().end_time_s, writing every output into options.out_dir. Returns the summary
  // (also written to summary.json). An interrupted run has "completed": false and, unless
  // checkpoint.at_end is false, leaves a checkpoint to resume from.
  nlohmann::json run(const RunOptions& options);

 private:
  Scenario scenario_;
  const Comm* comm_;  // the ranks of the run (parallel::world())
  BuildInfo info_;
  DriveProfile drive_;
  void build_dem();
  void build_structure();
  void build_coupling();
  void build_pulp();
  void build_pulp_info();   // the pulp on every rank whole, and what `info` reports of it
  void spread_structure();  // FE nodes and elements (and the balls' contacts on them) over ranks
  double structure_halo_m() const;  // how far from its slab a rank holds the structure's nodes
  void spread_pulp();               // over ranks: each keeps its slab of the pulp (sph::SphSystem)
  std::unique_ptr<PulpModel> new_pulp() const;  // over the balls and the FE lining, if any
  // The wet mill, before the run: the balls settle alone in the mill at rest for
  // pulp.charge_settle_time_s, and the pulp is filled around the settled bed.
  void settle_charge_for_pulp(const RunOptions& options);

  std::unique_ptr<dem::DemSystem> dem_;
  std::vector<double> initial_z_m_;       // the placed charge's axial positions (slab_load)
  std::vector<double> pulp_initial_z_m_;  // the pulp's, as filled in (slab_load)
  std::unique_ptr<fem::FeSystem> fe_;
  std::unique_ptr<coupling::DemFemContact> contact_;  // balls on the FE structure
  std::vector<dem::PairLaw> fe_laws_;                 // ball-lining, ball-lifter (when coupled)
  int fe_substeps_ = 0;
  std::vector<Probe> probes_;
  std::unique_ptr<PulpModel> pulp_;  // the pulp in the rigid mill
  bool structure_settled_ = false;   // the charge settled on the FE structure before the pulp
  int pulp_dem_steps_ = 0;           // the wet mill: DEM steps per SPH step
  std::optional<Checkpoint> resume_;
  // The summary's keys of what the scenario built (the parts add their results).
  void summarise_build(nlohmann::json& j) const;
};

// Measured cost of one ball-step on one core of the reference machine, used for estimates.
inline constexpr double kEstimatedSecondsPerBallStep =
    3.2e-7;  // dry SALA mill, docs/performance.md
// Measured cost of one pulp particle-step on one core, boundary particles included in the
// particle's share (water-only.toml, docs/performance.md sec. 5).
inline constexpr double kEstimatedSecondsPerPulpParticleStep = 5.0e-6;
// Measured cost of one element-step of the one-point hexahedron (SALA lining, docs/performance.md).
inline constexpr double kEstimatedSecondsPerElementStep = 4.5e-7;
// Measured cost of the DEM-FEM contact per ball-step (dry-elastic.toml, docs/performance.md sec.
// 4).
inline constexpr double kEstimatedSecondsPerCoupledBallStep = 4.5e-7;

}  // namespace millsim::sim
