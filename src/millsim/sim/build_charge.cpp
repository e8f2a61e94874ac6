#include "millsim/sim/simulation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/core/wall_clock.hpp"
#include "millsim/geometry/stl.hpp"
#include "millsim/sim/charge.hpp"
#include "millsim/sim/limits.hpp"

namespace millsim::sim {

namespace {

// All wall meshes of the scenario in the mill's body frame.
std::vector<geometry::TriangleMesh> wall_meshes(const Scenario& s) {
  std::vector<geometry::TriangleMesh> walls;
  geometry::DrumSpec spec = s.drum;
  if (!s.liner_stl.empty() || s.structure.fe) spec.lifters.count = 0;
  geometry::MillMeshes m;
  try {
    m = geometry::build_drum(spec);
  } catch (const InputError& e) {
    // The mesher names DrumSpec fields; the user knows the scenario keys.
    std::string key = e.key() == "max_facet_angle_deg" ? "facet_angle_deg" : e.key();
    throw InputError("mill." + key, e.value(), e.expected());
  }
  if (s.structure.fe) {
    // The FE structure is the shell and lifters (coupling/dem_fem); only the end walls are rigid.
  } else if (!s.liner_stl.empty()) {
    geometry::TriangleMesh liner = geometry::read_stl(s.liner_stl, s.liner_stl_unit_m);
    liner.name = "liner";
    walls.push_back(std::move(liner));
  } else {
    m.shell.name = "shell";
    walls.push_back(std::move(m.shell));
    if (!m.lifters.triangles.empty()) {
      m.lifters.name = "lifters";
      walls.push_back(std::move(m.lifters));
    }
  }
  if (!m.end_walls.triangles.empty()) {
    m.end_walls.name = "end_walls";
    walls.push_back(std::move(m.end_walls));
  }
  return walls;
}

// The walls of wall_meshes() the balls meet as exact shapes: the parametric shell, r = R over
// [0, L], and the end walls, z = 0 and z = L (normals into the mill).
std::vector<dem::ExactSurface> exact_walls(const Scenario& s,
                                           const std::vector<geometry::TriangleMesh>& walls) {
  std::vector<dem::ExactSurface> exact;
  if (!s.exact_walls) return exact;
  const double R = s.mill_radius_m(), L = s.drum.length_m;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    dem::ExactSurface e;
    e.surface = static_cast<Index>(w);
    e.radius_m = R;
    if (walls[w].name == "shell") {
      e.shape = dem::ExactShape::cylinder_inside;
      e.z_min_m = 0.0;
      e.z_max_m = L;
      exact.push_back(e);
    } else if (walls[w].name == "end_walls") {
      e.shape = dem::ExactShape::plane;
      e.normal = Vec3::UnitZ();
      e.offset_m = 0.0;
      exact.push_back(e);
      e.normal = -Vec3::UnitZ();
      e.offset_m = -L;
      exact.push_back(e);
    }
  }
  return exact;
}

// The small-strain moduli of an FE material as the contact laws see them.
dem::Material contact_material(const fem::Material& m, const char* name) {
  dem::Material c;
  c.name = name;
  const double mu = m.shear_modulus(), lambda = m.lame_lambda();
  c.poisson_ratio = lambda / (2.0 * (lambda + mu));
  c.youngs_modulus_Pa = 2.0 * mu * (1.0 + c.poisson_ratio);
  c.density_kg_m3 = m.density_kg_m3;
  return c;
}

}  // namespace

void Simulation::build_coupling() {
  const Scenario& s = scenario_;
  std::vector<std::uint8_t> triangle_law;
  for (fem::Region r : fe_->surface_regions())
    triangle_law.push_back(r == fem::Region::lining ? 0 : 1);
  double max_radius = 0.0;
  for (double r : dem_->balls().radius_m) max_radius = std::max(max_radius, r);
  coupling::DemFemSettings cs;
  cs.merge_angle_deg = s.wall_merge_angle_deg;
  cs.max_overlap_fraction = s.max_overlap_fraction;
  cs.wear = s.wear;
  contact_ = std::make_unique<coupling::DemFemContact>(fe_laws_, std::move(triangle_law),
                                                       fe_->contact_surface(), dem_->balls().size(),
                                                       max_radius, cs);
  info_.coupled = true;
  const int threads = s.threads > 0 ? s.threads : thread_count();
  info_.estimated_wall_time_s += static_cast<double>(info_.steps) *
                                 static_cast<double>(info_.balls) *
                                 kEstimatedSecondsPerCoupledBallStep / std::max(1, threads);
}

