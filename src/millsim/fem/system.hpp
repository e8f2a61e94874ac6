// The explicit dynamics of the mill structure: lumped masses, central differences, element
// forces in parallel, the driven nodes that follow the prescribed rotation and whose reaction is
// the drive torque, and the free surface exported for the couplings.
#pragma once

#include <cstdint>
#include <vector>

#include "millsim/core/comm.hpp"
#include "millsim/core/slabs.hpp"
#include "millsim/core/types.hpp"
#include "millsim/fem/element.hpp"
#include "millsim/fem/material.hpp"
#include "millsim/fem/mesh.hpp"
#include "millsim/geometry/surface.hpp"

namespace millsim::fem {

struct FeSettings {
  HexFormulation hex = HexFormulation::reduced;
  HourglassControl hourglass;
  ElementDamping damping;
  // Mass-proportional damping (1/s) of the motion relative to the drive's rigid rotation, f =
  // -alpha m (v - omega e_z x x): settles a structure to its static state without damping the
  // rotation itself. 0 for dynamics.
  double mass_damping_1_s = 0.0;
  double dt_fraction = 0.9;  // of the smallest element's stable step
  Vec3 gravity_m_s2 = Vec3(0.0, -9.80665, 0.0);
  double check_interval_steps = 200;  // how often the deformed mesh's stable step is rechecked
  // > 0: the mesh is one period of a structure periodic along z. Each node on z = 0 is tied to
  // the node at the same x, y on z = period_z_m: the two move as one node of their summed mass.
  double period_z_m = 0.0;
};

// Energies of the structure (J), integrated over the run by the midpoint rule.
struct FeEnergy {
  double kinetic_J = 0.0;
  double strain_J = 0.0;         // stored elastic energy sum W V0
  double hourglass_J = 0.0;      // work of the hourglass forces
  double damping_J = 0.0;        // dissipated by the damping stresses and the mass damping
  double external_work_J = 0.0;  // by gravity, applied loads and the coupling forces
  double coupling_work_J = 0.0;  // the coupling forces' part of external_work_J
  double drive_work_J = 0.0;     // by the reactions at the driven nodes
};

// Complete dynamic state, for checkpoints.
struct FeState {
  long long steps = 0;
  double time_s = 0.0;
  std::vector<Vec3> position_m, velocity_m_s, acceleration_m_s2;
  std::vector<double> von_mises_peak_Pa;
  FeEnergy energy;
};

class FeSystem {
 public:
  // Throws millsim::Error for an unusable mesh (inverted elements, nodes in no element) or
  // material. Without a "driven" face set the structure is a free body.
  FeSystem(Mesh mesh, Material lining, Material lifter, FeSettings settings);

  // Places the structure at the drive angle, moving rigidly at omega about +z (at rest when 0).
  void initialise(double angle_rad, double omega_rad_s);

  // Over several ranks (docs/parallel.md; fem/distribute.cpp), called by every rank with the same
  // mesh: rank r computes the elements whose reference centroid lies in its slab along `axis` and
  // integrates the nodes whose reference coordinate does. An element that straddles a cut is
  // computed by one rank; the forces its corners put on another rank's nodes go there each step,
  // slot by slot, and every node sums its slots in the one-rank order, so the motion is one
  // rank's bit for bit. After each step a node's owner sends its new state to every rank that
  // computes an element on it or holds it within halo_m of its slab (the contact surface there
  // is current for the couplings). Every rank keeps the whole mesh; the other nodes' state is
  // stale. Over ranks these are collective and of the whole structure: energy(),
  // drive_force_N(), drive_torque_Nm() (after a step), gather_positions(); applied_load_N is
  // applied by a node's owner. `comm` must outlive the system.
  void distribute(const Comm& comm, Slabs slabs, int axis = 2, double halo_m = 0.0);
  bool distributed() const { return comm_ != nullptr; }
  bool owns_node(std::size_t n) const { return !comm_ || node_owned_[n] != 0; }
  bool owns_element(std::size_t e) const { return !comm_ || element_owned_[e] != 0; }
  // Every node's current position, from its owner, on every rank (collective).
  std::vector<Vec3> gather_positions() const;
  std::vector<Vec3> gather_velocities() const;
  std::vector<Vec3> gather_accelerations() const;
  // Over ranks (collective): a coupling's loads on the contact surface's nodes (one per surface
  // node, lab frame), each rank's share of them, go to the nodes' owners. Afterwards a node's
  // owner holds the sum over the ranks (its own share first, then the others' in rank order) and
  // the other ranks hold zero: what step() needs, since it applies the surface's forces of the
  // nodes a rank owns. A share on a node this rank neither owns nor holds within the halo is an
  // error (the coupling reached beyond the halo distribute() was given). One rank: nothing.
  void gather_surface_loads(std::vector<Vec3>& loads) const;

