// What hangs on the step loop (sim/part.hpp Observer): the torque meter, the energy balance, the
// probes and their spectra, the charge shape, the collision spectrum and the VTK series, each
// with its files in the run folder, its state in checkpoints and its results in summary.json.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "millsim/analysis/bed_packing.hpp"
#include "millsim/analysis/charge_shape.hpp"
#include "millsim/analysis/energy_balance.hpp"
#include "millsim/analysis/impact_histogram.hpp"
#include "millsim/analysis/liner_wear.hpp"
#include "millsim/analysis/structure_probes.hpp"
#include "millsim/analysis/torque_meter.hpp"
#include "millsim/core/comm.hpp"
#include "millsim/io/run_folder.hpp"
#include "millsim/io/vtk.hpp"
#include "millsim/sim/couplings/couplings.hpp"
#include "millsim/sim/scenario.hpp"
#include "millsim/sim/scheduler.hpp"
#include "millsim/sim/systems/systems.hpp"

namespace millsim::sim {

class WearRecord;

// What every observer may read: the run's parts (null where the run has none) and its folder.
struct RunParts {
  const Scenario& scenario;
  const DriveProfile& drive;
  const Comm& comm;
  const io::RunFolder& folder;
  const Scheduler& scheduler;
  BallsSystem* balls = nullptr;
  StructureSystem* structure = nullptr;
  PulpSystem* pulp = nullptr;
  BallsOnStructure* balls_on_structure = nullptr;
  const WearRecord* wear = nullptr;  // with a wear law
  std::vector<Part*> all;            // systems first, then couplings: the ledgers' order
};

// The drive torque at every run step: torque_full.csv, the 100 Hz samples of torque.csv, and the
// time and angle averages (analysis/torque_meter.hpp).
class TorqueRecord final : public Observer {
 public:
  explicit TorqueRecord(const RunParts& parts) : p_(parts), meter_(parts.scenario.torque) {}
  const char* name() const override { return "torque"; }
  void open() override;
  void start() override { meter_.start(0.0, 0.0); }
  void observe(double t_s, double angle_rad, bool outer_stepped) override;
  void finish(double t_s) override;
  void save(io::ArchiveWriter& a) const override;
  void load(io::ArchiveReader& a) override;
  void summarise(nlohmann::json& j) const override;

 private:
  const RunParts& p_;
  analysis::TorqueMeter meter_;
  std::uint64_t written_samples_ = 0;  // torque samples already in torque.csv
  io::FileMark samples_mark_, full_mark_;
  std::unique_ptr<io::CsvWriter> samples_csv_, full_csv_;
};

// The settled bed before the mill starts (analysis/bed_packing.hpp): its measured porosity and
// filling, once, at drive.start_time_s; nothing when the mill starts at once.
class BedRecord final : public Observer {
 public:
  explicit BedRecord(const RunParts& parts) : p_(parts) {}
  const char* name() const override { return "bed"; }
  void observe(double t_s, double angle_rad, bool outer_stepped) override;
  void save(io::ArchiveWriter& a) const override;
  void load(io::ArchiveReader& a) override;
  void summarise(nlohmann::json& j) const override;

 private:
  template <class Archive, class Self>
  static void fields(Archive& a, Self& self);
  const RunParts& p_;
  bool measured_ = false;
  analysis::BedPacking bed_;
  double measured_at_s_ = 0.0;
};

// energy.csv and the balance errors (analysis/energy_balance.hpp).
class EnergyRecord final : public Observer {
 public:
  explicit EnergyRecord(const RunParts& parts) : p_(parts) {}
  const char* name() const override { return "energy"; }
  void open() override;
  void start() override;
  void observe(double t_s, double angle_rad, bool outer_stepped) override;
  void finish(double t_s) override;
  void save(io::ArchiveWriter& a) const override;
  void load(io::ArchiveReader& a) override;
  void summarise(nlohmann::json& j) const override;

 private:
  analysis::Ledgers ledgers() const;
  const RunParts& p_;
  analysis::EnergyBalance balance_;
  double next_row_s_ = 0.0;
  io::FileMark mark_;
  std::unique_ptr<io::CsvWriter> csv_;
};

// The collision energy spectrum over the averaging window: ball-ball and ball-liner impacts
// (rigid walls and the FE structure), collisions.csv.
class ImpactRecord final : public Observer {
 public:
  explicit ImpactRecord(const RunParts& parts) : p_(parts), impacts_({"ball_ball", "ball_liner"}) {}
  const char* name() const override { return "impacts"; }
  void observe(double t_s, double angle_rad, bool outer_stepped) override;
  void finish(double t_s) override;
  void save(io::ArchiveWriter& a) const override;
  void load(io::ArchiveReader& a) override;

