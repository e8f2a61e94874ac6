#include <cmath>
#include <cstdio>

#include "millsim/sim/systems/systems.hpp"
#include "millsim/sph/state_fields.hpp"

namespace millsim::sim {

namespace {
// Simulated time between checks that the pulp is inside the mill (PulpModel::check_contained).
constexpr double kContainmentInterval_s = 0.01;
}  // namespace

void PulpSystem::begin_initialise(double t0_s) {
  pulp_.move_walls(drive_.angle_at(t0_s), drive_.omega_at(t0_s));
}

void PulpSystem::end_initialise(double /*t0_s*/) {
  pulp_.mutable_system().initialise();
}

// The mill's rigid walls where the drive has them at the step's end.
void PulpSystem::begin_step(const StepTime& step) {
  pulp_.move_walls(drive_.angle_at(step.end_s), drive_.omega_at(step.end_s));
}

void PulpSystem::end_step(const StepTime& step) {
  pulp_.mutable_system().step(step.dt_s);
}

void PulpSystem::after_run_step(double t_s, double dt_s) {
  // Pulp leaving the mill stops the run, checked each time t passes a multiple of 10 ms.
  if (std::floor(t_s / kContainmentInterval_s) != std::floor((t_s - dt_s) / kContainmentInterval_s))
    pulp_.check_contained(t_s, max_leaked_fraction_);
  if (t_s > settling_time_s_) {
    torque_integral_Nms_ += pulp_.mill_torque_Nm() * dt_s;
    torque_window_s_ += dt_s;
  }
}

void PulpSystem::save(io::ArchiveWriter& a) const {
  a.field("sph", pulp_.system().state());
  a.field("torque_integral_Nms", torque_integral_Nms_);
  a.field("torque_window_s", torque_window_s_);
}

void PulpSystem::load(io::ArchiveReader& a) {
  sph::SphState s;
  a.field("sph", s);
  pulp_.mutable_system().restore(std::move(s));
  a.field("torque_integral_Nms", torque_integral_Nms_);
  a.field("torque_window_s", torque_window_s_);
}

void PulpSystem::summarise(nlohmann::json& j) const {
  const sph::SphSystem& sys = pulp_.system();
  const bool spread = comm_.size() > 1;
  j["pulp_mass_kg"] = sys.total_mass_kg();
  const std::size_t leaked = pulp_.leaked();
  const double behind = std::max(pulp_.deepest_behind_wall_m(), 0.0);
  j["pulp_leaked"] = leaked;
  j["pulp_behind_wall_max_m"] = behind;
  j["pulp_wall_corrections"] = spread ? comm_.sum(sys.wall_corrections()) : sys.wall_corrections();
  j["pulp_neighbour_rebuilds"] = sys.neighbour_rebuilds();
  j["pulp_density_holds"] = spread ? comm_.sum(sys.density_holds()) : sys.density_holds();
  if (spread) {
    std::vector<long long> owned(static_cast<std::size_t>(comm_.size()), 0);
    owned[static_cast<std::size_t>(comm_.rank())] = static_cast<long long>(sys.owned_count());
    comm_.sum(owned);
    j["rank_pulp_particles"] = owned;  // pulp particles each rank owned at the end
  }
  j["pulp_steps"] = sys.steps();
  const double dp = sys.settings().dp_m;
  if (leaked > 0 && comm_.rank() == 0)
    std::fprintf(stderr,
                 "millsim: warning: %zu of %zu pulp particles ended behind the mill's walls "
                 "(pulp_leaked), the deepest %.2g m = %.2g dp; the wall treatment does not "
                 "hold them at this resolution (pulp.dp_m = %g m; see docs/theory.md sec. 13)\n",
                 leaked, particles_, behind, behind / dp, dp);
  j["pulp_max_speed_m_s"] = sys.max_speed_m_s();
  // The pulp's own torque on the mill over the averaging window (its share of torque_mean_Nm;
  // with balls, what the pulp does to the charge reaches the mill through the balls' contacts).
  j["torque_pulp_share_Nm"] = torque_window_s_ > 0.0
                                  ? nlohmann::json(torque_integral_Nms_ / torque_window_s_)
                                  : nlohmann::json(nullptr);
}

void FluidSystem::save(io::ArchiveWriter& a) const {
  a.field("sph", sph_.state());
}

void FluidSystem::load(io::ArchiveReader& a) {
  sph::SphState s;
  a.field("sph", s);
  sph_.restore(std::move(s));
}

}  // namespace millsim::sim
