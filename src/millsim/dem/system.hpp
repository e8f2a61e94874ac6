// The DEM system: balls, their pair contacts (Verlet list with contact history) and their contacts
// with the triangle surfaces of one rigid body rotating about the z axis (the mill), advanced by
// velocity Verlet. Forces are gathered per ball in a fixed order, so results do not depend on the
// number of threads.
// Implemented by topic: system.cpp (construction, energy), neighbour_list.cpp, pair_contacts.cpp,
// wall_forces.cpp, integrator.cpp (the step), diagnostics.cpp, state.cpp (checkpoints),
// spatial_order.cpp (the storage order of the balls) and distribute.cpp (ranks).
#pragma once

#include <cmath>

#include <array>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "millsim/core/comm.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/core/slabs.hpp"
#include "millsim/dem/balls.hpp"
#include "millsim/dem/block_totals.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/settings.hpp"
#include "millsim/dem/state.hpp"
#include "millsim/geometry/surface.hpp"
#include "millsim/spatial/cell_grid.hpp"
#include "millsim/spatial/triangle_grid.hpp"

namespace millsim::dem {

struct EnergyBudget {
  double kinetic_J = 0.0;
  double potential_J = 0.0;   // −Σ m g·x
  double elastic_J = 0.0;     // stored in contact springs
  double drive_work_J = 0.0;  // work done by the moving walls on the balls since the start
  double dissipated_normal_J = 0.0;
  double dissipated_tangential_J = 0.0;
  double dissipated_rolling_J = 0.0;
};

class DemSystem {
 public:
  static constexpr int kMaxWallContacts = 8;
  // With DemSettings::spatial_order, the balls are sorted at every this many list rebuilds (about
  // 10³ steps in a mill: the charge mixes over 10⁵).
  static constexpr long long kSortEveryRebuilds = 8;

  DemSystem(Balls balls, PairLaw ball_ball, PairLaw ball_wall,
            std::vector<geometry::TriangleMesh> walls_body_frame, DemSettings settings);

  // Wall kinematics: rotation by angle about +z, angular speed ω. Takes effect at the next force
  // evaluation. Call before initialise() and pass the new values to every step().
  void set_wall_motion(double angle_rad, double omega_rad_s);
  void initialise();  // first force evaluation at the initial state
  void step(double wall_angle_rad, double wall_omega_rad_s);
  // The same step in two halves, for couplings that add forces on the balls from other systems:
  // begin_step() kicks the velocities by half a step and moves the balls; the couplings then set
  // external_force_N() and external_torque_Nm() at the new positions; end_step() evaluates the
  // contacts, adds the external loads and completes the step. initialise() also adds them.
  void begin_step(double wall_angle_rad, double wall_omega_rad_s);
  void end_step();
  std::vector<Vec3>& external_force_N() { return external_force_N_; }
  std::vector<Vec3>& external_torque_Nm() { return external_torque_Nm_; }

  // Spreads the system over the ranks of `comm` in slabs along z (parallel runs, docs/parallel.md).
  // Every rank calls it with the same full set of balls, before initialise(); each then keeps the
  // balls whose centres lie in its slab and holds copies (ghosts) of the other ranks' balls within
  // contact reach of it, renewed at every step. Balls change rank at the neighbour-list rebuilds,
  // with their wall and pair contact histories. A pair across a cut is evaluated on both ranks in
  // the order of the balls' global numbers, as one rank would evaluate it, and its energies and
  // impacts are booked on the rank of its lower-numbered ball: the trajectories are those of one
  // rank bit for bit, and only sums over balls (torque, energies) differ by round-off.
  // Reductions (drive torque, wall loads, contact counts, energy()) are over all ranks. `comm`
  // must outlive the system.
  void distribute(const Comm& comm, Slabs slabs);
  bool distributed() const { return comm_ != nullptr; }
  // The balls this rank holds are its own ones and ghosts, in increasing global number. On one
  // rank with DemSettings::spatial_order they are held in the order of their cells instead:
  // global_id() tells which ball balls()[b] is, and balls_in_number_order() is false.
  bool is_owned(std::size_t b) const { return owned_[b] != 0; }
  Index global_id(std::size_t b) const { return gid_[b]; }
  bool balls_in_number_order() const { return comm_ == nullptr && by_number_.empty(); }
  std::size_t owned_count() const { return owned_count_; }
  std::size_t global_ball_count() const { return global_balls_; }
  const Slabs& slabs() const { return slabs_; }
  // A rank holds as ghosts the other ranks' balls whose centres lie within this of its slab: the
  // reach of a pair (two largest radii) and the Verlet skin.
  double halo_m() const { return 2.0 * max_radius_m_ + settings_.skin_m; }
  // Collective: every ball's state in global order on `root` (ghosts left out), empty elsewhere;
  // root < 0: on every rank. One rank: a copy of balls() in global order.
  Balls gather_balls(int root = 0) const;

