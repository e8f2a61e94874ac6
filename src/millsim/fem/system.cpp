#include "millsim/fem/system.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/core/rotation.hpp"

namespace millsim::fem {

void FeSystem::initialise(double angle_rad, double omega_rad_s) {
  const Mat3 R = rotation_z(angle_rad);
  for (std::size_t n = 0; n < x_.size(); ++n) {
    x_[n] = R * mesh_.nodes_m[n];
    v_[n] = omega_rad_s * Vec3::UnitZ().cross(x_[n]);
    a_[n].setZero();
  }
  sync_surface();
}

double FeSystem::total_mass_kg() const {
  double m = 0.0;
  for (double mi : mass_) m += mi;
  return m;
}

std::string FeSystem::region_text(std::size_t e) const {
  return region(e) == Region::lining ? std::string("lining") : fmt::format("lifter {}", lifter(e));
}

Region FeSystem::region(std::size_t e) const {
  const std::size_t nh = mesh_.hexes.size();
  return e < nh ? mesh_.hex_region[e] : mesh_.tet_region[e - nh];
}

int FeSystem::lifter(std::size_t e) const {
  const std::size_t nh = mesh_.hexes.size();
  return e < nh ? mesh_.hex_lifter[e] : mesh_.tet_lifter[e - nh];
}

std::array<Index, 8> FeSystem::element_nodes(std::size_t e, int& count) const {
  std::array<Index, 8> nodes{};
  nodes.fill(-1);
  const std::size_t nh = mesh_.hexes.size();
  if (e < nh) {
    count = 8;
    nodes = mesh_.hexes[e];
  } else {
    count = 4;
    std::copy(mesh_.tets[e - nh].begin(), mesh_.tets[e - nh].end(), nodes.begin());
  }
  return nodes;
}

Mat3 FeSystem::cauchy_stress_Pa(std::size_t e) const {
  return fem::cauchy_stress_Pa(elem_P_[e], elem_F_[e]);
}

Mat3 FeSystem::green_strain(std::size_t e) const {
  return green_lagrange_strain(elem_F_[e]);
}

double FeSystem::von_mises_Pa(std::size_t e) const {
  return von_mises(cauchy_stress_Pa(e));
}

void FeSystem::compute_forces() {
  const std::size_t nh = mesh_.hexes.size(), nt = mesh_.tets.size();
  // Over ranks, this rank's elements only.
  const std::size_t count = comm_ ? owned_elements_.size() : nh + nt;
  parallel_for(count, [&](std::size_t k) {
    const std::size_t e = comm_ ? static_cast<std::size_t>(owned_elements_[k]) : k;
    ElementState s;
    const Material& mat = material_[material_of_[e]];
    if (e < nh) {
      const Hex8& h = mesh_.hexes[e];
      std::array<Vec3, 8> x, v, f;
      for (int a = 0; a < 8; ++a) {
        x[a] = x_[h[a]];
        v[a] = v_[h[a]];
      }
      s = settings_.hex == HexFormulation::reduced
              ? hex_reduced_forces(hex_reduced_[e], mat, settings_.damping, settings_.hourglass, x,
                                   v, f)
              : hex_full_forces(hex_full_[e], mat, settings_.damping, x, v, f);
      for (int a = 0; a < 8; ++a) slot_force_[8 * e + a] = f[a];
    } else {
      const Tet4& t = mesh_.tets[e - nh];
      std::array<Vec3, 4> x, v, f;
      for (int a = 0; a < 4; ++a) {
        x[a] = x_[t[a]];
        v[a] = v_[t[a]];
      }
      s = tet_forces(tet_[e - nh], mat, settings_.damping, x, v, f);
      for (int a = 0; a < 4; ++a) slot_force_[8 * nh + 4 * (e - nh) + a] = f[a];
    }
    elem_det_[e] = s.min_det_F;
    if (!(s.min_det_F > 0.0)) return;
    elem_F_[e] = s.F;
    elem_P_[e] = s.P;
    elem_strain_J_[e] = s.strain_energy_J;
    elem_hourglass_J_[e] = s.hourglass_energy_J;
    elem_damping_W_[e] = s.damping_power_W;
    vm_peak_[e] = std::max(vm_peak_[e], von_mises(fem::cauchy_stress_Pa(s.P, s.F)));
  });
  // An inverted element's forces are meaningless: stop before they are used.
  for (std::size_t e = 0; e < nh + nt; ++e)
    if (owns_element(e) && !(elem_det_[e] > 0.0)) {
      throw InstabilityError(fmt::format(
          "structure element {} ({}) inverted at t = {:.6g} s (det F = {:.3g}): the structure "
          "deformed beyond what its mesh can follow; lower {{fem.dt_fraction}}, refine the mesh "
          "({{fem.element_size_m}}) or check the loads and the material",
          e, region_text(e), time_s_, elem_det_[e]));
    }
  // Over ranks the other ranks' corner forces on this rank's nodes arrive in their slots: each
  // node then sums its slots in the same order as on one rank.
  if (comm_) send_slot_forces();
  const std::size_t nodes = comm_ ? owned_nodes_.size() : x_.size();
  parallel_for(nodes, [&](std::size_t k) {
    const std::size_t n = comm_ ? static_cast<std::size_t>(owned_nodes_[k]) : k;
    Vec3 f = Vec3::Zero();
    for (Index s = node_slot_start_[n]; s < node_slot_start_[n + 1]; ++s)
      f += slot_force_[node_slots_[s]];
    f_int_[n] = f;
  });
}

void FeSystem::step(double dt_s, double angle_next_rad, double omega_now_rad_s) {
  compute_forces();
  const std::size_t nn = x_.size();
  // Coupling forces on the contact surface join the external forces (gravity, applied loads).
  surface_load_.assign(nn, Vec3::Zero());
  for (std::size_t i = 0; i < surface_node_.size(); ++i) {
    // Over ranks the couplings' loads reach this rank's nodes through gather_surface_loads().
    if (comm_ && !node_owned_[surface_node_[i]] && surface_.forces_N[i] != Vec3::Zero())
      throw Error(fmt::format(
          "FE rank {}: a coupling load on structure node {} of another rank (not sent to its "
          "owner with gather_surface_loads)",
          comm_->rank(), surface_node_[i]));
    surface_load_[surface_node_[i]] += surface_.forces_N[i];
  }
  surface_.clear_forces();

  const Mat3 R_next = rotation_z(angle_next_rad);
  const double alpha = settings_.mass_damping_1_s;
  x_new_.resize(nn);
  v_new_.resize(nn);
  work_.resize(nn);
  if (comm_) {
    // The other ranks' nodes keep what this rank last had of them (renewed below, where needed).
    x_new_ = x_;
    v_new_ = v_;
  }
  // A node's external force, and the mass damping of its motion relative to the rigid rotation.
  auto external = [&](std::size_t n) -> Vec3 {
    return mass_[n] * settings_.gravity_m_s2 + applied_load_N[n] + surface_load_[n];
  };
  auto damping_force = [&](std::size_t n) -> Vec3 {
    if (!(alpha > 0.0)) return Vec3::Zero();
    return -alpha * mass_[n] * (v_[n] - omega_now_rad_s * Vec3::UnitZ().cross(x_[n]));
  };
  const std::size_t nodes = comm_ ? owned_nodes_.size() : nn;
  parallel_for(nodes, [&](std::size_t k) {
    const std::size_t n = comm_ ? static_cast<std::size_t>(owned_nodes_[k]) : k;
    const Vec3 f_ext = external(n);
    NodeWork& w = work_[n];
    w = NodeWork{};
    if (driven_[n]) {
      x_new_[n] = R_next * mesh_.nodes_m[n];
      v_new_[n] = (x_new_[n] - x_[n]) / dt_s;
      a_[n] = (v_new_[n] - v_[n]) / dt_s;
      w.reaction = mass_[n] * a_[n] + f_int_[n] - f_ext;
    } else {
      const Vec3 f = f_ext - f_int_[n];
      const Vec3 f_damp = damping_force(n);
      const Index p = tie_[n];
      if (p < 0) {
        a_[n] = (f + f_damp) / mass_[n];
      } else {
        // Tied across the seam: both nodes take the acceleration of their summed force and mass
        // (the same sums in either order, so the two stay equal to the bit).
        const auto q = static_cast<std::size_t>(p);
        const Vec3 fq = (external(q) - f_int_[q]) + damping_force(q);
        a_[n] = ((f + f_damp) + fq) / (mass_[n] + mass_[q]);
      }
      if (axial_fixed_[n]) a_[n][2] = -v_[n][2] / dt_s;  // the roller's reaction: u_z, v_z = 0
      v_new_[n] = v_[n] + dt_s * a_[n];
      x_new_[n] = x_[n] + dt_s * v_new_[n];
      if (axial_fixed_[n]) x_new_[n][2] = mesh_.nodes_m[n][2];
      w.mass_damping_J = -f_damp.dot(0.5 * (v_[n] + v_new_[n])) * dt_s;
    }
    const Vec3 v_mid = 0.5 * (v_[n] + v_new_[n]);
    w.external_J = f_ext.dot(v_mid) * dt_s;
    w.coupling_J = surface_load_[n].dot(v_mid) * dt_s;
    w.drive_J = w.reaction.dot(v_mid) * dt_s;
    w.finite = x_new_[n].allFinite() && v_new_[n].allFinite();
  });

  // Reductions (serial, in node order: the same sums on any thread count).
  Vec3 force = Vec3::Zero();
  double torque = 0.0, drive_work = 0.0, external_work = 0.0, mass_damping = 0.0;
  double coupling_work = 0.0;
  for (std::size_t n = 0; n < nn; ++n) {
    if (!owns_node(n)) continue;
    const NodeWork& w = work_[n];
    if (!w.finite)
      throw InstabilityError(fmt::format(
          "structure node {} has a non-finite position or velocity at t = {:.6g} s: the explicit "
          "integration diverged; lower {{fem.dt_fraction}} or check the material and the loads",
          n, time_s_ + dt_s));
    external_work += w.external_J;
    coupling_work += w.coupling_J;
    mass_damping += w.mass_damping_J;
  }
  for (Index n : driven_nodes_) {
    if (!owns_node(static_cast<std::size_t>(n))) continue;
    const Vec3& r = work_[n].reaction;
    force += r;
    torque += x_[n].x() * r.y() - x_[n].y() * r.x();
    drive_work += work_[n].drive_J;
  }
  double damping = 0.0;
  for (std::size_t e = 0; e < elem_damping_W_.size(); ++e)
    if (owns_element(e)) damping += elem_damping_W_[e];
  if (comm_) {
    std::vector<double>& sums = reduce_buffer_;
    sums.assign({force[0], force[1], force[2], torque, drive_work, external_work, coupling_work,
                 mass_damping, damping});
    comm_->sum(sums);
    force = Vec3(sums[0], sums[1], sums[2]);
    torque = sums[3];
    drive_work = sums[4];
    external_work = sums[5];
    coupling_work = sums[6];
    mass_damping = sums[7];
    damping = sums[8];
  }
  drive_force_ = force;
  drive_torque_ = torque;
  energy_.drive_work_J += drive_work;
  energy_.external_work_J += external_work;
  energy_.coupling_work_J += coupling_work;
  energy_.damping_J += damping * dt_s + mass_damping;

  x_.swap(x_new_);
  v_.swap(v_new_);
  if (comm_) send_node_states();
  time_s_ += dt_s;
  ++steps_;
  if (settings_.check_interval_steps > 0 &&
      steps_ % static_cast<long long>(settings_.check_interval_steps) == 0)
    check_deformed_time_step(dt_s);
  sync_surface();
}

double FeSystem::check_deformed_time_step(double dt_s) const {
  // The deformed elements' stable step, from their current shape (a squashed element is stiffer
  // in time than it was at the start).
  const std::size_t nh = mesh_.hexes.size();
  double dt_min = std::numeric_limits<double>::infinity();
  std::size_t worst = 0;
  for (std::size_t e = 0; e < element_count(); ++e) {
    if (!owns_element(e)) continue;
    double l = 0.0;
    if (e < nh) {
      std::array<Vec3, 8> x;
      for (int a = 0; a < 8; ++a) x[a] = x_[mesh_.hexes[e][a]];
      l = hex_characteristic_length_m(x);
    } else {
      std::array<Vec3, 4> x;
      for (int a = 0; a < 4; ++a) x[a] = x_[mesh_.tets[e - nh][a]];
      l = tet_characteristic_length_m(x);
    }
    // The element's guaranteed step scales with its size (the frequency with 1 / size).
    const double dt = elem_dt0_[e] * l / elem_length0_[e];
    if (dt < dt_min) {
      dt_min = dt;
      worst = e;
    }
  }
  // Over ranks every rank stops at the same step; the rank of the worst element names it.
  const double local_min = dt_min;
  if (comm_) dt_min = comm_->min(dt_min);
  if (dt_s > dt_min && local_min > dt_min)
    throw InstabilityError(fmt::format(
        "the structure time step {:.4g} s exceeds the stability limit {:.4g} s of a deformed "
        "element of another rank at t = {:.6g} s: lower {{fem.dt_fraction}}",
        dt_s, dt_min, time_s_));
  if (dt_s > dt_min)
    throw InstabilityError(fmt::format(
        "the structure time step {:.4g} s exceeds the stability limit {:.4g} s of deformed "
        "element {} ({}) at t = {:.6g} s: lower {{fem.dt_fraction}}",
        dt_s, dt_min, worst, region_text(worst), time_s_));
  return dt_min;
}

void FeSystem::sync_surface() {
  const std::size_t n = surface_node_.size();
  surface_.nodes_m.resize(n);
  surface_.velocities_m_s.resize(n);
  if (surface_.forces_N.size() != n) surface_.forces_N.assign(n, Vec3::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    surface_.nodes_m[i] = x_[surface_node_[i]];
    surface_.velocities_m_s[i] = v_[surface_node_[i]];
  }
}

FeEnergy FeSystem::energy() const {
  FeEnergy e = energy_;
  e.kinetic_J = 0.0;
  for (std::size_t n = 0; n < x_.size(); ++n)
    if (owns_node(n)) e.kinetic_J += 0.5 * mass_[n] * v_[n].squaredNorm();
  e.strain_J = 0.0;
  e.hourglass_J = 0.0;
  for (std::size_t k = 0; k < elem_strain_J_.size(); ++k)
    if (owns_element(k)) {
      e.strain_J += elem_strain_J_[k];
      e.hourglass_J += elem_hourglass_J_[k];
    }
  if (comm_) {
    std::array<double, 3> sums = {e.kinetic_J, e.strain_J, e.hourglass_J};
    comm_->sum(sums);
    e.kinetic_J = sums[0];
    e.strain_J = sums[1];
    e.hourglass_J = sums[2];
  }
  return e;
}

FeSystem::Location FeSystem::locate(const Vec3& p) const {
  Location best;
  best.distance_m = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < element_count(); ++e) {
    int count = 0;
    const std::array<Index, 8> nodes = element_nodes(e, count);
    Vec3 c = Vec3::Zero();
    for (int a = 0; a < count; ++a) c += mesh_.nodes_m[nodes[a]];
    c /= count;
    const double d = (c - p).norm();
    if (d < best.distance_m) {
      best.distance_m = d;
      best.element = e;
      double dn = std::numeric_limits<double>::infinity();
      for (int a = 0; a < count; ++a) {
        const double da = (mesh_.nodes_m[nodes[a]] - p).norm();
        if (da < dn) {
          dn = da;
          best.node = nodes[a];
        }
      }
    }
  }
  return best;
}

