// The pulp on the deforming structure (SPH–FEM), both ways (docs/theory.md sec. 15). The
// structure's contact surface is one of the SPH system's walls, treated like every other
// (sph/wall_boundary.cpp, after Adami, Hu & Adams 2012): boundary particles hang from its
// triangles at fixed barycentric weights and depth, so they follow the lining as the FE moves it.
//
// Motion to the fluid: a copy of the FE surface, moved once per SPH step to the FE nodes'
// positions at the step's end, its velocities the drive's rotation plus the mean deformation rate
// over the step (the lining's kHz vibrations, sampled, would alias into the wall pressure). The
// wall acceleration of the boundary pressure (Adami et al. 2012, eq. 27) is the drive's rigid
// part only, ω̇ e_z × x − ω² x⊥: the deformation's would load the fluid's inertia onto the surface
// nodes' small lumped masses, which makes the coupling unstable.
//
// Load to the structure: the fluid's force F_k on the surface's nodes after each SPH step is the
// kick +Δt_s F_k of the first FE step of the next SPH step, the reverse of the fluid's own
// kick-drift-kick impulse (r-RESPA, as for the balls in coupling/sph_dem.hpp): momentum is
// exchanged exactly and the energy error stays bounded, where a load held over the step would
// lag the motion and feed energy into a stiff fluid on a compliant wall.
//
// It reads the SPH system and the FE contact surface (docs/architecture.md sec. 1); it knows neither the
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