 private:
  const RunParts& p_;
  analysis::ImpactHistogram impacts_;
};

// Toe and shoulder of the charge from snapshots over the averaging window, and the mean number
// of ball-ball contacts at the snapshots.
class ShapeRecord final : public Observer {
 public:
  explicit ShapeRecord(const RunParts& parts);
  const char* name() const override { return "charge_shape"; }
  void start() override { next_snapshot_s_ = p_.scenario.torque.settling_time_s; }
  void observe(double t_s, double angle_rad, bool outer_stepped) override;
  void save(io::ArchiveWriter& a) const override;
  void load(io::ArchiveReader& a) override;
  void summarise(nlohmann::json& j) const override;

 private:
  const RunParts& p_;
  analysis::ChargeShape shape_;
  double next_snapshot_s_ = 0.0;
  double pair_contacts_sum_ = 0.0;
  long long contact_samples_ = 0;
};

// probes.csv: the pulp's pressure at its probes, and at the structure's probes the von Mises
// stress, equivalent strain, mill-frame acceleration and deflection; spectra.csv of the
// accelerations at the end.
class ProbeRecord final : public Observer {
 public:
  ProbeRecord(const RunParts& parts, const std::vector<analysis::StructureProbe>& probes)
      : p_(parts), probes_(probes) {}
  const char* name() const override { return "probes"; }
  void open() override;
  void start() override { next_row_s_ = 0.0; }
  void after_substep(double t_s) override;
  void observe(double t_s, double angle_rad, bool outer_stepped) override;
  void finish(double t_s) override;
  void save(io::ArchiveWriter& a) const override;
  void load(io::ArchiveReader& a) override;
  void summarise(nlohmann::json& j) const override;

 private:
  void write_structure_row(double t_s);
  void sample_pulp(double t_s, double angle_rad);
  bool write_spectra(double t_s) const;
  const RunParts& p_;
  const std::vector<analysis::StructureProbe>& probes_;
  double next_row_s_ = 0.0;
  std::vector<double> deflection_max_m_;  // per structure probe, in the averaging window
  std::vector<double> pulp_now_Pa_;       // the pulp's probe pressures of its last step
  std::vector<double> pulp_sum_Pa_;       // per pulp probe, over the averaging window
  long long pulp_samples_ = 0;
  double pulp_pressure_max_Pa_ = 0.0;  // largest particle pressure at the probe times
  bool spectra_written_ = false;
  io::FileMark mark_;
  std::unique_ptr<io::CsvWriter> csv_;
};

// The wear of the mill's surfaces by the balls over the averaging window (analysis/liner_wear.hpp):
// wear.csv per surface and lifter, wear_map.csv per triangle, the wear results in summary.json,
// and the depths the VTK frames carry.
class WearRecord final : public Observer {
 public:
  explicit WearRecord(const RunParts& parts);
  const char* name() const override { return "wear"; }
  void observe(double t_s, double angle_rad, bool outer_stepped) override;
  void finish(double t_s) override;
  void save(io::ArchiveWriter& a) const override;
  void load(io::ArchiveReader& a) override;
  void summarise(nlohmann::json& j) const override;
  // The wear over every rank's contacts (collective over ranks).
  analysis::LinerWear summed() const;
  // Surfaces from this index on are not the rigid walls (the FE lining).
  std::size_t rigid_surfaces() const { return rigid_surfaces_; }

 private:
  const RunParts& p_;
  analysis::LinerWear wear_;
  std::size_t rigid_surfaces_ = 0;
};

// The VTK series for ParaView: balls, the mill surfaces turned with the mill (with the pulp's
// load on them), the pulp and the FE structure, one frame each output.vtk_interval_s.
class FrameRecord final : public Observer {
 public:
  explicit FrameRecord(const RunParts& parts) : p_(parts) {}
  const char* name() const override { return "frames"; }
  void open() override;
  void start() override;
  void observe(double t_s, double angle_rad, bool outer_stepped) override;
  void finish(double t_s) override;
  void save(io::ArchiveWriter& a) const override;
  void load(io::ArchiveReader& a) override;

 private:
  void write_frame(double t_s);
  std::string write_balls() const;
  // With a wear law, its depths on the surfaces (wear: summed over the ranks).
  std::string write_rigid_mill(const analysis::LinerWear* wear) const;
  std::string write_wear(double angle_rad, const analysis::LinerWear& wear) const;
  std::pair<std::string, std::string> write_pulp() const;
  std::string write_structure(double angle_rad) const;
  const RunParts& p_;
  int frame_ = 0;
  double next_frame_s_ = 0.0;
  std::vector<io::PvdEntry> entries_;
  std::unique_ptr<io::PvdSeries> series_;
};

}  // namespace millsim::sim