FeState FeSystem::state() const {
  FeState s;
  s.steps = steps_;
  s.time_s = time_s_;
  s.position_m = x_;
  s.velocity_m_s = v_;
  s.acceleration_m_s2 = a_;
  s.von_mises_peak_Pa = vm_peak_;
  s.energy = energy_;
  return s;
}

geometry::Surface FeSystem::reference_contact_surface() const {
  geometry::Surface s;
  s.name = surface_.name;
  s.triangles = surface_.triangles;
  for (Index n : surface_node_) s.nodes_m.push_back(mesh_.nodes_m[n]);
  s.velocities_m_s.assign(s.nodes_m.size(), Vec3::Zero());
  s.clear_forces();
  return s;
}

void FeSystem::restore(FeState s) {
  const std::size_t nn = x_.size();
  if (s.position_m.size() != nn || s.velocity_m_s.size() != nn ||
      s.acceleration_m_s2.size() != nn || s.von_mises_peak_Pa.size() != element_count())
    throw Error(fmt::format(
        "the checkpoint's structure has {} nodes and {} elements, the scenario's mesh {} and {}",
        s.position_m.size(), s.von_mises_peak_Pa.size(), nn, element_count()));
  steps_ = s.steps;
  time_s_ = s.time_s;
  x_ = std::move(s.position_m);
  v_ = std::move(s.velocity_m_s);
  a_ = std::move(s.acceleration_m_s2);
  vm_peak_ = std::move(s.von_mises_peak_Pa);
  energy_ = s.energy;
  sync_surface();
}

}  // namespace millsim::fem