void Simulation::build_dem() {
  const Scenario& s = scenario_;
  std::vector<geometry::TriangleMesh> walls = wall_meshes(s);
  const std::vector<double> diameters = ball_diameters(s);
  const WallClock::time_point placing = WallClock::now();
  info_.placement = placement_for(s, diameters) == Placement::layers ? "layers" : "lattice";
  dem::Balls balls = place_charge(s, diameters);
  info_.placement_wall_s = seconds_since(placing);

  // Reference impact speed and the contact laws of the two pairs.
  const double R = s.mill_radius_m();
  const double v_ref = s.reference_speed_m_s.value_or(
      s.omega_rad_s() * R + std::sqrt(2.0 * kStandardGravity_m_s2 * s.drum.inner_diameter_m));
  const double d_min = *std::min_element(diameters.begin(), diameters.end());
  const double r_min = 0.5 * d_min;
  const double m_min = s.ball_material.density_kg_m3 * kPi / 6.0 * d_min * d_min * d_min;
  dem::PairLaw hertz_bb =
      dem::make_pair_law(dem::NormalLaw::hertz, s.rolling_law, s.ball_material, s.ball_material,
                         s.ball_ball, 0.0, s.tangential_damping);
  const double tc_hertz_bb = dem::contact_time_s(hertz_bb, 0.5 * r_min, 0.5 * m_min, v_ref);
  double k_linear = 0.0;
  if (s.normal_law == dem::NormalLaw::linear)
    k_linear =
        s.linear_stiffness_N_m.value_or(0.5 * m_min * kPi * kPi / (tc_hertz_bb * tc_hertz_bb));
  const dem::PairLaw bb =
      dem::make_pair_law(s.normal_law, s.rolling_law, s.ball_material, s.ball_material, s.ball_ball,
                         k_linear, s.tangential_damping);
  const dem::PairLaw bw =
      dem::make_pair_law(s.normal_law, s.rolling_law, s.ball_material, s.liner_material,
                         s.ball_liner, k_linear, s.tangential_damping);
  double tc = std::min(dem::contact_time_s(bb, 0.5 * r_min, 0.5 * m_min, v_ref),
                       dem::contact_time_s(bw, r_min, m_min, v_ref));
  if (s.structure.fe) {
    // Balls on the FE lining and lifters: the liner pair's restitution and friction with the
    // structure's own moduli.
    fe_laws_.clear();
    for (const auto& [m, name] :
         {std::pair{&s.structure.lining, "lining"}, std::pair{&s.structure.lifters, "lifters"}}) {
      fe_laws_.push_back(dem::make_pair_law(s.normal_law, s.rolling_law, s.ball_material,
                                            contact_material(*m, name), s.ball_liner, k_linear,
                                            s.tangential_damping));
      tc = std::min(tc, dem::contact_time_s(fe_laws_.back(), r_min, m_min, v_ref));
    }
  }
  const double dt = s.dt_s.value_or(s.dt_fraction * tc);
  check_time_step(s, tc, dt);  // stability for t_c, sampling interval, run.max_steps

  dem::DemSettings settings;
  settings.dt_s = dt;
  settings.wall_merge_angle_deg = s.wall_merge_angle_deg;
  settings.exact_surfaces = exact_walls(s, walls);
  settings.max_overlap_fraction = s.max_overlap_fraction;
  // The pulp and FE couplings keep per-ball state by storage index: the balls stay in order there.
  settings.spatial_order = s.spatial_ball_order && !s.structure.fe && !s.pulp.enabled;
  settings.wear = s.wear;
  Vec3 lo(-R, -R, 0.0), hi(R, R, s.drum.length_m);
  double wall_radius = 0.0;
  double wall_z_min = std::numeric_limits<double>::infinity(), wall_z_max = -wall_z_min;
  for (const auto& w : walls)
    for (const Vec3& p : w.nodes_m) {
      // The domain must hold the mill at any rotation: use the radius in the cross-section.
      const double r = std::hypot(p.x(), p.y());
      lo = lo.cwiseMin(Vec3(-r, -r, p.z()));
      hi = hi.cwiseMax(Vec3(r, r, p.z()));
      wall_radius = std::max(wall_radius, r);
      wall_z_min = std::min(wall_z_min, p.z());
      wall_z_max = std::max(wall_z_max, p.z());
    }
  // Every ball starts inside the walls: one outside them later has passed through a wall.
  settings.containment_radius_m = wall_radius;
  settings.containment_z_min_m = wall_z_min;
  settings.containment_z_max_m = wall_z_max;
  const double margin =
      0.05 * (hi - lo).maxCoeff() + *std::max_element(diameters.begin(), diameters.end());
  settings.domain_lower_m = lo - Vec3::Constant(margin);
  settings.domain_upper_m = hi + Vec3::Constant(margin);
  if (s.drum.periodic) {
    // The slice is the period: the domain along z is exactly [0, L).
    settings.period_z_m = s.drum.length_m;
    settings.domain_lower_m.z() = 0.0;
    settings.domain_upper_m.z() = s.drum.length_m;
  }

  info_.balls = balls.size();
  for (double m : balls.mass_kg) info_.ball_mass_kg += m;
  info_.diameter_min_m = d_min;
  info_.diameter_max_m = *std::max_element(diameters.begin(), diameters.end());
  double sum_d = 0.0, v_balls = 0.0;
  for (double d : diameters) {
    sum_d += d;
    v_balls += kPi / 6.0 * d * d * d;
  }
  info_.diameter_mean_m = sum_d / static_cast<double>(diameters.size());
  info_.filling_fraction =
      v_balls / ((1.0 - s.charge.bed_porosity) * kPi * R * R * s.drum.length_m);
  info_.contact_time_s = tc;
  info_.reference_speed_m_s = v_ref;
  info_.dt_s = dt;
  info_.steps = static_cast<long long>(std::ceil(s.end_time_s / dt - 1e-9));
  for (const auto& w : walls) info_.wall_triangles += w.triangles.size();
  const int threads = s.threads > 0 ? s.threads : thread_count();
  info_.estimated_wall_time_s = static_cast<double>(info_.steps) *
                                static_cast<double>(info_.balls) * kEstimatedSecondsPerBallStep /
                                std::max(1, threads);

  initial_z_m_.clear();
  for (const Vec3& p : balls.position_m) initial_z_m_.push_back(p.z());
  dem_ = std::make_unique<dem::DemSystem>(std::move(balls), bb, bw, std::move(walls), settings);
  // Over several ranks: slabs of equal length along the axis (docs/parallel.md).
  if (comm_->size() > 1)
    dem_->distribute(*comm_, Slabs::uniform(0.0, s.drum.length_m, comm_->size(), s.drum.periodic));
}

}  // namespace millsim::sim