  // The step the structure needs: dt_fraction of the smallest element's guaranteed stable step
  // 2 / omega_max in the reference configuration (element_max_frequency_rad_s), reduced for
  // damping.
  double stable_dt_s() const { return stable_dt_s_; }
  int critical_element() const { return critical_element_; }

  // One central-difference step from t to t + dt. angle_next_rad is the drive angle at t + dt,
  // omega_now_rad_s the drive speed at t (for the mass damping). The coupling forces in the
  // contact surface's forces_N (lab frame) and applied_load_N act during the step; the surface's
  // forces are cleared. Throws millsim::InstabilityError on an inverted element, a non-finite
  // value or a step beyond the deformed mesh's stability limit.
  void step(double dt_s, double angle_next_rad, double omega_now_rad_s);

  // Nodes, elements and results.
  const Mesh& mesh() const { return mesh_; }
  std::size_t node_count() const { return mesh_.node_count(); }
  std::size_t element_count() const { return mesh_.element_count(); }
  const std::vector<Vec3>& positions_m() const { return x_; }
  const std::vector<Vec3>& velocities_m_s() const { return v_; }  // at t - dt/2 ... t + dt/2
  const std::vector<Vec3>& accelerations_m_s2() const { return a_; }
  const std::vector<double>& nodal_mass_kg() const { return mass_; }
  const std::vector<char>& driven() const { return driven_; }
  double total_mass_kg() const;
  double time_s() const { return time_s_; }
  long long steps() const { return steps_; }

  // Element e's state at the last step: hexahedra first, then tetrahedra.
  Mat3 cauchy_stress_Pa(std::size_t e) const;
  Mat3 green_strain(std::size_t e) const;
  double von_mises_Pa(std::size_t e) const;
  const std::vector<double>& von_mises_peak_Pa() const { return vm_peak_; }  // since reset_peaks
  void reset_peaks() { vm_peak_.assign(vm_peak_.size(), 0.0); }
  Region region(std::size_t e) const;
  int lifter(std::size_t e) const;
  std::array<Index, 8> element_nodes(std::size_t e, int& count) const;

  // Drive reaction at the last step: force (N) and moment about the axis (N m) the shell exerts on
  // the structure through the driven nodes (positive: the drive supplies power to a ccw mill).
  const Vec3& drive_force_N() const { return drive_force_; }
  double drive_torque_Nm() const { return drive_torque_; }
  FeEnergy energy() const;

  // Loads on nodes (lab frame, N), kept from step to step: for tests and test loads.
  std::vector<Vec3> applied_load_N;

  // The boundary balls and pulp touch, as triangles over a subset of the nodes, kept at the
  // nodes' current positions and velocities.
  geometry::Surface& contact_surface() { return surface_; }
  const geometry::Surface& contact_surface() const { return surface_; }
  const std::vector<Index>& surface_nodes() const { return surface_node_; }
  // The contact surface in the mesh's reference configuration, at rest (what is built over the
  // structure, e.g. the pulp's lattice, so that it does not depend on the structure's state).
  geometry::Surface reference_contact_surface() const;
  // The region (lining or lifter: its material) of each contact surface triangle.
  const std::vector<Region>& surface_regions() const { return surface_region_; }