  // Normal impact energies ½ m* v_n² of the contacts that began in the last evaluation, ball-ball
  // and ball-wall (collision energy spectra).
  const std::vector<double>& pair_impacts_J() const { return pair_impacts_J_; }
  const std::vector<double>& wall_impacts_J() const { return wall_impacts_J_; }
  // With a wear law (DemSettings::wear): the volume each wall contact wore off in the last
  // evaluation, in block order (the storage order of the balls).
  const std::vector<WallWear>& wall_wear() const { return wall_wear_; }

  const Balls& balls() const { return balls_; }
  Balls& mutable_balls() { return balls_; }  // for set-up and tests; call initialise() after
  double dt_s() const { return settings_.dt_s; }
  void set_dt(double dt_s) { settings_.dt_s = dt_s; }
  long long steps() const { return steps_; }

  // Torque the drive must supply, Σ (p × F_on_ball)_z over all wall contacts, last evaluation.
  double drive_torque_Nm() const { return drive_torque_Nm_; }
  const std::vector<WallLoad>& wall_loads() const { return wall_loads_; }
  const std::vector<std::string>& wall_names() const { return wall_names_; }
  const std::vector<geometry::TriangleMesh>& walls_body_frame() const { return walls_; }
  double wall_angle_rad() const { return wall_angle_rad_; }
  double wall_omega_rad_s() const { return wall_omega_rad_s_; }

  EnergyBudget energy() const;

  // The complete state (checkpoints), and its restoration into a system built from the same
  // scenario; restore() throws millsim::Error when the state does not fit this system (ball count,
  // radii, walls).
  DemState state() const;
  void restore(DemState state);
  std::size_t pair_contacts() const { return pair_contacts_; }
  std::size_t wall_contacts() const { return wall_contacts_; }
  std::size_t neighbour_pairs() const { return partner_.size(); }
  long long neighbour_rebuilds() const { return rebuilds_; }

