// Building a structure: element reference data, masses and stable steps, the node lists,
// the fixed nodes and the contact surface.
#include "millsim/fem/system.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "millsim/core/error.hpp"

namespace millsim::fem {

namespace {

using FaceKey = std::array<Index, 4>;

FaceKey face_key(const Face& f) {
  FaceKey k = f.nodes;
  std::sort(k.begin(), k.end());  // -1 of a triangle sorts first
  return k;
}

void check_material(const Material& m, const char* what) {
  auto bad = [&](const char* field, double value, const char* expected) {
    throw InputError(fmt::format("{} material {}", what, field), fmt::format("{}", value),
                     expected);
  };
  if (!(m.density_kg_m3 > 0.0) || !std::isfinite(m.density_kg_m3))
    bad("density_kg_m3", m.density_kg_m3, "a finite density > 0");
  if (!(m.shear_modulus() > 0.0) || !std::isfinite(m.shear_modulus()))
    bad("shear modulus", m.shear_modulus(), "a finite shear modulus > 0 (check the moduli)");
  if (!(m.lame_lambda() + 2.0 / 3.0 * m.shear_modulus() > 0.0))
    bad("bulk modulus", m.lame_lambda() + 2.0 / 3.0 * m.shear_modulus(),
        "a positive bulk modulus (Poisson's ratio below 0.5)");
}

Error element_error(std::size_t e, const char* kind, const std::string& region, double volume) {
  return Error(fmt::format(
      "structure mesh: {} {} (0-based, {}) has volume {:.3g} m^3: it is {}; fix the mesh", kind, e,
      region, volume, volume < 0 ? "inverted (nodes in the wrong order)" : "degenerate"));
}

const std::vector<Face>& face_set(const Mesh& mesh, const std::string& name) {
  static const std::vector<Face> kNoFaces;
  const auto found = mesh.face_sets.find(name);
  return found == mesh.face_sets.end() ? kNoFaces : found->second;
}

}  // namespace

std::vector<Face> boundary_faces(const Mesh& mesh) {
  std::map<FaceKey, std::pair<Face, int>> count;
  auto add = [&](const Face& f) {
    auto [it, inserted] = count.try_emplace(face_key(f), f, 0);
    ++it->second.second;
  };
  for (const Hex8& h : mesh.hexes)
    for (const auto& fl : kHexFaces) add(Face{{h[fl[0]], h[fl[1]], h[fl[2]], h[fl[3]]}});
  for (const Tet4& t : mesh.tets)
    for (const auto& fl : kTetFaces) add(Face{{t[fl[0]], t[fl[1]], t[fl[2]], -1}});
  std::vector<Face> faces;
  for (const auto& [key, fc] : count)
    if (fc.second == 1) faces.push_back(fc.first);
  return faces;
}

FeSystem::FeSystem(Mesh mesh, Material lining, Material lifter_material, FeSettings settings)
    : mesh_(std::move(mesh)), settings_(settings) {
  material_[0] = lining;
  material_[1] = lifter_material;
  check_material(lining, "lining");
  const std::size_t nh = mesh_.hexes.size(), nt = mesh_.tets.size(), nn = mesh_.node_count();
  if (nh + nt == 0) throw Error("the structure mesh has no elements");
  if (mesh_.hex_region.size() != nh || mesh_.hex_lifter.size() != nh ||
      mesh_.tet_region.size() != nt || mesh_.tet_lifter.size() != nt)
    throw Error("the structure mesh has no region for some elements");
  bool has_lifter = false;
  for (Region r : mesh_.hex_region) has_lifter |= r == Region::lifter;
  for (Region r : mesh_.tet_region) has_lifter |= r == Region::lifter;
  if (has_lifter) check_material(lifter_material, "lifter");

  // Reference data, masses and the stable step.
  mass_.assign(nn, 0.0);
  material_of_.resize(nh + nt);
  if (settings_.hex == HexFormulation::reduced)
    hex_reduced_.resize(nh);
  else
    hex_full_.resize(nh);
  tet_.resize(nt);
  stable_dt_s_ = std::numeric_limits<double>::infinity();
  elem_length0_.assign(nh + nt, 0.0);
  elem_dt0_.assign(nh + nt, 0.0);
  set_up_hexahedra();
  set_up_tetrahedra();
  for (std::size_t n = 0; n < nn; ++n)
    if (!(mass_[n] > 0.0))
      throw Error(fmt::format("structure mesh: node {} belongs to no element; remove it", n));
  stable_dt_s_ *= settings_.dt_fraction;

  set_up_node_slots();
  set_up_fixed_nodes();
  set_up_periodic_ties();
  set_up_contact_surface();
  x_ = mesh_.nodes_m;
  v_.assign(nn, Vec3::Zero());
  a_.assign(nn, Vec3::Zero());
  f_int_.assign(nn, Vec3::Zero());
  applied_load_N.assign(nn, Vec3::Zero());
  elem_F_.assign(nh + nt, Mat3::Identity());
  elem_P_.assign(nh + nt, Mat3::Zero());
  elem_det_.assign(nh + nt, 1.0);
  elem_strain_J_.assign(nh + nt, 0.0);
  elem_hourglass_J_.assign(nh + nt, 0.0);
  elem_damping_W_.assign(nh + nt, 0.0);
  vm_peak_.assign(nh + nt, 0.0);
  sync_surface();
}

// Reference data, lumped masses and the stable step of each hexahedron.
void FeSystem::set_up_hexahedra() {
  const std::size_t nh = mesh_.hexes.size(), nn = mesh_.node_count();
  for (std::size_t e = 0; e < nh; ++e) {
    std::array<Vec3, 8> X;
    for (int a = 0; a < 8; ++a) {
      const Index n = mesh_.hexes[e][a];
      if (n < 0 || static_cast<std::size_t>(n) >= nn)
        throw Error(fmt::format("structure mesh: hexahedron {} refers to node {} of {}", e, n, nn));
      X[a] = mesh_.nodes_m[n];
    }
    material_of_[e] = mesh_.hex_region[e] == Region::lining ? 0 : 1;
    const Material& mat = material_[material_of_[e]];
    const HexFull full = hex_full_reference(X);
    for (double w : full.weight_m3)
      if (!(w > 0.0)) throw element_error(e, "hexahedron", region_text(e), full.volume_m3);
    if (settings_.hex == HexFormulation::reduced)
      hex_reduced_[e] = hex_reduced_reference(X);
    else
      hex_full_[e] = full;
    const std::array<double, 8> m = hex_lumped_mass_kg(X, mat.density_kg_m3);
    for (int a = 0; a < 8; ++a) mass_[mesh_.hexes[e][a]] += m[a];
    const std::vector<Vec3> Xv(X.begin(), X.end());
    const std::vector<double> mv(m.begin(), m.end());
    const HexReduced reduced =
        settings_.hex == HexFormulation::reduced ? hex_reduced_[e] : HexReduced{};
    const double omega = element_max_frequency_rad_s(
        Xv, mv, [&](const std::vector<Vec3>& xs, std::vector<Vec3>& fs) {
          std::array<Vec3, 8> xa, va, fa;
          for (int a = 0; a < 8; ++a) {
            xa[a] = xs[a];
            va[a].setZero();
          }
          if (settings_.hex == HexFormulation::reduced)
            hex_reduced_forces(reduced, mat, ElementDamping{}, settings_.hourglass, xa, va, fa);
          else
            hex_full_forces(full, mat, ElementDamping{}, xa, va, fa);
          for (int a = 0; a < 8; ++a) fs[a] = fa[a];
        });
    const double dt = element_stable_dt_s(omega, settings_.damping);
    elem_length0_[e] = hex_characteristic_length_m(X);
    elem_dt0_[e] = dt;
    if (dt < stable_dt_s_) {
      stable_dt_s_ = dt;
      critical_element_ = static_cast<int>(e);
    }
  }
}

// Reference data, lumped masses and the stable step of each tetrahedron.
void FeSystem::set_up_tetrahedra() {
  const std::size_t nh = mesh_.hexes.size(), nt = mesh_.tets.size(), nn = mesh_.node_count();
  for (std::size_t e = 0; e < nt; ++e) {
    std::array<Vec3, 4> X;
    for (int a = 0; a < 4; ++a) {
      const Index n = mesh_.tets[e][a];
      if (n < 0 || static_cast<std::size_t>(n) >= nn)
        throw Error(
            fmt::format("structure mesh: tetrahedron {} refers to node {} of {}", e, n, nn));
      X[a] = mesh_.nodes_m[n];
    }
    material_of_[nh + e] = mesh_.tet_region[e] == Region::lining ? 0 : 1;
    const Material& mat = material_[material_of_[nh + e]];
    tet_[e] = tet_reference(X);
    if (!(tet_[e].volume_m3 > 0.0))
      throw element_error(nh + e, "tetrahedron", region_text(nh + e), tet_[e].volume_m3);
    for (int a = 0; a < 4; ++a)
      mass_[mesh_.tets[e][a]] += 0.25 * mat.density_kg_m3 * tet_[e].volume_m3;
    const std::vector<Vec3> Xv(X.begin(), X.end());
    const std::vector<double> mv(4, 0.25 * mat.density_kg_m3 * tet_[e].volume_m3);
    const Tet& ref = tet_[e];
    const double omega = element_max_frequency_rad_s(
        Xv, mv, [&](const std::vector<Vec3>& xs, std::vector<Vec3>& fs) {
          std::array<Vec3, 4> xa, va, fa;
          for (int a = 0; a < 4; ++a) {
            xa[a] = xs[a];
            va[a].setZero();
          }
          tet_forces(ref, mat, ElementDamping{}, xa, va, fa);
          for (int a = 0; a < 4; ++a) fs[a] = fa[a];
        });
    const double dt = element_stable_dt_s(omega, settings_.damping);
    elem_length0_[nh + e] = tet_characteristic_length_m(X);
    elem_dt0_[nh + e] = dt;
    if (dt < stable_dt_s_) {
      stable_dt_s_ = dt;
      critical_element_ = static_cast<int>(nh + e);
    }
  }
}

void FeSystem::set_up_node_slots() {
  const std::size_t nh = mesh_.hexes.size(), nt = mesh_.tets.size(), nn = mesh_.node_count();
  // Node -> slot lists.
  const std::size_t slots = 8 * nh + 4 * nt;
  slot_force_.assign(slots, Vec3::Zero());
  node_slot_start_.assign(nn + 1, 0);
  for (const Hex8& h : mesh_.hexes)
    for (Index n : h) ++node_slot_start_[n + 1];
  for (const Tet4& t : mesh_.tets)
    for (Index n : t) ++node_slot_start_[n + 1];
  for (std::size_t n = 0; n < nn; ++n) node_slot_start_[n + 1] += node_slot_start_[n];
  node_slots_.resize(slots);
  std::vector<Index> fill(node_slot_start_.begin(), node_slot_start_.end() - 1);
  for (std::size_t e = 0; e < nh; ++e)
    for (int a = 0; a < 8; ++a)
      node_slots_[fill[mesh_.hexes[e][a]]++] = static_cast<Index>(8 * e + a);
  for (std::size_t e = 0; e < nt; ++e)
    for (int a = 0; a < 4; ++a)
      node_slots_[fill[mesh_.tets[e][a]]++] = static_cast<Index>(8 * nh + 4 * e + a);
}

void FeSystem::set_up_fixed_nodes() {
  const std::size_t nn = mesh_.node_count();
  // The driven nodes (none for a free body).
  driven_.assign(nn, 0);
  const std::vector<Face>& driven_faces = face_set(mesh_, kDrivenSet);
  for (const Face& f : driven_faces)
    for (Index n : f.nodes)
      if (n >= 0) driven_[n] = 1;
  for (std::size_t n = 0; n < nn; ++n)
    if (driven_[n]) driven_nodes_.push_back(static_cast<Index>(n));
  // Nodes on a symmetry plane normal to the axis keep their axial coordinate.
  axial_fixed_.assign(nn, 0);
  const std::vector<Face>& symmetry_faces = face_set(mesh_, kAxialSymmetrySet);
  for (const Face& f : symmetry_faces) {
    const double z = mesh_.nodes_m[f.nodes[0]][2];
    for (Index n : f.nodes) {
      if (n < 0) continue;
      if (std::abs(mesh_.nodes_m[n][2] - z) > 1e-9 * (1.0 + std::abs(z)))
        throw Error(
            fmt::format("the structure mesh's face set \"{}\" has a face off a plane "
                        "normal to the axis (node {} at z = {} m, node {} at z = {} m): "
                        "a symmetry plane must be z = const",
                        kAxialSymmetrySet, f.nodes[0], z, n, mesh_.nodes_m[n][2]));
      axial_fixed_[n] = 1;
    }
  }
}

// Periodic along z: every node on z = 0 meets the node at its x, y on z = L (to 1e-9 of the
// mesh's size), and no node lies beyond the period.
void FeSystem::set_up_periodic_ties() {
  const std::size_t nn = mesh_.node_count();
  tie_.assign(nn, -1);
  const double L = settings_.period_z_m;
  if (!(L > 0.0)) return;
  double size = 0.0;
  for (const Vec3& x : mesh_.nodes_m) size = std::max(size, x.cwiseAbs().maxCoeff());
  const double tol = 1e-9 * std::max(size, L);
  std::vector<Index> low, high;
  for (std::size_t n = 0; n < nn; ++n) {
    const double z = mesh_.nodes_m[n][2];
    if (z < -tol || z > L + tol)
      throw Error(
          fmt::format("the structure mesh is not one period along z: node {} lies at "
                      "z = {} m, outside [0, {}] m",
                      n, z, L));
    if (std::abs(z) <= tol) low.push_back(static_cast<Index>(n));
    if (std::abs(z - L) <= tol) high.push_back(static_cast<Index>(n));
  }
  // Partners by their x, y: sorted, then matched in order.
  auto by_xy = [&](Index a, Index b) {
    const Vec3 &p = mesh_.nodes_m[a], &q = mesh_.nodes_m[b];
    if (std::abs(p[0] - q[0]) > tol) return p[0] < q[0];
    return p[1] < q[1] - tol;
  };
  std::sort(low.begin(), low.end(), by_xy);
  std::sort(high.begin(), high.end(), by_xy);
  const std::size_t pairs = std::min(low.size(), high.size());
  for (std::size_t k = 0; k <= pairs; ++k) {
    const bool matched =
        k < pairs && (mesh_.nodes_m[low[k]] - mesh_.nodes_m[high[k]]).head<2>().norm() <= tol;
    if (matched) {
      if (driven_[low[k]] != driven_[high[k]])
        throw Error(
            fmt::format("the structure mesh is not periodic along z: node {} is driven "
                        "and its partner {} on the other end is not",
                        driven_[low[k]] ? low[k] : high[k], driven_[low[k]] ? high[k] : low[k]));
      tie_[low[k]] = high[k];
      tie_[high[k]] = low[k];
      continue;
    }
    if (k == pairs && low.size() == high.size()) break;
    const Index n = k < low.size() ? low[k] : high[k];
    const Vec3& x = mesh_.nodes_m[n];
    throw Error(
        fmt::format("the structure mesh is not periodic along z: node {} at ({:.6g}, "
                    "{:.6g}, {:.6g}) m has no partner at the same x, y on the other end "
                    "(z = 0 has {} nodes, z = {} m has {})",
                    n, x[0], x[1], x[2], low.size(), L, high.size()));
  }
}

void FeSystem::set_up_contact_surface() {
  // The contact surface: the named set, or the free boundary less the driven faces.
  const std::size_t nh = mesh_.hexes.size(), nt = mesh_.tets.size(), nn = mesh_.node_count();
  const std::vector<Face>& driven_faces = face_set(mesh_, kDrivenSet);
  const std::vector<Face>& symmetry_faces = face_set(mesh_, kAxialSymmetrySet);
  std::vector<Face> faces;
  const auto contact_set = mesh_.face_sets.find(kContactSet);
  if (contact_set != mesh_.face_sets.end()) {
    faces = contact_set->second;
  } else {
    std::map<FaceKey, int> driven_keys;
    for (const Face& f : driven_faces) driven_keys[face_key(f)] = 1;
    for (const Face& f : symmetry_faces) driven_keys[face_key(f)] = 1;  // cut planes: no wall
    for (const Face& f : boundary_faces(mesh_))
      if (!driven_keys.count(face_key(f))) faces.push_back(f);
  }
  surface_.name = "structure";
  // Which region each contact face belongs to (its element's), for the contact laws per material.
  std::map<FaceKey, Region> face_region;
  {
    std::map<FaceKey, int> wanted;
    for (const Face& f : faces) wanted[face_key(f)] = 1;
    auto note = [&](const Face& f, Region r) {
      const FaceKey k = face_key(f);
      if (wanted.count(k)) face_region[k] = r;
    };
    for (std::size_t e = 0; e < nh; ++e)
      for (const auto& fl : kHexFaces) {
        const Hex8& h = mesh_.hexes[e];
        note(Face{{h[fl[0]], h[fl[1]], h[fl[2]], h[fl[3]]}}, mesh_.hex_region[e]);
      }
    for (std::size_t e = 0; e < nt; ++e)
      for (const auto& fl : kTetFaces) {
        const Tet4& t = mesh_.tets[e];
        note(Face{{t[fl[0]], t[fl[1]], t[fl[2]], -1}}, mesh_.tet_region[e]);
      }
  }
  std::vector<Index> local(nn, -1);
  for (const Face& f : faces) {
    const auto found = face_region.find(face_key(f));
    const Region region = found == face_region.end() ? Region::lining : found->second;
    std::array<Index, 4> l{-1, -1, -1, -1};
    for (int c = 0; c < (f.is_triangle() ? 3 : 4); ++c) {
      const Index n = f.nodes[c];
      if (local[n] < 0) {
        local[n] = static_cast<Index>(surface_node_.size());
        surface_node_.push_back(n);
      }
      l[c] = local[n];
    }
    surface_.triangles.push_back({l[0], l[1], l[2]});
    surface_region_.push_back(region);
    if (!f.is_triangle()) {
      surface_.triangles.push_back({l[0], l[2], l[3]});
      surface_region_.push_back(region);
    }
  }
}

}  // namespace millsim::fem
