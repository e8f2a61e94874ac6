// The settings of a DEM system: gravity, time step, Verlet skin, the domain and the walls'
// enclosure, and the limits beyond which the run stops (overlap, step stability).
#pragma once

#include <vector>

#include "millsim/core/types.hpp"
#include "millsim/dem/exact_surfaces.hpp"
#include "millsim/dem/wear.hpp"

namespace millsim::dem {

struct DemSettings {
  Vec3 gravity_m_s2 = Vec3(0.0, -9.80665, 0.0);
  double dt_s = 1e-6;
  double skin_m = 0.0;                         // Verlet skin; 0 picks 10 % of the largest radius
  Vec3 domain_lower_m = Vec3::Constant(-1.0);  // balls leaving this box stop the run
  Vec3 domain_upper_m = Vec3::Constant(1.0);
  // > 0: periodic along z with this period, the domain's z extent [0, period): centres wrap into
  // it and pairs meet by their nearest images (one rank only).
  double period_z_m = 0.0;
  // Contacts of one ball with wall triangles whose normals differ by less than this are one
  // contact (a faceted smooth wall); larger differences are real corners with two contacts.
  double wall_merge_angle_deg = 10.0;
  // Walls the balls meet as exact shapes (their triangles are then for output only).
  std::vector<ExactSurface> exact_surfaces;
  double max_overlap_fraction = 0.1;  // overlap / radius beyond which the run stops
  // The space the walls enclose, as a cylinder about the z axis: a ball whose centre lies more
  // than its radius outside it has passed through a wall and stops the run. Radius 0: no check.
  double containment_radius_m = 0.0;
  double containment_z_min_m = 0.0, containment_z_max_m = 0.0;
  // Velocity Verlet is stable for a damped contact spring while Δt·ω < 2(√(1+ζ²) − ζ); the run
  // stops when the stiffest contact mode (normal or tangential, at its current overlap) passes
  // this fraction of that limit. Set-up refuses time steps beyond 0.8 of it at the reference
  // impact speed (sim/limits.hpp), so 0.9 stops only impacts harder than the step was chosen for.
  double stability_fraction = 0.9;
  // One rank only: hold the balls in the order of the neighbour grid's cells, renewed at every
  // kSortEveryRebuilds-th list rebuild, so that neighbours lie near each other in memory and each
  // thread's share is a compact part of the charge. The trajectories stay those of the global
  // numbering; only sums over balls (torque, wall loads) may change by round-off.
  bool spatial_order = false;
  // The wear of the walls by the balls (none: no wear is computed).
  WearSettings wear;
};

}  // namespace millsim::dem
