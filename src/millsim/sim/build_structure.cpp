#include "millsim/sim/simulation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/fem/gmsh.hpp"
#include "millsim/sim/scheduler.hpp"

namespace millsim::sim {

double Simulation::structure_halo_m() const {
  // A rank holds, besides the nodes it owns, those within reach of its slab: of a ball it owns
  // touching the surface (the DEM halo) and of the pulp near its fluid (the SPH ghost reach),
  // widened by the largest axial extent of a surface triangle (a triangle touched near the slab
  // may reach that much farther).
  const geometry::Surface& surface = fe_->contact_surface();
  double extent = 0.0;
  for (const auto& t : surface.triangles) {
    double lo = surface.nodes_m[t[0]].z(), hi = lo;
    for (Index k : t) {
      lo = std::min(lo, surface.nodes_m[k].z());
      hi = std::max(hi, surface.nodes_m[k].z());
    }
    extent = std::max(extent, hi - lo);
  }
  double reach = dem_ ? dem_->halo_m() : 0.0;
  if (pulp_) reach = std::max(reach, pulp_->system().halo_m());
  return reach + extent;
}

void Simulation::spread_structure() {
  // Slabs along the axis, as the balls' and the pulp's.
  fe_->distribute(*comm_, Slabs::uniform(0.0, scenario_.drum.length_m, comm_->size()),
                  /*axis=*/2, structure_halo_m());
  if (contact_) contact_->distribute(*comm_);
}

void Simulation::build_structure() {
  const Scenario& s = scenario_;
  const StructureSpec& st = s.structure;
  fem::Mesh mesh;
  if (st.mesh_file.empty()) {
    try {
      mesh = fem::build_lining_mesh(s.drum, st.generated);
    } catch (const InputError& e) {
      const std::string key = e.key() == "thickness_m"           ? "structure.lining_thickness_m"
                              : e.key() == "element_size_m"      ? "structure.element_size_m"
                              : e.key() == "max_facet_angle_deg" ? "mill.facet_angle_deg"
                                                                 : "mill." + e.key();
      throw InputError(key, e.value(), e.expected());
    }
  } else {
    mesh = fem::read_gmsh(st.mesh_file, st.mesh_unit_m);
  }
  const auto driven = mesh.face_sets.find(fem::kDrivenSet);
  if (driven == mesh.face_sets.end() || driven->second.empty())
    throw Error(
        "the structure mesh has no driven surface (the faces bolted to the shell): name "
        "them with the physical group \"driven\"");
  fem::FeSettings settings = st.settings;
  // On a periodic slice the lining's two ends are one: their nodes are tied.
  if (s.drum.periodic) settings.period_z_m = s.drum.length_m;
  try {
    fe_ = std::make_unique<fem::FeSystem>(std::move(mesh), st.lining, st.lifters, settings);
  } catch (const Error& e) {
    if (!s.drum.periodic || st.mesh_file.empty()) throw;
    throw InputError("structure.mesh_file", "\"" + st.mesh_file.string() + "\"",
                     fmt::format("a mesh one period of mill.length_m = {} m long, its ends "
                                 "matching node for node, on a periodic slice ({})",
                                 s.drum.length_m, e.what()));
  }
  fem::FeSystem& fe = *fe_;

  // Probes: three on a generated mesh, then the user's.
  const double R = s.mill_radius_m(), L = s.drum.length_m;
  const double first = s.drum.lifters.first_angle_deg * kRadPerDeg;
  auto at = [&](double r, double angle) {
    return Vec3(r * std::cos(angle), r * std::sin(angle), 0.5 * L);
  };
  if (st.mesh_file.empty()) {
    // On the lining's inner surface (r = R): the outer surface is driven, its motion prescribed.
    if (s.drum.lifters.count > 0) {
      probes_.push_back({"lifter0_top", at(R - s.drum.lifters.height_m, first)});
      probes_.push_back({"lining_under_lifter0", at(R, first)});
      probes_.push_back({"lining_between_lifters", at(R, first + kPi / s.drum.lifters.count)});
    } else {
      probes_.push_back({"lining_top", at(R, 0.5 * kPi)});
    }
  }
  for (std::size_t i = 0; i < st.probe_points_m.size(); ++i)
    probes_.push_back({fmt::format("p{}", i), st.probe_points_m[i]});
  for (Probe& p : probes_) {
    const fem::FeSystem::Location loc = fe.locate(p.point_m);
    p.element = loc.element;
    p.node = loc.node;
  }

  const double dt_fe = fe.stable_dt_s();
  info_.fe_elements = fe.element_count();
  info_.fe_nodes = fe.node_count();
  info_.fe_mass_kg = fe.total_mass_kg();
  if (dem_ && s.structure.lockstep && dt_fe < info_.dt_s) {
    // Lock-step: the balls take the structure's step, one each.
    info_.dt_s = dt_fe;
    info_.steps = static_cast<long long>(std::ceil(s.end_time_s / dt_fe - 1e-9));
    dem_->set_dt(dt_fe);
    fe_substeps_ = 1;
    info_.fe_dt_s = dt_fe;
    info_.lockstep = true;
    info_.estimated_wall_time_s = static_cast<double>(info_.steps) *
                                  static_cast<double>(info_.balls) * kEstimatedSecondsPerBallStep /
                                  std::max(1, s.threads > 0 ? s.threads : thread_count());
    if (info_.steps > s.max_steps)
      throw InputError("run.max_steps", fmt::format("{}", s.max_steps),
                       fmt::format("at least {} steps: run.end_time_s = {} s at the structure's "
                                   "step of {:.3g} s in lock-step; use structure.coupling_stepping "
                                   "= \"multirate\" or raise run.max_steps",
                                   info_.steps, s.end_time_s, dt_fe));
  } else if (dem_) {
    // The structure sub-steps within each DEM step (multi-rate, docs/architecture.md sec. 3).
    fe_substeps_ = substeps_within(info_.dt_s, dt_fe);
    info_.fe_dt_s = info_.dt_s / fe_substeps_;
  } else {
    fe_substeps_ = 1;
    info_.fe_dt_s = dt_fe;
    info_.dt_s = dt_fe;
    info_.steps = static_cast<long long>(std::ceil(s.end_time_s / dt_fe - 1e-9));
    if (info_.steps > s.max_steps)
      throw InputError(
          "run.max_steps", fmt::format("{}", s.max_steps),
          fmt::format("at least {} steps: run.end_time_s = {} s at the structure's step of {:.3g} "
                      "s; coarsen the mesh (structure.element_size_m) or raise run.max_steps",
                      info_.steps, s.end_time_s, dt_fe));
  }
  info_.fe_substeps = fe_substeps_;
  const int threads = s.threads > 0 ? s.threads : thread_count();
  info_.estimated_wall_time_s += static_cast<double>(info_.steps) * fe_substeps_ *
                                 static_cast<double>(info_.fe_elements) *
                                 kEstimatedSecondsPerElementStep / std::max(1, threads);
}

}  // namespace millsim::sim