 private:
  // The separation a − b, by the nearest periodic image along z on a periodic slice.
  Vec3 separation(const Vec3& a, const Vec3& b) const {
    Vec3 d = a - b;
    if (settings_.period_z_m > 0.0)
      d.z() -= settings_.period_z_m * std::round(d.z() / settings_.period_z_m);
    return d;
  }
  void rebuild_neighbours();
  // One rank: holds the balls in the grid's cell order (spatial_order.cpp). by_number(q) is the
  // index of the ball of global number q.
  void sort_balls_spatially();
  void index_by_number();         // by_number_ from gid_
  Balls balls_by_number() const;  // balls() in global order
  std::size_t by_number(std::size_t q) const {
    return by_number_.empty() ? q : static_cast<std::size_t>(by_number_[q]);
  }
  void build_reverse_index();  // reverse_start_/reverse_pair_ from start_/partner_
  // The force evaluation (and with book the dissipation booking, in the same thread team).
  void compute_forces(bool final_kick, bool book = false);
  // Ball b's force and torque from its pairs, walls, the external load and gravity (and with
  // final_kick the second half kick); a block's totals (block_totals.hpp).
  void gather_ball(std::size_t b, bool final_kick);
  void sum_block(std::size_t block);
  std::pair<std::size_t, std::size_t> block_balls(std::size_t block) const;  // [first, last)
  // body(b) for every ball, the blocks split over the threads by thread_split_.
  template <class Body>
  void for_each_ball(const Body& body) const {
    parallel_for_split(thread_split_, [&](std::size_t block) {
      const auto [first, last] = block_balls(block);
      for (std::size_t b = first; b < last; ++b) body(b);
    });
  }
  void pair_forces(std::size_t ball);
  void wall_forces(std::size_t ball);
  bool ball_is_sound(std::size_t ball) const;  // finite, inside, stable, overlap within limits
  void check_state() const;
  void book_ball_dissipation(std::size_t ball);  // the step's dissipation in ball's ledgers
  // Distributed runs: migration of balls to the rank of their slab and new ghosts (at a rebuild),
  // and the renewal of the ghosts' state from their owners (every step).
  void redistribute(bool rebuild = true);
  void update_ghosts(bool positions);
  void resize_per_ball(std::size_t n);
  // One key for the pair of balls with global numbers gi < gj.
  static std::uint64_t pair_key(Index gi, Index gj) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(gi)) << 32) |
           static_cast<std::uint32_t>(gj);
  }

  Balls balls_;
  PairLaw ball_ball_;
  PairLaw ball_wall_;
  std::vector<geometry::TriangleMesh> walls_;
  std::vector<std::string> wall_names_;
  DemSettings settings_;
  double wall_merge_cos_ = 1.0;  // cos of settings_.wall_merge_angle_deg
  double max_radius_m_ = 0.0;
  double wall_angle_rad_ = 0.0;
  double wall_omega_rad_s_ = 0.0;
  Mat3 wall_rotation_ = Mat3::Identity();
  long long steps_ = 0;
  long long rebuilds_ = 0;

  // Verlet list in CSR form: partners j > i of ball i are partner_[start_[i] .. start_[i+1]).
  spatial::CellGrid grid_;
  spatial::TriangleGrid wall_grid_;
  // No triangle of the grid comes nearer the axis than this: a ball within it skips the grid.
  double triangle_free_radius_m_ = 0.0;
  std::vector<Index> start_, partner_;
  std::vector<ContactHistory> pair_history_;
  std::vector<Index> reverse_start_, reverse_pair_;  // pairs in which ball b is the partner j
  std::vector<Vec3> position_at_build_;

  // Per-pair results of the last evaluation (force on i, torques on i and j).
  std::vector<Vec3> pair_force_, pair_torque_i_, pair_torque_j_;
  std::vector<double> pair_elastic_;
  std::vector<std::uint8_t> pair_active_;
  std::vector<ContactWork> pair_work_;
  std::vector<std::array<double, 2>> pair_arm_;  // centre-to-contact lengths of i and j

  // Per-ball wall contacts and results of the last evaluation.
  // Double-buffered: last step's contacts in one, this step's in the other (no copies).
  std::vector<std::array<WallSlot, kMaxWallContacts>> wall_slots_[2];
  std::vector<std::uint8_t> wall_slot_count_[2];
  int wall_buffer_ = 0;
  std::vector<Vec3> wall_force_, wall_torque_;
  std::vector<double> wall_drive_torque_, wall_power_, wall_elastic_;
  std::vector<double> wall_surface_torque_;  // ball-major, one entry per surface
  std::vector<Vec3> wall_surface_force_;

  // Running per-ball energy ledgers (summed only when asked, in a fixed order).
  std::vector<double> dissipated_normal_, dissipated_tangential_, dissipated_rolling_;
  std::vector<double> overlap_ratio_;  // worst overlap / radius of the last evaluation
  // Largest weighted ω² (stability_weights) of the ball's contacts in the last evaluation: the
  // step is stable while Δt² times it stays below 4.
  std::vector<double> contact_omega2_;
  StabilityWeights ball_ball_weights_, ball_wall_weights_;
  std::vector<double> pair_impact_J_;  // per pair: impact energy if it began this evaluation
  struct PairCount {
    Index active = 0;     // pairs of ball i (as the lower number) in contact
    bool impact = false;  // one of them began this evaluation
  };
  std::vector<PairCount> pair_active_count_;  // per ball, from pair_forces
  // Splitting the blocks of balls over the threads by cost (split_threads, ensure_split): the wall
  // part of a ball's cost from its last wall_forces, the cost per block, the bounds in blocks, and
  // the rebuild count they were made at; each block's totals of the step.
  void split_threads();
  void ensure_split(bool renew);
  std::vector<float> wall_cost_, block_cost_;
  std::vector<std::size_t> thread_split_;
  std::vector<BlockTotals> block_totals_;
  long long split_rebuild_ = -1;
  std::vector<double> pair_impacts_J_, wall_impacts_J_;
  std::vector<WallWear> wall_wear_;
  std::vector<Vec3> external_force_N_, external_torque_Nm_;

  // Distribution over ranks (none: comm_ is null, every ball is owned, global id = index).
  const Comm* comm_ = nullptr;
  Slabs slabs_;
  double halo_m_ = 0.0;  // a ghost is sent to every rank whose slab is nearer than this
  // The whole charge's radii and masses, by global number (checks a restored rank's state).
  std::vector<double> charge_radius_m_, charge_mass_kg_;
  std::vector<Index> gid_;           // global number of each ball held here (ascending)
  std::vector<Index> by_number_;     // spatial order: the index of each global number, else empty
  std::vector<std::uint8_t> owned_;  // 1: integrated here; 0: a ghost of another rank's ball
  std::size_t owned_count_ = 0, global_balls_ = 0;
  std::vector<std::vector<Index>> ghost_send_, ghost_recv_;  // per rank: balls sent, ghosts filled
  std::vector<Bytes> ghost_out_, ghost_in_;                  // update_ghosts()'s messages
  std::vector<double> reduce_buffer_;                        // compute_forces()'s sums over ranks
  std::vector<Index> list_gid_;  // global numbers of the balls when the neighbour list was built
  // Pair histories that came with migrating balls, by global pair key, for the next rebuild.
  std::unordered_map<std::uint64_t, std::pair<ContactHistory, std::uint8_t>> arrived_history_;

  double drive_torque_Nm_ = 0.0;
  double drive_work_J_ = 0.0;
  std::vector<WallLoad> wall_loads_;
  std::size_t pair_contacts_ = 0;
  std::size_t wall_contacts_ = 0;
};

}  // namespace millsim::dem
