// The pulp on the deforming structure (SPH–FEM), both ways. The structure's contact surface is
// one of the SPH system's walls, treated like every other (the pulp issue's treatment, Adami, Hu
// & Adams 2012): boundary particles hang from its triangles at fixed barycentric weights and
// depth, so they follow the lining and lifters as the FE moves them, and the no-penetration
// correction keeps the fluid in front of the deformed surface.
//
// Motion to the fluid. The SPH system sees a copy of the FE contact surface, moved once per SPH
// step to the FE nodes' positions at the step's end. Its node velocities are the drive's rigid
// rotation at that time plus the mean rate of the deformation over the SPH step (in the mill's
// frame). The wall acceleration the fluid feels is the change of these velocities: the rotation
// exactly, the deformation filtered to the fluid's own step. The lining's elastic vibrations
// (kHz) lie far beyond what an SPH step can represent, and sampling them would alias them into the
// wall pressure.
//
// The pressure the boundary particles extrapolate from the fluid takes the wall's acceleration
// (Adami et al. 2012, eq. 27): here the drive's rigid rotation only, ω̇ e_z × x − ω² x⊥, not the
// deformation's. The deformation's acceleration would put the fluid's inertia directly on the
// surface nodes, whose lumped masses are a small part of the lining's: with the load lagging the
// motion by a step, that added mass made the coupling unstable (an elastic plate under water ran
// away within 0.03 s, docs/theory.md sec. 15). The fluid still feels the deforming wall through
// its motion: the wall's velocity in the continuity equation and no-slip condition, and its
// position.
//
// Load to the structure. After each SPH step the fluid's force F_k on the surface's nodes (the
// boundary particles' pressure and viscous forces spread by their weights, and the step's
// no-penetration corrections) is the structure's load. The fluid's kick-drift-kick gives the
// fluid the impulse −Δt_s F_k at t_k (half at the end of one step, half at the start of the
// next); the structure receives +Δt_s F_k at the same instant, as the load Δt_s F_k / Δt_FE of
// the first FE step of the next SPH step (a central-difference step's load is a kick at its
// start). Fluid and structure then advance as one velocity-Verlet system in their interaction
// (r-RESPA, as the balls in coupling/sph_dem.hpp): momentum is exchanged exactly and at once,
// and the energy error stays bounded. A load held over the SPH step instead (the zero-order hold
// of the balls' contacts on the structure) lags the motion by half a step and creates energy
// ½ ΔF·Δx every step, for a stiff fluid on a compliant wall: the elastic plate under water grew
// a 14 Hz oscillation from 1e-4 to 4e-3 m in 0.5 s with it.
//
// It reads the SPH system and the FE contact surface (DESIGN.md sec. 5); it knows neither the
// balls nor the mill.
#pragma once

#include <functional>
#include <vector>

#include "millsim/core/types.hpp"
#include "millsim/geometry/surface.hpp"
#include "millsim/sph/system.hpp"

namespace millsim::coupling {

// What the coupling carries from one SPH step to the next (checkpoints; the held load is
// gathered again from the restored SPH system).
struct SphFemState {
  std::vector<Vec3> wall_m, wall_velocity_m_s, body_m;
  double omega_rad_s = 0.0;
  double work_on_structure_J = 0.0;
};

class SphFemCoupling {
 public:
  // structure: the FE contact surface at its current state (lab frame), whose node positions
  // are those of the structure at drive angle angle_rad. surface_index: the index the copy will
  // have among the SPH system's surfaces.
  SphFemCoupling(const geometry::Surface& structure, double angle_rad, double omega_rad_s,
                 Index surface_index);

  // The surface the SPH system holds a pointer to (stable address).
  const geometry::Surface& wall() const { return wall_; }
  Index surface_index() const { return surface_index_; }

  // Moves the fluid's copy to the structure's current nodes (drive angle angle_rad, speed
  // omega_rad_s) at the end of an SPH step of dt_s, before that SPH step.
  void move_wall(const geometry::Surface& structure, double angle_rad, double omega_rad_s,
                 double dt_s);
  // Sets the copy to the structure's state without a step (initialisation and restart): node
  // velocities the structure's own.
  void place_wall(const geometry::Surface& structure, double angle_rad);

  // The fluid's load on the surface's nodes from the SPH system's last evaluation, held until
  // the next gather. Over ranks each rank's SPH system holds its own fluid's share of that load;
  // route (when given) sends the shares to the structure nodes' owners
  // (fem::FeSystem::gather_surface_loads), so that the held load, its kicks and their work are
  // each node's owner's, and the sums over the ranks of work_on_structure_J(), total_force_N()
  // and torque_z_Nm() are the whole load's.
  void gather(const sph::SphSystem& sph, const std::function<void(std::vector<Vec3>&)>& route = {});
  const std::vector<Vec3>& held_load_N() const { return held_N_; }
  // The kick: adds (kick_s / dt_fe_s) times the held load to the structure surface's node
  // forces before the first FE step of an SPH step, and remembers the nodes' velocities there
  // for the kick's work. kick_s is the SPH step Δt_s, or Δt_s / 2 at the very start (the fluid's
  // first half kick).
  void apply_kick(geometry::Surface& structure, double kick_s, double dt_fe_s);
  // After that FE step: books the kick's work kick_s F · ½ (v_before + v_after) (what the FE's
  // central difference books for it).
  void book_kick(const geometry::Surface& structure, double kick_s);

  Vec3 total_force_N() const;  // Σ of the held load
  // The work of the kicks on the structure since the start (book_kick).
  double work_on_structure_J() const { return work_on_structure_J_; }

  SphFemState state() const;
  void restore(SphFemState state);  // throws millsim::Error when it does not fit
  // Moment about the axis (z) of the held load at the copy's nodes.
  double torque_z_Nm() const;

 private:
  void check_fits(const geometry::Surface& structure) const;  // throws unless the same nodes
  void rigid_accelerations(double omega_rad_s, double omega_dot_rad_s2);

  geometry::Surface wall_;
  Index surface_index_ = 0;
  std::vector<Vec3> body_m_;  // the nodes in the mill's frame at the last move or placement
  double omega_rad_s_ = 0.0;  // the drive's speed at the last move or placement
  std::vector<Vec3> held_N_;
  std::vector<Vec3> velocity_before_kick_;
  double work_on_structure_J_ = 0.0;
};

}  // namespace millsim::coupling
