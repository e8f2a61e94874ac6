#include "millsim/sim/simulation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/core/wall_clock.hpp"
#include "millsim/sim/couplings/couplings.hpp"
#include "millsim/sim/scheduler.hpp"

namespace millsim::sim {

std::unique_ptr<PulpModel> Simulation::new_pulp() const {
  // Over the FE structure the pulp is built on its reference configuration, so that a resumed
  // run builds the same boundary particles as the run it continues.
  std::optional<geometry::Surface> lining;
  if (fe_) lining = fe_->reference_contact_surface();
  // Over ranks every rank builds the whole pulp around all balls (the same on each), then keeps
  // its slab of it (spread_pulp).
  const dem::Balls all = dem_ && dem_->distributed() ? dem_->gather_balls(-1) : dem::Balls{};
  const dem::Balls* balls = dem_ ? (dem_->distributed() ? &all : &dem_->balls()) : nullptr;
  return std::make_unique<PulpModel>(scenario_, drive_.omega_rad_s, balls,
                                     lining ? &*lining : nullptr);
}

void Simulation::spread_pulp() {
  if (comm_->size() > 1)
    pulp_->mutable_system().distribute(
        *comm_,
        Slabs::uniform(0.0, scenario_.drum.length_m, comm_->size(), scenario_.drum.periodic),
        /*axis=*/2);
}

void Simulation::build_pulp_info() {
  const Scenario& s = scenario_;
  pulp_ = new_pulp();
  const sph::SphSystem& sys = pulp_->system();
  info_.pulp_particles = sys.fluid().size();
  info_.pulp_wall_particles = sys.walls().size();
  pulp_initial_z_m_.clear();
  for (const Vec3& p : sys.fluid().position_m) pulp_initial_z_m_.push_back(p.z());
  info_.pulp_mass_kg = sys.total_mass_kg();
  info_.pulp_volume_m3 =
      static_cast<double>(info_.pulp_particles) * sys.settings().particle_volume();
  info_.pulp_free_volume_m3 = pulp_->free_volume_m3();
  info_.pulp_dp_m = sys.settings().dp_m;
  info_.pulp_c0_m_s = sys.settings().eos.c0_m_s;
  info_.pulp_h_m = sys.settings().h_m();
  info_.pulp_dt_s = pulp_->dt_s();
  info_.pulp_ball_resolution = pulp_->ball_resolution();
  if (dem_) {
    // The wet mill: n DEM steps per SPH step, the SPH step the largest multiple of the DEM's
    // within its own stable step; the run steps at the DEM's step.
    const double dt = dem_->dt_s();
    pulp_dem_steps_ = run_steps_per_step(pulp_->dt_s(), dt);
    info_.pulp_dem_steps = pulp_dem_steps_;
    info_.pulp_dt_s = pulp_dem_steps_ * dt;
    const int threads = s.threads > 0 ? s.threads : thread_count();
    info_.estimated_wall_time_s += static_cast<double>(info_.steps) / pulp_dem_steps_ *
                                   static_cast<double>(info_.pulp_particles) *
                                   kEstimatedSecondsPerPulpParticleStep / std::max(1, threads);
    return;
  }
  // The pulp alone (no balls, rigid mill): its step is the run's.
  info_.dt_s = pulp_->dt_s();
  info_.steps = static_cast<long long>(std::ceil(s.end_time_s / info_.dt_s - 1e-9));
  if (info_.steps > s.max_steps)
    throw InputError("run.end_time_s", fmt::format("{}", s.end_time_s),
                     fmt::format("a run of at most run.max_steps = {} steps: it needs {} pulp "
                                 "steps of {:.3g} s",
                                 s.max_steps, info_.steps, info_.dt_s));
  info_.estimated_wall_time_s = static_cast<double>(info_.steps) *
                                static_cast<double>(info_.pulp_particles) *
                                kEstimatedSecondsPerPulpParticleStep / std::max(1, thread_count());
}

void Simulation::build_pulp() {
  build_pulp_info();
  spread_pulp();
}

void Simulation::settle_charge_for_pulp(const RunOptions& options) {
  const Scenario& s = scenario_;
  dem::DemSystem& dem = *dem_;
  const long long steps = std::llround(s.pulp.charge_settle_time_s / dem.dt_s());
  if (steps > 0) {
    // The balls settle in the mill at rest, on the FE lining if there is one.
    const DriveProfile at_rest{0.0, 0.0, 0.0};
    const double never = std::numeric_limits<double>::infinity();
    BallsSystem balls(dem, at_rest, *comm_);
    std::optional<StructureSystem> structure;
    std::optional<BallsOnStructure> on_structure;
    std::vector<System*> systems = {&balls};
    std::vector<Coupling*> couplings;
    if (fe_) {
      structure.emplace(*fe_, at_rest, *comm_, never, /*at_rest=*/false);
      on_structure.emplace(balls, *structure, *contact_, at_rest, never);
      systems.push_back(&*structure);
      couplings.push_back(&*on_structure);
    }
    Scheduler scheduler(systems);
    scheduler.couple(couplings);
    scheduler.initialise(0.0);
    for (long long k = 1; k <= steps; ++k) {
      if (options.stop_requested && options.stop_requested->load()) break;
      scheduler.step(k, {});
      if (options.progress && options.report)
        options.report({Progress::Stage::settling, k, 0, steps, static_cast<double>(k) * dem.dt_s(),
                        s.pulp.charge_settle_time_s});
    }
    // The settled charge is the run's initial state: its step count starts at 0.
    dem::DemState st = dem.state();
    st.steps = 0;
    dem.restore(std::move(st));
    if (fe_) {
      fem::FeState fs = fe_->state();
      fs.steps = 0;
      fs.time_s = 0.0;
      fe_->restore(std::move(fs));
      structure_settled_ = true;
    }
  }
  pulp_ = new_pulp();
  // The pulp's copy of the lining where the charge left it.
  if (fe_) pulp_->structure_coupling()->place_wall(fe_->contact_surface(), 0.0);
  if (pulp_->system().fluid().size() != info_.pulp_particles ||
      pulp_->system().walls().size() != info_.pulp_wall_particles)
    throw Error(
        fmt::format("the pulp around the settled charge has {} particles and {} boundary "
                    "particles, not the {} and {} of the set-up",
                    pulp_->system().fluid().size(), pulp_->system().walls().size(),
                    info_.pulp_particles, info_.pulp_wall_particles));
  spread_pulp();
}

}  // namespace millsim::sim
