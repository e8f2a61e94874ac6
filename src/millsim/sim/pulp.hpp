// The pulp in the rigid rotating mill: the drum's surfaces turned to the drive angle each step,
// the SPH fluid filled into them at rest, its pressure probes, and the torque it puts on the mill.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "millsim/geometry/surface.hpp"
#include "millsim/sim/scenario.hpp"
#include "millsim/sph/system.hpp"

namespace millsim::sim {

struct PulpProbe {
  std::string name;
  Vec3 point_m = Vec3::Zero();  // mill frame at t = 0, or lab frame
  bool mill_frame = true;
};

class PulpModel {
 public:
  // Builds the walls from the scenario's drum, fills the pulp to its volume at rest under
  // gravity, and picks the speed of sound and time step for the drive speed omega_rad_s.
  PulpModel(const Scenario& s, double omega_rad_s);

  const sph::SphSystem& system() const { return *sph_; }
  sph::SphSystem& mutable_system() { return *sph_; }
  double dt_s() const { return dt_s_; }
  double expected_speed_m_s() const { return v_expected_m_s_; }
  double free_volume_m3() const { return free_volume_m3_; }

  void initialise(double angle_rad, double omega_rad_s);
  // One SPH step to the time at which the mill stands at angle_rad turning at omega_rad_s.
  void step(double dt_s, double angle_rad, double omega_rad_s);
  // Torque about the mill axis the drive supplies against the pulp, last evaluation.
  double drive_torque_Nm() const;

  const std::vector<PulpProbe>& probes() const { return probes_; }
  std::vector<double> probe_pressures_Pa(double angle_rad) const;
  // Pulp particles more than dp/2 outside the drum's cylinder (radius, z range): through a wall.
  std::size_t leaked() const;
  // How far the deepest pulp particle is behind the drum's cylinder or end walls, m (≤ 0: none).
  double deepest_behind_wall_m() const;
  // The walls as one triangle set in the lab frame, with the surface index per node (VTK).
  const std::vector<geometry::Surface>& surfaces() const { return surfaces_; }

 private:
  void move_walls(double angle_rad, double omega_rad_s);

  std::vector<geometry::TriangleMesh> body_;   // mill frame
  std::vector<geometry::Surface> surfaces_;    // lab frame, current
  std::unique_ptr<sph::SphSystem> sph_;
  std::vector<PulpProbe> probes_;
  double radius_m_ = 0.0, length_m_ = 0.0;
  double dt_s_ = 0.0, v_expected_m_s_ = 0.0, free_volume_m3_ = 0.0;
};

}  // namespace millsim::sim
