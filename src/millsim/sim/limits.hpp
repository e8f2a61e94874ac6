// Refusal of absurd but well-typed scenarios before anything is allocated or run: the size of the
// charge (ball count, spatial grids, memory) and the DEM time step (stability of the damped
// contact, sampling interval, number of steps). Every refusal is an InputError naming the key.
#pragma once

#include "millsim/dem/contact_law.hpp"
#include "millsim/sim/scenario.hpp"

namespace millsim::sim {

// Planning figure for the heap one ball needs during a run: 4.6 KiB measured at set-up (state,
// two buffers of 8 wall-contact slots with history, per-ball ledgers), plus about 7 neighbour pairs
// of ~270 B (history and per-pair results) in a settled bed, rounded up for vector growth.
inline constexpr double kBytesPerBall = 8192.0;
// A run may plan to use at most this fraction of the memory available to the process; the rest is
// left to the system and to what the estimate leaves out.
inline constexpr double kMaxMemoryFraction = 0.9;
// Cell limits of the spatial grids (src/millsim/spatial/cell_grid.cpp, triangle_grid.cpp), which
// throw a plain Error beyond them; refusing here first names the key instead.
inline constexpr double kMaxBallGridCells = 50'000'000.0;
inline constexpr double kMaxWallGridCells = 20'000'000.0;
// Safety factor on the stability limit of the damped contact springs (see max_dt_fraction).
inline constexpr double kStabilitySafety = 0.8;

// What a scenario will allocate, estimated from the scenario alone (no geometry is built).
struct RunSize {
  double balls = 0.0;            // N from the filling, or the sum of the list's counts
  double lattice_sites = 0.0;    // sites of the initial lattice (the charge must fit them)
  double ball_grid_cells = 0.0;  // neighbour-search cells over the domain
  double wall_grid_cells = 0.0;  // wall-contact cells of one ball radius over the walls' box
  double torque_samples = 0.0;   // samples the torque meter keeps in memory
  double memory_bytes = 0.0;
};
RunSize estimate_run_size(const Scenario& s);

// Memory this process may use: the physical memory (sysconf), or the cgroup limit when lower.
double available_memory_bytes();

// Throws InputError when the charge exceeds charge.max_balls, a spatial grid would exceed its cell
// limit, the run would need more than kMaxMemoryFraction of `available_bytes`, or the charge does
// not fit its initial lattice. Called by build_scenario.
void check_run_size(const Scenario& s, double available_bytes = available_memory_bytes());

// Largest stable Δt / t_c (t_c the contact time of the scenario's normal law) of velocity Verlet
// for the damped normal, tangential and rolling springs of either pair, times kStabilitySafety, and
// at most the schema's upper bound of contact.dt_fraction (5 steps per contact).
double max_dt_fraction(const Scenario& s);

// The same for one pair law, without the safety factor and the 5-step cap: the smallest of the
// stability limits of its normal, tangential and rolling springs (dem::stable_dt_fraction).
double stable_dt_fraction(const dem::PairLaw& law);

// Throws InputError when contact.dt_fraction exceeds max_dt_fraction(s), or when an explicit
// contact.dt_s gives more than run.max_steps steps or exceeds the sampling interval. Called by
// build_scenario (the contact time is not known there).
void check_time_step_settings(const Scenario& s);

// Throws InputError when the time step dt_s is not stable for the contact time t_c (an explicit
// contact.dt_s above max_dt_fraction(s) × t_c), exceeds the torque sampling interval, or gives
// more than run.max_steps steps to run.end_time_s. Called by Simulation once t_c is known.
void check_time_step(const Scenario& s, double contact_time_s, double dt_s);

}  // namespace millsim::sim
