// Balls against a deforming FE surface: sphere-triangle contact (closest point on face, edge or
// vertex, each physical contact once), the DEM contact laws with the pair's effective modulus,
// friction history that survives a ball sliding from one triangle to the next, the force spread
// to the triangle's nodes by barycentric weights and the wall velocity interpolated from them.
// Action equals minus reaction, for forces and moments. It reads the balls and the Surface only
// (docs/architecture.md sec. 1): it knows neither the DEM system nor the FE system.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "millsim/core/comm.hpp"
#include "millsim/core/types.hpp"
#include "millsim/dem/balls.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/dem/wear.hpp"
#include "millsim/geometry/surface.hpp"
#include "millsim/spatial/triangle_grid.hpp"

namespace millsim::coupling {

struct DemFemSettings {
  // As dem::DemSettings: contacts whose normals differ by less than this are one (faceted wall).
  double merge_angle_deg = 10.0;
  double max_overlap_fraction = 0.1;  // overlap / radius beyond which the run stops
  double stability_fraction = 0.9;    // of the velocity Verlet limit of the stiffest contact
  dem::WearSettings wear;             // the surface's wear by the balls (none: not computed)
};

// One ball-surface contact as carried from one evaluation to the next.
struct DemFemSlot {
  dem::WallSlot wall;  // history, work, contact point (point_body: the surface's own frame)
  std::array<Index, 3> nodes{-1, -1, -1};  // surface nodes of the triangle
  std::array<double, 3> weights{};         // barycentric weights of the contact point
  Vec3 force_N = Vec3::Zero();             // on the ball
  Vec3 rolling_torque_Nm = Vec3::Zero();   // on the ball
  Vec3 wall_velocity_m_s = Vec3::Zero();   // of the surface at the contact point
};

struct DemFemEnergy {
  double elastic_J = 0.0;  // in the contact springs, last evaluation
  double dissipated_normal_J = 0.0, dissipated_tangential_J = 0.0, dissipated_rolling_J = 0.0;
  double work_on_balls_J = 0.0;  // done by the moving surface on the balls, ∫ F·v_wall dt
};

// Complete state for checkpoints (the search grid is rebuilt from the surface).
struct DemFemState {
  std::vector<DemFemSlot> slots;  // ball-major, kMaxContacts per ball
  std::vector<std::uint8_t> count;
  std::vector<double> elastic, dissipated_normal, dissipated_tangential, dissipated_rolling;
  double work_on_balls_J = 0.0;  // over ranks: this rank's share
  // Over ranks: the global numbers of the balls the arrays above are for (the DEM's, ascending),
  // and which of them this rank owns. One rank: empty.
  std::vector<Index> gid;
  std::vector<std::uint8_t> owned;
};

class DemFemContact {
 public:
  static constexpr int kMaxContacts = 8;

  // surface: the FE contact surface in its reference configuration (the structure's body frame
  // at drive angle 0); balls: how many there are and the largest radius. laws: the contact law of
  // each material of the surface, triangle_law: which one each triangle uses (empty: laws[0]).
  DemFemContact(std::vector<dem::PairLaw> laws, std::vector<std::uint8_t> triangle_law,
                const geometry::Surface& surface, std::size_t balls, double max_radius_m,
                DemFemSettings settings = {});
  DemFemContact(const dem::PairLaw& law, const geometry::Surface& surface, std::size_t balls,
                double max_radius_m, DemFemSettings settings = {})
      : DemFemContact(std::vector<dem::PairLaw>{law}, {}, surface, balls, max_radius_m, settings) {}

  // Over the ranks of a distributed DemSystem (docs/parallel.md): each rank evaluates the
  // contacts of the balls it owns (its ghosts get no force: their owners integrate them), books
  // their reactions on the surface nodes as its share (the FE system sends them to the nodes'
  // owners, fem::FeSystem::gather_surface_loads), and the contacts' history and energy ledgers
  // travel with a ball that changes rank. Results (contacts, drive torque, force on the
  // surface, largest overlap, energy()) are then over all ranks: evaluate(), reapply_loads()
  // and energy() are collective. `comm` must outlive the contact.
  void distribute(const Comm& comm);
  // Contact forces of the DEM system's balls: evaluate(dem.balls(), ...) after following the
  // DEM's distribution (the balls it holds, after a neighbour-list rebuild moved some between
  // ranks). One rank: the same as the other form.
  void evaluate(const dem::DemSystem& dem, geometry::Surface& surface, double frame_angle_rad,
                double frame_omega_rad_s, double dt_s, std::vector<Vec3>& ball_force_N,
                std::vector<Vec3>& ball_torque_Nm);

