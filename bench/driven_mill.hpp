// A mutable copy of a Simulation's DEM system stepped along the scenario's drive profile, exactly
// as Simulation::run steps it but without its outputs: what the throughput benchmark and the
// LIGGGHTS comparison use to reach a settled, steadily rotating charge and to time steps from it.
#pragma once

#include <cmath>
#include <vector>

#include "millsim/dem/system.hpp"
#include "millsim/sim/drive.hpp"
#include "millsim/sim/simulation.hpp"

namespace millsim::bench {

class DrivenMill {
 public:
  // Starts from the initial state (t = 0, mill at rest), like Simulation::run.
  explicit DrivenMill(const sim::Simulation& simulation)
      : dem_(simulation.dem()), drive_(simulation.drive()) {
    dem_.set_wall_motion(0.0, 0.0);
    dem_.initialise();
  }

  // Restarts from a saved ball state at the end of step `step` (positions, velocities and spins,
  // in ball order, of the same charge), with no contact history: like a code restarted from a
  // particle file. The DEM system is taken fresh from the Simulation, so nothing of t = 0 carries.
  DrivenMill(const sim::Simulation& simulation, long long step, const std::vector<Vec3>& position_m,
             const std::vector<Vec3>& velocity_m_s, const std::vector<Vec3>& omega_rad_s)
      : dem_(simulation.dem()), drive_(simulation.drive()), step_(step) {
    dem::Balls& balls = dem_.mutable_balls();
    balls.position_m = position_m;
    balls.velocity_m_s = velocity_m_s;
    balls.omega_rad_s = omega_rad_s;
    dem_.set_wall_motion(angle_rad(), drive_.omega_at(time_s()));
    dem_.initialise();
  }

  // Advances by `steps` time steps: step k ends at t = k dt with the drive's angle and speed.
  void advance(long long steps) {
    for (long long k = 0; k < steps; ++k) {
      ++step_;
      const double t = time_s();
      dem_.step(drive_.angle_at(t), drive_.omega_at(t));
    }
  }

  // Advances to the first step that ends at or after t_s.
  void advance_to(double t_s) {
    const long long target = static_cast<long long>(std::ceil(t_s / dem_.dt_s() - 1e-9));
    if (target > step_) advance(target - step_);
  }

  double time_s() const { return static_cast<double>(step_) * dem_.dt_s(); }
  long long step() const { return step_; }
  double angle_rad() const { return drive_.angle_at(time_s()); }
  const dem::DemSystem& dem() const { return dem_; }
  const sim::DriveProfile& drive() const { return drive_; }

 private:
  dem::DemSystem dem_;
  sim::DriveProfile drive_;
  long long step_ = 0;
};

}  // namespace millsim::bench
