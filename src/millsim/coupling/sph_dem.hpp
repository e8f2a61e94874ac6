// Pulp and balls (SPH–DEM), both ways. Each ball is a moving wall of the SPH fluid, built like
// the mill's walls (sph/wall_boundary.cpp, after Adami, Hu & Adams 2012): a triangulated sphere
// (geometry::icosphere) carries boundary particles that fill the ball to the kernel's depth on
// concentric shells, and the SPH system extrapolates their pressure and no-slip velocity from the
// fluid each step and keeps fluid particles out of the sphere (no-penetration correction). The
// fluid's pressure and viscous forces on those particles, summed, are the force on the ball and,
// with their arms from the centre, the torque on it.
//
// Time integration (docs/theory.md sec. 14): one SPH step Δt_s holds n DEM steps. The fluid load
// acts on the balls as two half kicks, ½ Δt_s F(t) before the DEM steps and ½ Δt_s F(t + Δt_s)
// after the SPH step (r-RESPA, Tuckerman, Berne & Martyna 1992), the same kick-drift-kick the
// fluid's own integrator applies to the reaction: the momentum the balls gain is the momentum
// the fluid loses, to round-off. The impulse of the no-penetration corrections of a step comes
// with the second kick.
//
// A ball does not rotate its surface: a sphere is the same surface at any orientation, so its
// nodes keep their offsets from the centre and take the velocity v + ω × r of the ball's surface.
//
// It reads the balls and the SPH system (docs/architecture.md sec. 1); it knows neither the DEM system nor
// the mill.
#pragma once

#include <vector>

#include "millsim/core/comm.hpp"
#include "millsim/core/types.hpp"
#include "millsim/dem/balls.hpp"
#include "millsim/geometry/surface.hpp"
#include "millsim/sph/particles.hpp"
#include "millsim/sph/system.hpp"

namespace millsim::coupling {

// How deep a fluid particle may go into a ball before the no-penetration correction puts it back
// (fraction of dp): within half a spacing of the sphere, where the fluid meets Adami's wall, less
// the chord error of the triangulated sphere (0.015 R at 320 faces).
inline constexpr double kBallPenetrationLimit = 0.4;

// The resolution the coupling needs: the buoyancy of a ball within 3 % of ρ g V, and the depth
// it floats at to the same 3 %, need a ball diameter of at least this many SPH spacings
// (docs/theory.md sec. 14 gives the resolution study; at 6, cases/verification/sph-dem-*.toml
// pass).
inline constexpr double kMinBallDiameterInSpacings = 6.0;

struct SphDemSettings {
  double dp_m = 0.0;            // SPH particle spacing
  double wall_depth_m = 0.0;    // boundary particles fill each ball to this depth (kernel support)
  int sphere_subdivisions = 2;  // of the icosahedron: 320 triangles per ball
  double period_z_m = 0.0;      // > 0: a periodic slice along z; a ball also fills its images
};

// The fluid's load on one ball (force, and torque about its centre).
struct BallLoad {
  Vec3 force_N = Vec3::Zero();
  Vec3 torque_Nm = Vec3::Zero();
};

class SphDemCoupling {
 public:
  // balls: the charge (positions, radii); first_surface: the index the first ball's surface will
  // have among the SPH system's surfaces (the mill's walls come first).
  SphDemCoupling(const dem::Balls& balls, SphDemSettings settings, Index first_surface);

  // One surface per ball, lab frame: the SPH system holds pointers to them (stable addresses).
  std::vector<geometry::Surface>& surfaces() { return surfaces_; }
  const std::vector<geometry::Surface>& surfaces() const { return surfaces_; }
  // The balls' boundary particles, their surface indices counted from first_surface: appended to
  // the mill's walls when the SPH system is built.
  const sph::WallParticles& wall_particles() const { return walls_; }
  Index first_surface() const { return first_surface_; }

  // The points that lie outside every ball (|x − c| ≥ R): where the fluid may be generated.
  std::vector<Vec3> outside_balls(const std::vector<Vec3>& points_m, const dem::Balls& balls) const;

  // Sets the no-penetration limit of the balls' surfaces in the SPH system built over them
  // (kBallPenetrationLimit, unless the system's corrections are off: negative limit), and places
  // the balls' surfaces and spheres where the balls are.
  void configure(sph::SphSystem& sph, const dem::Balls& balls);

  // How many of the points lie deeper than `margin_m` inside a ball (|x − c| < R − margin).
  std::size_t fluid_inside(const std::vector<Vec3>& points_m, const dem::Balls& balls,
                           double margin_m) const;

  // The ball surfaces at the balls' current positions and velocities, and the spheres the SPH
  // system's no-penetration condition measures against (before each SPH step).
  void move_surfaces(const dem::Balls& balls, sph::SphSystem& sph);
  // The fluid's load on each ball from the SPH system's last evaluation: pressure and viscosity
  // on the boundary particles, and the impulse of the last step's no-penetration corrections
  // (as a force over that step), with the balls at the positions of that evaluation.
  void gather(const sph::SphSystem& sph, const dem::Balls& balls);
  // Changes each ball's velocity and spin by the impulse of the pair load over pair_dt_s (½ Δt_s
  // for each half kick) and of the corrections over correction_dt_s (Δt_s with the second kick,
  // 0 with the first). The kinetic energy this gives the balls is booked as the fluid's work.
  void kick(dem::Balls& balls, double pair_dt_s, double correction_dt_s);

  // Over ranks (the balls and the fluid spread in slabs, docs/parallel.md): every rank holds every
  // ball's surface, placed from all balls (DemSystem::gather_balls(-1)) and gathered against
  // them; its SPH system books on them the load of the fluid it owns, and sum_loads adds the
  // ranks' shares (collective). kick_held then kicks the balls a rank holds, `global_id[k]`
  // being the number of its ball k and `owned[k]` whether it is its own: the work is that of the
  // owned balls, summed over the ranks (collective).
  void sum_loads(const Comm& comm);
  void kick_held(dem::Balls& held, const std::vector<Index>& global_id,
                 const std::vector<std::uint8_t>& owned, const Comm& comm, double pair_dt_s,
                 double correction_dt_s);

  const std::vector<BallLoad>& pair_loads() const { return pair_; }
  const std::vector<BallLoad>& correction_loads() const { return correction_; }
  double work_on_balls_J() const { return work_on_balls_J_; }
  void set_work_on_balls_J(double w) { work_on_balls_J_ = w; }  // checkpoints
  Vec3 total_force_N() const;  // Σ over the balls of the pair load and the corrections

 private:
  SphDemSettings settings_;
  Index first_surface_ = 0;
  geometry::TriangleMesh unit_;  // the sphere of radius 1
  std::vector<geometry::Surface> surfaces_;
  sph::WallParticles walls_;
  std::vector<BallLoad> pair_, correction_;
  double kick_ball(dem::Balls& balls, std::size_t k, std::size_t b, double pair_dt_s,
                   double correction_dt_s) const;

  double max_radius_m_ = 0.0;
  double work_on_balls_J_ = 0.0;
  std::vector<double> reduce_buffer_;  // sum_loads, kept between steps
};

}  // namespace millsim::coupling