  // The element and node nearest to a point of the reference configuration (mill body frame).
  struct Location {
    std::size_t element = 0;
    Index node = 0;
    double distance_m = 0.0;  // from the point to the element's centroid
  };
  Location locate(const Vec3& reference_point_m) const;

  FeState state() const;
  void restore(FeState state);

 private:
  // Construction, in this order (system_setup.cpp).
  void set_up_hexahedra();
  void set_up_tetrahedra();
  void set_up_node_slots();
  void set_up_fixed_nodes();
  void set_up_periodic_ties();
  void set_up_contact_surface();

  std::string region_text(std::size_t e) const;  // "lining" or "lifter N", for messages

  void compute_forces();  // f_int_ and element states at x_, v_
  // Over ranks: the slot forces of other ranks' nodes to their owners; the owners' new node
  // states to the ranks that need them.
  void send_slot_forces();
  void send_node_states();
  std::vector<Vec3> gather_nodes(const std::vector<Vec3>& values) const;
  void sync_surface();
  double check_deformed_time_step(double dt_s) const;

  Mesh mesh_;
  Material material_[2];  // by Region
  FeSettings settings_;
  std::vector<HexReduced> hex_reduced_;
  std::vector<HexFull> hex_full_;
  std::vector<Tet> tet_;
  std::vector<std::uint8_t> material_of_;  // per element: index into material_

  std::vector<double> mass_;
  std::vector<Vec3> x_, v_, a_, f_int_;
  std::vector<char> driven_;
  std::vector<Index> driven_nodes_;
  std::vector<char> axial_fixed_;  // nodes on an axial symmetry plane (u_z = 0)
  std::vector<Index> tie_;         // the node's partner across a periodic seam, or -1

  // Element forces by slot (8 per hexahedron, then 4 per tetrahedron), summed into nodes through
  // the node -> slot lists: no two threads write one node.
  std::vector<Vec3> slot_force_;
  std::vector<Index> node_slot_start_, node_slots_;
  std::vector<Mat3> elem_F_, elem_P_;
  std::vector<double> elem_length0_, elem_dt0_;  // reference size and stable step per element
  std::vector<double> elem_det_, elem_strain_J_, elem_hourglass_J_, elem_damping_W_, vm_peak_;

  geometry::Surface surface_;
  std::vector<Index> surface_node_;
  std::vector<Region> surface_region_;

  // Per-step scratch: the next positions and velocities, the coupling loads, and each node's
  // reaction and work terms (summed after the parallel node loop).
  struct NodeWork {
    Vec3 reaction = Vec3::Zero();
    double external_J = 0.0, coupling_J = 0.0, drive_J = 0.0, mass_damping_J = 0.0;
    bool finite = true;
  };
  std::vector<Vec3> x_new_, v_new_, surface_load_;
  std::vector<NodeWork> work_;

  double stable_dt_s_ = 0.0;
  int critical_element_ = -1;
  double time_s_ = 0.0;
  long long steps_ = 0;
  Vec3 drive_force_ = Vec3::Zero();
  double drive_torque_ = 0.0;
  FeEnergy energy_;
  // Distribution over ranks (none: comm_ is null; every node and element is this rank's).
  const Comm* comm_ = nullptr;
  Slabs slabs_;
  std::vector<std::uint8_t> node_owned_, element_owned_;
  std::vector<Index> owned_elements_, owned_nodes_;
  // Per rank: the slots this rank sends it (its elements' corners on that rank's nodes) and the
  // slots received from it, ascending; the owned nodes whose state it gets, and the nodes whose
  // state comes from it.
  std::vector<std::vector<Index>> slot_send_, slot_recv_, node_send_, node_recv_;
  // Per rank: the contact surface's nodes (surface indices) whose coupling loads this rank sends
  // it (that rank owns them, this one holds them) and those it receives from it (owned here).
  std::vector<std::vector<Index>> surface_send_, surface_recv_;
  mutable std::vector<Bytes> out_, in_;  // kept from step to step
  std::vector<double> reduce_buffer_;
};

// Boundary faces of a mesh (faces of exactly one element), oriented out of the solid.
std::vector<Face> boundary_faces(const Mesh& mesh);

}  // namespace millsim::fem
