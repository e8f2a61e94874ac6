// The three couplings of a mill as parts of a run (sim/part.hpp), each around the module's own
// force exchange (coupling/): balls on the FE structure (DEM-FEM), pulp on the balls (SPH-DEM)
// and pulp on the FE structure (SPH-FEM). Each acts at the exchange points of its two systems.
#pragma once

#include <vector>

#include "millsim/coupling/dem_fem.hpp"
#include "millsim/coupling/sph_dem.hpp"
#include "millsim/coupling/sph_fem.hpp"
#include "millsim/sim/systems/systems.hpp"

namespace millsim::sim {

// The balls' contacts on the FE surface (docs/theory.md sec. 12). They are evaluated once per
// run step, between the halves of the balls' step, from both systems' positions at its end, and
// held constant over the structure's sub-steps of the next run step (zero-order hold): the
// structure's impulse Σ F Δt/n equals the balls' F Δt exactly.
class BallsOnStructure final : public Coupling {
 public:
  BallsOnStructure(BallsSystem& balls, StructureSystem& structure, coupling::DemFemContact& contact,
                   const DriveProfile& drive, double settling_time_s)
      : balls_(balls),
        structure_(structure),
        contact_(contact),
        drive_(drive),
        settling_time_s_(settling_time_s) {}
  const char* name() const override { return "balls_on_structure"; }
  void exchange_initial(const System& system, double t0_s) override;
  void after_restore() override;
  void exchange(const System& system, const StepTime& step, int substep) override;
  void after_step(const System& system, const StepTime& step, int substep) override;
  void after_run_step(double t_s, double dt_s) override;
  void add_to_ledgers(analysis::Ledgers& l) const override;
  void save(io::ArchiveWriter& a) const override;
  void load(io::ArchiveReader& a) override;
  void summarise(nlohmann::json& j) const override;
  const coupling::DemFemContact& contact() const { return contact_; }

 private:
  void evaluate(double t_s);
  BallsSystem& balls_;
  StructureSystem& structure_;
  coupling::DemFemContact& contact_;
  const DriveProfile& drive_;
  double settling_time_s_;
  std::vector<Vec3> held_N_;  // the loads on the surface nodes, held over the sub-steps
  // The averaging window's torques on the structure: of its driven surface, of the contacts.
  double structure_torque_integral_Nms_ = 0.0, contact_torque_integral_Nms_ = 0.0;
  double window_s_ = 0.0;
};

// The pulp's pressure and viscous forces on the balls (docs/theory.md sec. 14), r-RESPA: the
// balls get half the SPH step's kick before the first of its n run steps, from the evaluation at
// its start, and half after it, from the evaluation at its end; they gain exactly the momentum
// the fluid gives up. The SPH step sees the balls where the n steps left them.
class PulpOnBalls final : public Coupling {
 public:
  // fluid: the system that steps sph (the pulp, or a verification case's fluid); pulp, where
  // there is one, for the summary's count of particles inside balls.
  PulpOnBalls(BallsSystem& balls, System& fluid, sph::SphSystem& sph,
              coupling::SphDemCoupling& coupling, double sph_dt_s, const Comm& comm,
              const PulpModel* pulp = nullptr);
  const char* name() const override { return "pulp_on_balls"; }
  void exchange_initial(const System& system, double t0_s) override;
  void after_initialise(const System& system) override;
  void after_restore() override;
  void open_period(const System& slower, long long step) override;
  void exchange(const System& system, const StepTime& step, int substep) override;
  void after_step(const System& system, const StepTime& step, int substep) override;
  void add_to_ledgers(analysis::Ledgers& l) const override;
  void save(io::ArchiveWriter& a) const override;
  void load(io::ArchiveReader& a) override;
  void summarise(nlohmann::json& j) const override;

 private:
  const dem::Balls& all_balls();  // every ball (over ranks: gathered to every rank)
  void place_balls();
  void gather_loads();
  void kick(double pair_dt_s, double correction_dt_s);
  BallsSystem& balls_;
  System& fluid_;
  sph::SphSystem& sph_;
  const PulpModel* pulp_;
  coupling::SphDemCoupling& coupling_;
  double sph_dt_s_;
  const Comm* comm_;  // over ranks; null on one
  dem::Balls all_;    // over ranks: every ball, of the last gather
  std::vector<Index> held_id_;
  std::vector<std::uint8_t> held_owned_;
};

// The pulp on the deforming FE lining (docs/theory.md sec. 15): the pulp's copy of the surface
// follows the structure at each SPH step, and the pulp's load reaches the structure as one kick
// in the first sub-step after the SPH step's start.
class PulpOnStructure final : public Coupling {
 public:
  PulpOnStructure(PulpSystem& pulp, StructureSystem& structure, coupling::SphFemCoupling& coupling,
                  const DriveProfile& drive, double sph_dt_s, const Comm& comm)
      : pulp_(pulp),
        structure_(structure),
        coupling_(coupling),
        drive_(drive),
        sph_dt_s_(sph_dt_s),
        comm_(comm) {}
  const char* name() const override { return "pulp_on_structure"; }
  void after_initialise(const System& system) override;
  void after_restore() override;
  void open_period(const System& slower, long long step) override;
  void exchange(const System& system, const StepTime& step, int substep) override;
  void after_step(const System& system, const StepTime& step, int substep) override;
  void end_substeps(const System& system) override;
  void add_to_ledgers(analysis::Ledgers& l) const override;
  void save(io::ArchiveWriter& a) const override;
  void load(io::ArchiveReader& a) override;
  void summarise(nlohmann::json& j) const override;

 private:
  void gather();
  PulpSystem& pulp_;
  StructureSystem& structure_;
  coupling::SphFemCoupling& coupling_;
  const DriveProfile& drive_;
  double sph_dt_s_;
  const Comm& comm_;
  double kick_s_ = 0.0;  // the pulp's load to give the structure in the next first sub-step
};

}  // namespace millsim::sim