  // Contact forces between the balls and the surface at their current states. The surface's own
  // frame is turned by frame_angle_rad about +z at frame_omega_rad_s (the drive), which keeps
  // the triangle search grid fixed to it; its nodes may move freely about that frame. Writes the
  // force and torque on each ball into ball_force_N / ball_torque_Nm (overwritten) and adds the
  // reactions to surface.forces_N. Throws InstabilityError on an overlap beyond the limit or a
  // contact too stiff for dt.
  void evaluate(const dem::Balls& balls, geometry::Surface& surface, double frame_angle_rad,
                double frame_omega_rad_s, double dt_s, std::vector<Vec3>& ball_force_N,
                std::vector<Vec3>& ball_torque_Nm);
  // Adds the last evaluation's reactions to surface.forces_N again (after a restore, where the
  // contact state holds each contact's force) and redoes its reductions.
  void reapply_loads(geometry::Surface& surface);
  // Books the contacts' dissipation and the surface's work with the balls' end-of-step
  // velocities (dem::contact_dissipation), after the DEM step is complete.
  void book_step(const dem::Balls& balls, double dt_s);

  // Results of the last evaluation.
  std::size_t contacts() const { return contacts_; }
  // Moment about the axis of the forces (and rolling moments) the surface puts on the balls:
  // what the structure's drive supplies to the charge through this surface.
  double drive_torque_Nm() const { return drive_torque_Nm_; }
  Vec3 force_on_surface_N() const { return force_on_surface_N_; }
  double max_overlap_fraction() const { return max_overlap_fraction_; }
  // Normal impact energies of the contacts that began in the last evaluation.
  const std::vector<double>& impacts_J() const { return impacts_J_; }
  // With a wear law: the volume each contact wore off the surface in the last evaluation, in
  // ball order (surface 0, the triangle of the contact, the point in the surface's frame).
  const std::vector<dem::WallWear>& wear() const { return wear_; }
  DemFemEnergy energy() const;

  DemFemState state() const;
  void restore(DemFemState state);  // throws millsim::Error when it does not fit

 private:
  void rebuild_grid(const std::vector<Vec3>& body_nodes);
  // Over ranks: the per-ball state rearranged to the balls the DEM holds now, with the states
  // of balls that changed owner sent from the old owner to the new (collective).
  void follow(const dem::DemSystem& dem);
  void resize_per_ball(std::size_t n);
  void ball_contacts(std::size_t b, const dem::Balls& balls, const geometry::Surface& surface,
                     const Mat3& rot, const Vec3& omega_frame, double dt_s);

  std::vector<dem::PairLaw> laws_;
  std::vector<dem::StabilityWeights> weights_;
  std::vector<std::uint8_t> triangle_law_;
  DemFemSettings settings_;
  std::vector<geometry::Triangle> triangles_;
  std::vector<Vec3> triangle_normal_;  // unit normals of the current body-frame triangles
  double max_radius_m_ = 0.0;
  double merge_cos_ = 1.0;    // cos of settings_.merge_angle_deg
  double allowance_m_ = 0.0;  // how far nodes may move from the grid's positions before a rebuild
  spatial::TriangleGrid grid_;
  geometry::TriangleMesh grid_mesh_;  // the body-frame surface the grid was built from
  std::vector<Vec3> body_nodes_;      // current node positions in the surface's frame

  std::vector<std::array<DemFemSlot, kMaxContacts>> slots_[2];
  std::vector<std::uint8_t> count_[2];
  int buffer_ = 0;
  std::vector<double> elastic_, overlap_ratio_, omega2_;
  std::vector<double> work_scratch_;  // per ball: the surface's work in the step being booked
  std::vector<double> dissipated_normal_, dissipated_tangential_, dissipated_rolling_;
  double work_on_balls_J_ = 0.0;
  double frame_omega_rad_s_ = 0.0;
  std::size_t contacts_ = 0;
  double drive_torque_Nm_ = 0.0;
  Vec3 force_on_surface_N_ = Vec3::Zero();
  double max_overlap_fraction_ = 0.0;
  std::vector<double> impacts_J_;
  std::vector<dem::WallWear> wear_;

  // Distribution over ranks (none: comm_ is null and every ball is evaluated).
  const Comm* comm_ = nullptr;
  std::vector<Index> gid_;            // global numbers of the balls the per-ball arrays hold
  std::vector<std::uint8_t> owned_;   // 1: owned here (evaluated), 0: a ghost
  long long followed_rebuilds_ = -1;  // the DEM's rebuild count when its balls were last followed
  bool following_ = false;            // the per-ball arrays are for gid_ (false: as constructed)
};

// Nodal forces f_i on a triangle's nodes (positions p_i) with zero resultant whose moment is M:
// the least-norm solution of Σ f_i = 0, Σ p_i × f_i = M. Carries a contact's rolling moment to
// the structure, so that angular momentum is exchanged exactly.
std::array<Vec3, 3> couple_to_nodes(const std::array<Vec3, 3>& p, const Vec3& moment_Nm);

}  // namespace millsim::coupling
