#include "millsim/sim/simulation.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "millsim/analysis/charge_shape.hpp"
#include "millsim/analysis/impact_histogram.hpp"
#include "millsim/analysis/spectrum.hpp"
#include "millsim/analysis/torque_meter.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/core/rotation.hpp"
#include "millsim/fem/gmsh.hpp"
#include "millsim/geometry/stl.hpp"
#include "millsim/io/csv.hpp"
#include "millsim/io/files.hpp"
#include "millsim/io/impact_csv.hpp"
#include "millsim/io/json_file.hpp"
#include "millsim/io/spectra_csv.hpp"
#include "millsim/io/torque_csv.hpp"
#include "millsim/io/vtk.hpp"
#include "millsim/parallel/mpi.hpp"
#include "millsim/sim/charge.hpp"
#include "millsim/sim/dem_fem_stepper.hpp"
#include "millsim/sim/limits.hpp"
#include "millsim/sim/power_reference.hpp"
#include "millsim/sim/summary_keys.hpp"

namespace millsim::sim {

namespace {

// Simulated time between checks that the pulp is inside the mill (PulpModel::check_contained).
constexpr double kContainmentInterval_s = 0.01;

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  if (s >= 3600) return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
  if (s >= 60) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}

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

}  // namespace

Simulation::Simulation(Scenario scenario)
    : scenario_(std::move(scenario)), comm_(&parallel::world()) {
  const Scenario& s = scenario_;
  drive_ = DriveProfile{s.omega_rad_s(), s.drive.start_time_s, s.drive.ramp_time_s};
  info_.critical_speed_rpm = s.drive.critical_speed_rpm;
  info_.speed_rpm = s.drive.speed_rpm;
  if (s.charge_enabled) build_dem();
  if (s.structure.fe) build_structure();
  if (dem_ && fe_) build_coupling();
  if (s.pulp.enabled) build_pulp();
  if (fe_ && comm_->size() > 1) spread_structure();
}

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

std::unique_ptr<PulpModel> Simulation::new_pulp() const {
  // Over the FE structure the pulp is built on its reference configuration, so that a resumed
  // run builds the same boundary particles as the run it continues.
  std::optional<geometry::Surface> lining;
  if (fe_) lining = fe_->reference_contact_surface();
  // Over ranks every rank builds the whole pulp around all balls (the same on each), then keeps
  // its slab of it (spread_pulp).
  const dem::Balls all = dem_ && dem_->distributed() ? dem_->gather_balls(-1) : dem::Balls{};
  const dem::Balls* balls = dem_ ? (dem_->distributed() ? &all : &dem_->balls()) : nullptr;
  return std::make_unique<PulpModel>(scenario_, drive_.omega_rad_s, balls,
                                     lining ? &*lining : nullptr);
}

void Simulation::spread_pulp() {
  if (comm_->size() > 1)
    pulp_->mutable_system().distribute(
        *comm_, Slabs::uniform(0.0, scenario_.drum.length_m, comm_->size()), /*axis=*/2);
}

void Simulation::build_pulp_info() {
  const Scenario& s = scenario_;
  pulp_ = new_pulp();
  const sph::SphSystem& sys = pulp_->system();
  info_.pulp_particles = sys.fluid().size();
  info_.pulp_wall_particles = sys.walls().size();
  pulp_initial_z_m_.clear();
  for (const Vec3& p : sys.fluid().position_m) pulp_initial_z_m_.push_back(p.z());
  info_.pulp_mass_kg = sys.total_mass_kg();
  info_.pulp_volume_m3 =
      static_cast<double>(info_.pulp_particles) * sys.settings().particle_volume();
  info_.pulp_free_volume_m3 = pulp_->free_volume_m3();
  info_.pulp_dp_m = sys.settings().dp_m;
  info_.pulp_c0_m_s = sys.settings().eos.c0_m_s;
  info_.pulp_h_m = sys.settings().h_m();
  info_.pulp_dt_s = pulp_->dt_s();
  info_.pulp_ball_resolution = pulp_->ball_resolution();
  if (dem_) {
    // The wet mill: n DEM steps per SPH step, the SPH step the largest multiple of the DEM's
    // within its own stable step; the run steps at the DEM's step.
    const double dt = dem_->dt_s();
    pulp_dem_steps_ = std::max(1, static_cast<int>(std::floor(pulp_->dt_s() / dt * (1.0 + 1e-12))));
    info_.pulp_dem_steps = pulp_dem_steps_;
    info_.pulp_dt_s = pulp_dem_steps_ * dt;
    const int threads = s.threads > 0 ? s.threads : thread_count();
    info_.estimated_wall_time_s += static_cast<double>(info_.steps) / pulp_dem_steps_ *
                                   static_cast<double>(info_.pulp_particles) *
                                   kEstimatedSecondsPerPulpParticleStep / std::max(1, threads);
    return;
  }
  // The pulp alone (no balls, rigid mill): its step is the run's.
  info_.dt_s = pulp_->dt_s();
  info_.steps = static_cast<long long>(std::ceil(s.end_time_s / info_.dt_s - 1e-9));
  if (info_.steps > s.max_steps)
    throw InputError("run.end_time_s", fmt::format("{}", s.end_time_s),
                     fmt::format("a run of at most run.max_steps = {} steps: it needs {} pulp "
                                 "steps of {:.3g} s",
                                 s.max_steps, info_.steps, info_.dt_s));
  info_.estimated_wall_time_s = static_cast<double>(info_.steps) *
                                static_cast<double>(info_.pulp_particles) *
                                kEstimatedSecondsPerPulpParticleStep / std::max(1, thread_count());
}

void Simulation::build_pulp() {
  build_pulp_info();
  spread_pulp();
}

void Simulation::settle_charge_for_pulp(const RunOptions& options) {
  const Scenario& s = scenario_;
  dem::DemSystem& dem = *dem_;
  const long long steps = std::llround(s.pulp.charge_settle_time_s / dem.dt_s());
  if (steps > 0) {
    // With the FE structure the balls settle on the lining (DEM-FEM, the mill at rest).
    std::optional<DemFemStepper> on_structure;
    if (fe_) {
      fe_->initialise(0.0, 0.0);
      on_structure.emplace(dem, *fe_, *contact_, DriveProfile{0.0, 0.0, 0.0}, fe_substeps_);
      on_structure->initialise(0.0);
    } else {
      dem.set_wall_motion(0.0, 0.0);
      dem.initialise();
    }
    auto last = std::chrono::steady_clock::now();
    for (long long k = 1; k <= steps; ++k) {
      if (options.stop_requested && options.stop_requested->load()) break;
      if (on_structure)
        on_structure->step(static_cast<double>(k - 1) * dem.dt_s());
      else
        dem.step(0.0, 0.0);
      const auto now = std::chrono::steady_clock::now();
      if (options.progress &&
          (std::chrono::duration<double>(now - last).count() >= s.output.progress_interval_s ||
           k == steps)) {
        last = now;
        std::fprintf(stderr, "settling the charge before the pulp is filled in: %.3f / %.3f s\n",
                     static_cast<double>(k) * dem.dt_s(), s.pulp.charge_settle_time_s);
      }
    }
    // The settled charge is the run's initial state: its step count starts at 0.
    dem::DemState st = dem.state();
    st.steps = 0;
    dem.restore(std::move(st));
    if (fe_) {
      fem::FeState fs = fe_->state();
      fs.steps = 0;
      fs.time_s = 0.0;
      fe_->restore(std::move(fs));
      structure_settled_ = true;
    }
  }
  pulp_ = new_pulp();
  // The pulp's copy of the lining where the charge left it.
  if (fe_) pulp_->structure_coupling()->place_wall(fe_->contact_surface(), 0.0);
  if (pulp_->system().fluid().size() != info_.pulp_particles ||
      pulp_->system().walls().size() != info_.pulp_wall_particles)
    throw Error(
        fmt::format("the pulp around the settled charge has {} particles and {} boundary "
                    "particles, not the {} and {} of the set-up",
                    pulp_->system().fluid().size(), pulp_->system().walls().size(),
                    info_.pulp_particles, info_.pulp_wall_particles));
  spread_pulp();
}

namespace {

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
  dem::Balls balls = place_charge(s, diameters);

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
  settings.max_overlap_fraction = s.max_overlap_fraction;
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
  // Over several ranks: slabs of equal length along the axis (DESIGN.md §8).
  if (comm_->size() > 1)
    dem_->distribute(*comm_, Slabs::uniform(0.0, s.drum.length_m, comm_->size()));
}

SlabLoad Simulation::slab_load(int ranks) const {
  SlabLoad load;
  if (ranks < 1) return load;
  const Slabs slabs = Slabs::uniform(0.0, scenario_.drum.length_m, ranks);
  load.cuts_m = slabs.cuts_m();
  auto count = [&](const std::vector<double>& zs, double halo, std::vector<std::size_t>& own,
                   std::vector<std::size_t>& ghosts) {
    own.assign(static_cast<std::size_t>(ranks), 0);
    ghosts.assign(static_cast<std::size_t>(ranks), 0);
    for (const double z : zs) {
      const int owner = slabs.owner(z);
      ++own[static_cast<std::size_t>(owner)];
      for (int r = 0; r < ranks; ++r)
        if (r != owner && slabs.distance_m(r, z) < halo) ++ghosts[static_cast<std::size_t>(r)];
    }
  };
  if (dem_) {
    load.halo_m = dem_->halo_m();
    count(initial_z_m_, load.halo_m, load.balls, load.ghosts);
  }
  if (pulp_) {
    load.pulp_halo_m = pulp_->system().halo_m();
    count(pulp_initial_z_m_, load.pulp_halo_m, load.pulp, load.pulp_ghosts);
  }
  if (fe_) {
    const fem::Mesh& m = fe_->mesh();
    std::vector<double> centroid_z;
    for (std::size_t e = 0; e < fe_->element_count(); ++e) {
      int n = 0;
      const auto nodes = fe_->element_nodes(e, n);
      double z = 0.0;
      for (int a = 0; a < n; ++a) z += m.nodes_m[nodes[a]].z();
      centroid_z.push_back(z / n);
    }
    std::vector<std::size_t> unused;
    count(centroid_z, 0.0, load.elements, unused);
    std::vector<double> node_z;
    for (const Vec3& p : m.nodes_m) node_z.push_back(p.z());
    load.structure_halo_m = structure_halo_m();
    count(node_z, load.structure_halo_m, load.nodes, load.node_ghosts);
  }
  return load;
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
  fe_ = std::make_unique<fem::FeSystem>(std::move(mesh), st.lining, st.lifters, st.settings);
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
    // The structure sub-steps within each DEM step (multi-rate, DESIGN.md sec. 4).
    fe_substeps_ = std::max(1, static_cast<int>(std::ceil(info_.dt_s / dt_fe - 1e-9)));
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

Simulation::~Simulation() = default;

void Simulation::resume_from(Checkpoint checkpoint) {
  resume_ = std::move(checkpoint);
}

nlohmann::json Simulation::run(const RunOptions& options) {
  namespace fs = std::filesystem;
  const Scenario& s = scenario_;
  dem::DemSystem* dem = dem_.get();                   // null without balls
  fem::FeSystem* fe = fe_.get();                      // null for a rigid mill
  coupling::DemFemContact* contact = contact_.get();  // balls on the FE structure
  PulpModel* pulp = pulp_.get();                      // the pulp in the rigid mill
  std::optional<DemFemStepper> stepper;
  if (contact) stepper.emplace(*dem, *fe, *contact, drive_, fe_substeps_);
  const bool wet = pulp && dem;  // pulp and balls, coupled (SPH-DEM)
  if (wet && !resume_) settle_charge_for_pulp(options);
  pulp = pulp_.get();
  std::optional<SphDemStepper> wet_stepper;
  if (wet)
    wet_stepper.emplace(*dem, pulp_->mutable_system(), *pulp_->ball_coupling(), pulp_dem_steps_,
                        comm_);
  // The pulp on the FE structure (SPH-FEM): its kick joins the balls' load on the structure.
  coupling::SphFemCoupling* pulp_on_structure = pulp ? pulp->structure_coupling() : nullptr;
  // Over ranks each rank's share of the pulp's load on the structure goes to the nodes' owners.
  const std::function<void(std::vector<Vec3>&)> to_node_owners = [fe](std::vector<Vec3>& loads) {
    fe->gather_surface_loads(loads);
  };
  // Over several ranks every rank runs the same loop (the reductions are collective) and rank 0
  // writes the run's files; the others write theirs into a scratch folder removed at the end.
  const Comm& comm = *comm_;
  const bool spread = comm.size() > 1;
  const bool root = comm.rank() == 0;
  const fs::path out =
      root ? options.out_dir : options.out_dir / fmt::format(".rank{}", comm.rank());
  struct ScratchGuard {
    fs::path dir;
    ~ScratchGuard() {
      std::error_code e;
      if (!dir.empty()) fs::remove_all(dir, e);
    }
  } scratch{root ? fs::path() : out};
  std::error_code ec;
  fs::create_directories(out / "vtk", ec);
  if (ec)
    throw Error(fmt::format("cannot create the output folder {}: {}", out.string(), ec.message()));
  {
    std::FILE* probe = std::fopen((out / ".write_test").string().c_str(), "w");
    if (!probe || std::fputs("ok", probe) < 0 || std::fclose(probe) != 0)
      throw Error("the output folder " + out.string() + " is not writable");
    fs::remove(out / ".write_test", ec);
  }
  // A stale summary from an earlier run must not pass for this run's result, nor its checkpoints
  // for this run's.
  fs::remove(out / "summary.json", ec);
  if (!resume_) {
    // Each rank's own, in the run folder (docs/parallel.md).
    fs::remove(options.out_dir / checkpoint_file_name(comm.rank()), ec);
    fs::remove(options.out_dir / checkpoint_file_name(comm.rank(), true), ec);
  }
  io::write_file_atomic(out / "scenario.toml",
                        "# Every key of the run's scenario, defaults included (" +
                            s.source.string() + ")\n" + s.canonical_text);

  const auto wall_start = std::chrono::steady_clock::now();
  const double dt = info_.dt_s;
  const double dt_fe = fe ? dt / fe_substeps_ : 0.0;
  const long long total_steps = info_.steps;

  analysis::TorqueMeter meter(s.torque);
  analysis::ChargeShapeSettings shape_settings;
  shape_settings.mill_radius_m = s.mill_radius_m();
  shape_settings.rotation_sign = drive_.omega_rad_s >= 0 ? 1 : -1;
  analysis::ChargeShape shape(shape_settings);
  // Collision energy spectra: ball-ball, and balls on the liner (FE structure and rigid walls).
  analysis::ImpactHistogram impacts({"ball_ball", "ball_liner"});

  // Everything the loop carries that is not in a system: saved in checkpoints.
  const bool resuming = resume_.has_value();
  RunState rs;
  if (resuming) {
    Checkpoint& c = *resume_;
    if (dem && c.dem.steps != c.run.step)
      throw Error(fmt::format("the checkpoint is inconsistent: DEM step {} against run step {}",
                              c.dem.steps, c.run.step));
    if ((fe != nullptr) != c.has_structure)
      throw Error(fmt::format("the checkpoint {} an FE structure, the scenario {}",
                              c.has_structure ? "has" : "has no", fe ? "has one" : "has none"));
    if (fe && c.structure.steps != c.run.step * fe_substeps_)
      throw Error(
          fmt::format("the checkpoint is inconsistent: structure step {} against run step "
                      "{} with {} sub-steps",
                      c.structure.steps, c.run.step, fe_substeps_));
    rs = std::move(c.run);
    if (dem) dem->restore(std::move(c.dem));
    if (fe) fe->restore(std::move(c.structure));
    if ((pulp != nullptr) != c.has_pulp)
      throw Error(fmt::format("the checkpoint {} pulp, the scenario {}",
                              c.has_pulp ? "has" : "has no", pulp ? "has" : "has none"));
    if (pulp) pulp->mutable_system().restore(std::move(c.pulp));
    if (wet_stepper) {
      wet_stepper->restore_loads();
      pulp->ball_coupling()->set_work_on_balls_J(c.run.pulp_work_on_balls_J);
    }
    if (pulp_on_structure) {
      pulp_on_structure->restore({rs.pulp_structure_wall_m, rs.pulp_structure_wall_velocity_m_s,
                                  rs.pulp_structure_body_m, rs.pulp_structure_omega_rad_s,
                                  rs.pulp_work_on_structure_J});
      pulp_on_structure->gather(pulp->system(), to_node_owners);
    }
    if (contact != nullptr) {
      if (!c.has_contact)
        throw Error("the checkpoint has no DEM-FEM contact state for this coupled scenario");
      contact->restore(std::move(c.contact));
      stepper->restore_loads();
    }
    impacts.restore(std::move(c.impacts));
    meter.restore(std::move(c.torque));
    shape.restore(std::move(c.shape_occupancy), c.shape_snapshots);
    ++rs.restarts;
    resume_.reset();
  }

  const std::vector<std::string> torque_columns = {"time_s", "angle_deg", "torque_Nm"};
  std::vector<std::string> energy_columns = {"time_s",
                                             "drive_work_J",
                                             "kinetic_J",
                                             "potential_J",
                                             "elastic_J",
                                             "dissipated_normal_J",
                                             "dissipated_tangential_J",
                                             "dissipated_rolling_J",
                                             "balance_residual_J"};
  if (fe)
    for (const char* c : {"fe_kinetic_J", "fe_strain_J", "fe_hourglass_J", "fe_damping_J",
                          "fe_external_work_J", "fe_drive_work_J", "fe_balance_residual_J"})
      energy_columns.emplace_back(c);
  if (contact)
    for (const char* c : {"coupling_exchange_J", "total_balance_residual_J"})
      energy_columns.emplace_back(c);
  if (pulp)
    for (const char* c : {"pulp_kinetic_J", "pulp_potential_J", "pulp_internal_J",
                          "pulp_wall_work_J", "pulp_dissipated_J"})
      energy_columns.emplace_back(c);
  std::vector<std::string> probe_columns = {"time_s"};
  if (pulp)
    for (const PulpProbe& p : pulp->probes()) probe_columns.push_back(p.name + "_pressure_Pa");
  for (const Probe& p : probes_)
    for (const char* q :
         {"von_mises_Pa", "strain_eq", "acc_x_m_s2", "acc_y_m_s2", "acc_z_m_s2", "deflection_m"})
      probe_columns.push_back(p.name + "_" + q);
  auto open_csv = [&](const char* name, const std::vector<std::string>& columns,
                      const FileMark& mark) {
    // Over ranks only rank 0's files continue; the others' scratch files start again.
    return resuming && root
               ? std::make_unique<io::CsvWriter>(out / name, columns,
                                                 io::CsvWriter::Continue{mark.bytes, mark.rows})
               : std::make_unique<io::CsvWriter>(out / name, columns);
  };
  auto torque_csv = open_csv("torque.csv", torque_columns, rs.torque_csv);
  std::unique_ptr<io::CsvWriter> full_csv;
  if (s.output.torque_full_rate) {
    if (resuming && rs.torque_full_csv.bytes == 0)
      throw InputError("output.torque_full_rate", "true",
                       "false when resuming a run that did not write torque_full.csv");
    full_csv = open_csv("torque_full.csv", torque_columns, rs.torque_full_csv);
  }
  auto energy_csv = open_csv("energy.csv", energy_columns, rs.energy_csv);
  std::unique_ptr<io::CsvWriter> probes_csv;
  if ((fe && !probes_.empty()) || pulp)
    probes_csv = open_csv("probes.csv", probe_columns, rs.probes_csv);
  io::PvdSeries series(out / "series.pvd", rs.series);
  if (resuming) series.write();  // forget frames written after the checkpoint

  auto residual = [&](const dem::EnergyBudget& a, const dem::EnergyBudget& b) {
    const double supplied = b.drive_work_J - a.drive_work_J;
    const double accounted = (b.kinetic_J - a.kinetic_J) + (b.potential_J - a.potential_J) +
                             (b.elastic_J - a.elastic_J) +
                             (b.dissipated_normal_J - a.dissipated_normal_J) +
                             (b.dissipated_tangential_J - a.dissipated_tangential_J) +
                             (b.dissipated_rolling_J - a.dissipated_rolling_J);
    return supplied - accounted;
  };
  // The charge's budget: the DEM's, with the contacts on the FE structure counted as wall
  // contacts (their springs, dissipation, and the work the moving structure does on the balls).
  auto dem_energy = [&] {
    dem::EnergyBudget e = dem ? dem->energy() : dem::EnergyBudget{};
    if (contact) {
      const coupling::DemFemEnergy c = contact->energy();
      e.elastic_J += c.elastic_J;
      e.dissipated_normal_J += c.dissipated_normal_J;
      e.dissipated_tangential_J += c.dissipated_tangential_J;
      e.dissipated_rolling_J += c.dissipated_rolling_J;
      e.drive_work_J += c.work_on_balls_J;
    }
    // The pulp's work on the balls (its forces' kicks), booked as work supplied to the charge.
    if (wet) e.drive_work_J += pulp->ball_coupling()->work_on_balls_J();
    return e;
  };
  auto fe_residual = [&] {
    const fem::FeEnergy f = fe->energy();
    return f.drive_work_J + f.external_work_J - f.kinetic_J - f.strain_J - f.hourglass_J -
           f.damping_J + rs.fe_kinetic0_J;
  };
  // The coupled mill as one system: the work of the drives (rigid walls and the structure's
  // driven surface) and of gravity on the structure, less everything stored and dissipated. The
  // two sides' views of the contact work cancel up to the multi-rate exchange error.
  // (The pulp's work on the structure is part of the structure's coupling work but not of the
  // exchange with the balls: for balls and structure the pulp is an outside supplier, like the
  // drive.)
  auto exchange_J = [&] {
    if (!contact) return 0.0;
    double x = contact->energy().work_on_balls_J + fe->energy().coupling_work_J;
    if (pulp_on_structure) x -= comm.sum(pulp_on_structure->work_on_structure_J());
    return x;
  };
  auto total_supplied_J = [&] {
    double w = dem ? dem->energy().drive_work_J : 0.0;
    if (fe) {
      const fem::FeEnergy f = fe->energy();
      w += f.drive_work_J + f.external_work_J - f.coupling_work_J;
    }
    return w;
  };
  auto write_energy = [&](double t) {
    const dem::EnergyBudget e = dem_energy();
    std::vector<double> row = {t,
                               e.drive_work_J,
                               e.kinetic_J,
                               e.potential_J - rs.e0.potential_J,
                               e.elastic_J,
                               e.dissipated_normal_J,
                               e.dissipated_tangential_J,
                               e.dissipated_rolling_J,
                               residual(rs.e0, e)};
    if (fe) {
      const fem::FeEnergy f = fe->energy();
      // Work done on the structure (drive, gravity, loads, couplings) less what it holds and
      // dissipated: zero up to the time integration error.
      row.insert(row.end(), {f.kinetic_J, f.strain_J, f.hourglass_J, f.damping_J, f.external_work_J,
                             f.drive_work_J, fe_residual()});
    }
    if (contact)
      row.insert(row.end(), {exchange_J(), residual(rs.e0, e) + fe_residual() - exchange_J()});
    if (pulp) {
      const sph::SphEnergy pe = pulp->system().energy();
      row.insert(row.end(), {pe.kinetic_J, pe.potential_J - rs.pulp_potential0_J, pe.internal_J,
                             pe.wall_work_J, pe.dissipated_J});
    }
    energy_csv->write_row(row);
  };
  // One probes.csv row: von Mises stress and equivalent strain of the probe's element, and its
  // node's acceleration in the mill frame (what an accelerometer on the shell reads, gravity
  // excluded).
  // With the FE structure and the pulp, the structure's rows carry the pulp probes' pressures of
  // the last SPH step (the pulp's state changes once per SPH step).
  std::vector<double> pulp_probe_now;
  auto write_probes = [&](double t, double angle) {
    const Mat3 to_mill = rotation_z(-angle);
    std::vector<double> row = {t};
    if (pulp) {
      if (pulp_probe_now.empty()) pulp_probe_now = pulp->probe_pressures_Pa(drive_.angle_at(t));
      row.insert(row.end(), pulp_probe_now.begin(), pulp_probe_now.end());
    }
    // Over ranks the element's values come from its owner, the node's from its (each rank
    // contributes what it owns, zero otherwise, and the sum is the owner's value).
    std::vector<double> values(6 * probes_.size(), 0.0);
    for (std::size_t k = 0; k < probes_.size(); ++k) {
      const Probe& p = probes_[k];
      double* v = values.data() + 6 * k;
      if (fe->owns_element(p.element)) {
        const Mat3 E = fe->green_strain(p.element);
        const Mat3 dev = E - E.trace() / 3.0 * Mat3::Identity();
        v[0] = fe->von_mises_Pa(p.element);
        v[1] = std::sqrt(2.0 / 3.0 * (dev.array() * dev.array()).sum());
      }
      if (fe->owns_node(static_cast<std::size_t>(p.node))) {
        const Vec3 a = to_mill * fe->accelerations_m_s2()[p.node];
        // Deflection: the node's displacement from the reference turned rigidly to the angle.
        v[2] = a.x();
        v[3] = a.y();
        v[4] = a.z();
        v[5] = (to_mill * fe->positions_m()[p.node] - fe->mesh().nodes_m[p.node]).norm();
      }
    }
    if (spread) comm.sum(values);
    for (std::size_t k = 0; k < probes_.size(); ++k) {
      const double deflection = values[6 * k + 5];
      if (t > s.torque.settling_time_s) {
        if (rs.probe_deflection_max_m.size() != probes_.size())
          rs.probe_deflection_max_m.assign(probes_.size(), 0.0);
        rs.probe_deflection_max_m[k] = std::max(rs.probe_deflection_max_m[k], deflection);
      }
      row.insert(row.end(), values.begin() + static_cast<std::ptrdiff_t>(6 * k),
                 values.begin() + static_cast<std::ptrdiff_t>(6 * k + 6));
    }
    probes_csv->write_row(row);
  };
  // The pulp's pressure at each probe (mill-frame probes turned with the mill), into the averages
  // and the largest particle pressure since the start for the summary; a probes.csv row of its
  // own without the FE structure.
  auto write_pulp_probes = [&](double t, double angle) {
    const std::vector<double> pressures = pulp->probe_pressures_Pa(angle);
    if (fe) {
      pulp_probe_now = pressures;
    } else {
      std::vector<double> row = {t};
      for (double p : pressures) row.push_back(p);
      probes_csv->write_row(row);
    }
    if (t > s.torque.settling_time_s) {
      if (rs.pulp_probe_sum_Pa.size() != pressures.size())
        rs.pulp_probe_sum_Pa.assign(pressures.size(), 0.0);
      for (std::size_t k = 0; k < pressures.size(); ++k) rs.pulp_probe_sum_Pa[k] += pressures[k];
      ++rs.pulp_probe_samples;
    }
    rs.pulp_pressure_max_Pa = std::max(rs.pulp_pressure_max_Pa, pulp->system().max_pressure_Pa());
  };
  auto write_pulp = [&] {
    // Over ranks rank 0 writes every rank's own particles, and the walls' load summed.
    const sph::Fluid gathered = spread ? pulp->system().gather_fluid(0) : sph::Fluid{};
    const sph::Fluid& f = spread ? gathered : pulp->system().fluid();
    std::vector<std::vector<Vec3>> summed_forces;
    if (spread) {
      summed_forces = pulp->system().node_forces_N();
      std::vector<double> flat;
      for (const auto& surface : summed_forces)
        for (const Vec3& F : surface) flat.insert(flat.end(), {F[0], F[1], F[2]});
      comm.sum(flat);
      std::size_t k = 0;
      for (auto& surface : summed_forces)
        for (Vec3& F : surface) {
          F = Vec3(flat[k], flat[k + 1], flat[k + 2]);
          k += 3;
        }
    }
    const auto& all_node_forces = spread ? summed_forces : pulp->system().node_forces_N();
    std::vector<double> id(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) id[i] = static_cast<double>(f.id[i]);
    const std::string name = fmt::format("vtk/pulp_{:06}.vtp", rs.frame);
    io::write_vtp_points(
        out / name, f.position_m,
        {{"pressure_Pa", f.pressure_Pa}, {"density_kg_m3", f.density_kg_m3}, {"id", id}},
        {{"velocity_m_s", f.velocity_m_s}});
    // The walls the pulp sees, in the lab frame, with the pulp's load on them: the force on each
    // node, and the pressure on the lining, the force's component into the wall over the node's
    // share of the area (a third of each triangle around it).
    std::vector<Vec3> nodes;
    std::vector<geometry::Triangle> tris;
    std::vector<double> part, node_force, node_pressure;
    // Over ranks a rank's copy of the FE surface is current only near its slab: its nodes as
    // their owners have them (each rank gives the nodes it owns, the sum is the owner's).
    geometry::Surface structure_copy;
    if (spread && pulp_on_structure) {
      structure_copy = pulp_on_structure->wall();
      const auto& fe_nodes = fe->surface_nodes();
      std::vector<double> flat(3 * structure_copy.nodes_m.size(), 0.0);
      for (std::size_t i = 0; i < structure_copy.nodes_m.size(); ++i)
        if (fe->owns_node(static_cast<std::size_t>(fe_nodes[i])))
          for (int c = 0; c < 3; ++c) flat[3 * i + c] = structure_copy.nodes_m[i][c];
      comm.sum(flat);
      for (std::size_t i = 0; i < structure_copy.nodes_m.size(); ++i)
        structure_copy.nodes_m[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
    }
    for (std::size_t w = 0; w < pulp->mill_surfaces().size(); ++w) {
      const bool copy =
          spread && pulp_on_structure && pulp->mill_surfaces()[w] == &pulp_on_structure->wall();
      const auto& surf = copy ? structure_copy : *pulp->mill_surfaces()[w];
      const auto& forces = all_node_forces[w];
      const Index base = static_cast<Index>(nodes.size());
      std::vector<Vec3> area_normal(surf.nodes_m.size(), Vec3::Zero());
      for (const auto& t3 : surf.triangles) {
        const Vec3 an = (surf.nodes_m[t3[1]] - surf.nodes_m[t3[0]])
                            .cross(surf.nodes_m[t3[2]] - surf.nodes_m[t3[0]]) /
                        6.0;  // a third of the triangle's area vector
        for (Index k : t3) area_normal[k] += an;
      }
      for (std::size_t n = 0; n < surf.nodes_m.size(); ++n) {
        nodes.push_back(surf.nodes_m[n]);
        part.push_back(static_cast<double>(w));
        node_force.push_back(forces[n].norm());
        const double a2 = area_normal[n].squaredNorm();
        // The normals point into the mill: the pulp presses the wall along −n.
        node_pressure.push_back(a2 > 0.0 ? -forces[n].dot(area_normal[n]) / a2 : 0.0);
      }
      for (const auto& t3 : surf.triangles)
        tris.push_back({t3[0] + base, t3[1] + base, t3[2] + base});
    }
    const std::string mill_name = fmt::format("vtk/mill_{:06}.vtp", rs.frame);
    io::write_vtp_surface(out / mill_name, nodes, tris,
                          {{"surface_id", part},
                           {"pulp_node_force_N", node_force},
                           {"pulp_pressure_Pa", node_pressure}});
    return std::make_pair(name, mill_name);
  };
  auto write_structure = [&](double angle) {
    const fem::Mesh& m = fe->mesh();
    io::UnstructuredCells cells;
    for (const fem::Hex8& h : m.hexes) {
      for (Index n : h) cells.connectivity.push_back(n);
      cells.offsets.push_back(static_cast<std::int64_t>(cells.connectivity.size()));
      cells.types.push_back(io::kVtkHexahedron);
    }
    for (const fem::Tet4& h : m.tets) {
      for (Index n : h) cells.connectivity.push_back(n);
      cells.offsets.push_back(static_cast<std::int64_t>(cells.connectivity.size()));
      cells.types.push_back(io::kVtkTetra);
    }
    // Over ranks every node's state from its owner, every element's results from its owner.
    const std::vector<Vec3> x = spread ? fe->gather_positions() : fe->positions_m();
    const std::vector<Vec3> v = spread ? fe->gather_velocities() : fe->velocities_m_s();
    const std::vector<Vec3> a = spread ? fe->gather_accelerations() : fe->accelerations_m_s2();
    // Deformation: the displacement from the reference turned rigidly to the drive angle.
    const Mat3 rot = rotation_z(angle);
    std::vector<Vec3> deformation(m.node_count());
    for (std::size_t n = 0; n < m.node_count(); ++n) deformation[n] = x[n] - rot * m.nodes_m[n];
    const std::size_t ne = fe->element_count();
    std::vector<double> vm(ne), strain_eq(ne), region(ne), lifter(ne), peak(ne);
    std::vector<Mat3> stress(ne, Mat3::Zero()), strain(ne, Mat3::Zero());
    for (std::size_t e = 0; e < ne; ++e) {
      if (fe->owns_element(e)) {
        stress[e] = fe->cauchy_stress_Pa(e);
        strain[e] = fe->green_strain(e);
        peak[e] = fe->von_mises_peak_Pa()[e];
      }
      region[e] = fe->region(e) == fem::Region::lining ? 0.0 : 1.0;
      lifter[e] = fe->lifter(e);
    }
    if (spread) {
      std::vector<double> flat;
      flat.reserve(19 * ne);
      for (std::size_t e = 0; e < ne; ++e) {
        flat.insert(flat.end(), stress[e].data(), stress[e].data() + 9);
        flat.insert(flat.end(), strain[e].data(), strain[e].data() + 9);
        flat.push_back(peak[e]);
      }
      comm.sum(flat);
      for (std::size_t e = 0; e < ne; ++e) {
        stress[e] = Eigen::Map<const Mat3>(flat.data() + 19 * e);
        strain[e] = Eigen::Map<const Mat3>(flat.data() + 19 * e + 9);
        peak[e] = flat[19 * e + 18];
      }
    }
    for (std::size_t e = 0; e < ne; ++e) {
      vm[e] = fem::von_mises(stress[e]);
      const Mat3 dev = strain[e] - strain[e].trace() / 3.0 * Mat3::Identity();
      strain_eq[e] = std::sqrt(2.0 / 3.0 * (dev.array() * dev.array()).sum());
    }
    const std::string name = fmt::format("vtk/structure_{:06}.vtu", rs.frame);
    io::write_vtu(out / name, x, cells, {},
                  {{"displacement_m", deformation}, {"velocity_m_s", v}, {"acceleration_m_s2", a}},
                  {{"von_mises_Pa", vm},
                   {"von_mises_peak_Pa", peak},
                   {"strain_eq", strain_eq},
                   {"region", region},
                   {"lifter", lifter}},
                  {{"stress_Pa", stress}, {"green_strain", strain}});
    return name;
  };
  auto write_frame = [&](double t) {
    if (fe) series.add(t, write_structure(drive_.angle_at(t)), "structure");
    if (pulp) {
      const auto [pulp_name, mill_name] = write_pulp();
      series.add(t, pulp_name, "pulp");
      series.add(t, mill_name, "mill");
    }
    if (!dem) {
      ++rs.frame;
      return;
    }
    const dem::Balls gathered = spread ? dem->gather_balls() : dem::Balls{};
    const dem::Balls& b = spread ? gathered : dem->balls();
    std::vector<Vec3> contact_force(b.size());
    for (std::size_t i = 0; i < b.size(); ++i)
      contact_force[i] = b.force_N[i] - b.mass_kg[i] * Vec3(0.0, -kStandardGravity_m_s2, 0.0);
    const std::string balls_name = fmt::format("vtk/balls_{:06}.vtp", rs.frame);
    io::write_vtp_points(out / balls_name, b.position_m, {{"radius_m", b.radius_m}},
                         {{"velocity_m_s", b.velocity_m_s},
                          {"omega_rad_s", b.omega_rad_s},
                          {"contact_force_N", contact_force}});
    series.add(t, balls_name, "balls");
    if (pulp) {  // the pulp's frame holds the mill with its load
      ++rs.frame;
      return;
    }
    // The mill surfaces, turned to the current angle, as one polydata.
    const Mat3 rot = rotation_z(dem->wall_angle_rad());
    std::vector<Vec3> nodes;
    std::vector<geometry::Triangle> tris;
    std::vector<double> part;
    for (std::size_t w = 0; w < dem->walls_body_frame().size(); ++w) {
      const auto& m = dem->walls_body_frame()[w];
      const Index base = static_cast<Index>(nodes.size());
      for (const Vec3& p : m.nodes_m) {
        nodes.push_back(rot * p);
        part.push_back(static_cast<double>(w));
      }
      for (const auto& t3 : m.triangles) tris.push_back({t3[0] + base, t3[1] + base, t3[2] + base});
    }
    const std::string mill_name = fmt::format("vtk/mill_{:06}.vtp", rs.frame);
    io::write_vtp_surface(out / mill_name, nodes, tris, {{"surface_id", part}});
    series.add(t, mill_name, "mill");
    ++rs.frame;
  };
  auto elapsed_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  auto last_checkpoint = wall_start;
  auto write_checkpoint_now = [&](double t) {
    RunState saved = rs;
    saved.torque_csv = {torque_csv->sync(), torque_csv->rows_written()};
    if (full_csv) saved.torque_full_csv = {full_csv->sync(), full_csv->rows_written()};
    saved.energy_csv = {energy_csv->sync(), energy_csv->rows_written()};
    if (probes_csv) saved.probes_csv = {probes_csv->sync(), probes_csv->rows_written()};
    saved.series = series.entries();
    saved.wall_time_s = rs.wall_time_s + elapsed_s();
    if (wet) saved.pulp_work_on_balls_J = pulp->ball_coupling()->work_on_balls_J();
    if (pulp_on_structure) {
      coupling::SphFemState st = pulp_on_structure->state();
      saved.pulp_structure_wall_m = std::move(st.wall_m);
      saved.pulp_structure_wall_velocity_m_s = std::move(st.wall_velocity_m_s);
      saved.pulp_structure_body_m = std::move(st.body_m);
      saved.pulp_structure_omega_rad_s = st.omega_rad_s;
      saved.pulp_work_on_structure_J = st.work_on_structure_J;
    }
    Checkpoint c;
    c.millsim_version = MILLSIM_VERSION;
    c.scenario_source = s.source;
    c.scenario_text = s.canonical_text;
    c.time_s = t;
    c.run = std::move(saved);
    if (dem) c.dem = dem->state();
    c.has_structure = fe != nullptr;
    if (fe) c.structure = fe->state();
    c.has_contact = contact != nullptr;
    if (contact) c.contact = contact->state();
    c.has_pulp = pulp != nullptr;
    if (pulp) c.pulp = pulp->system().state();
    c.impacts = impacts.state();
    c.torque = meter.state();
    c.shape_occupancy = shape.occupancy();
    c.shape_snapshots = shape.snapshots();
    // Over ranks each writes its own state into the run folder (rank 0's is checkpoint.bin).
    write_checkpoint(options.out_dir, c, comm.rank());
    last_checkpoint = std::chrono::steady_clock::now();
  };

  if (!resuming) {
    if (fe) {
      // A structure the charge settled on before the pulp was filled in starts as it settled.
      if (!structure_settled_) fe->initialise(0.0, 0.0);
      rs.fe_kinetic0_J = structure_settled_ ? 0.0 : fe->energy().kinetic_J;
      rs.next_probe_s = 0.0;
    }
    if (stepper) {
      stepper->initialise(0.0);
    } else if (dem) {
      dem->set_wall_motion(0.0, 0.0);
      dem->initialise();
    }
    if (wet_stepper) {
      pulp->move_walls(0.0, 0.0);
      wet_stepper->initialise();
      if (pulp_on_structure) pulp_on_structure->gather(pulp->system(), to_node_owners);
    } else if (pulp) {
      pulp->initialise(0.0, 0.0);
    }
    if (pulp) {
      rs.pulp_potential0_J = pulp->system().energy().potential_J;
      rs.next_probe_s = 0.0;
    }
    meter.start(0.0, 0.0);
    rs.e0 = dem_energy();
    rs.e_drive_start = rs.e0;
    rs.total_supplied_start_J = 0.0;
    rs.total_residual_start_J = 0.0;
    rs.drive_started = s.drive.start_time_s <= 0.0;
    rs.next_shape_s = s.torque.settling_time_s;
    if (s.output.vtk_interval_s > 0) {
      write_frame(0.0);
      rs.next_frame_s = s.output.vtk_interval_s;
    }
    write_energy(0.0);
    rs.next_energy_s = s.output.energy_interval_s;
    rs.next_checkpoint_s = s.checkpoint.interval_s;
  }
  if (s.checkpoint.interval_s > 0.0 && rs.next_checkpoint_s <= 0.0)
    rs.next_checkpoint_s = static_cast<double>(rs.step) * dt + s.checkpoint.interval_s;

  auto last_progress = wall_start;
  const long long first_step = rs.step;
  const bool tty = isatty(fileno(stderr));
  bool interrupted = false;
  double t = static_cast<double>(rs.step) * dt;
  while (rs.step < total_steps) {
    bool stop = options.stop_requested && options.stop_requested->load();
    // Over ranks the signal reaches each at its own step: they agree every 16 steps.
    if (spread) stop = rs.step % 16 == 0 && comm.any(stop);
    if (stop) {
      interrupted = true;
      break;
    }
    ++rs.step;
    t = static_cast<double>(rs.step) * dt;
    const double angle = drive_.angle_at(t);
    auto on_substep = [&](double ta) {
      if (probes_csv && ta >= rs.next_probe_s - 1e-12) {
        // The step's reaction, accelerations and stresses belong to its start time ta.
        write_probes(ta, drive_.angle_at(ta));
        rs.next_probe_s += s.structure.probe_interval_s > 0 ? s.structure.probe_interval_s : dt_fe;
      }
    };
    if (wet_stepper) {
      SphDemStepper::Hooks hooks;
      hooks.move_walls = [&] {
        pulp->move_walls(angle, drive_.omega_at(t));
        if (pulp_on_structure)
          pulp_on_structure->move_wall(fe->contact_surface(), angle, drive_.omega_at(t),
                                       wet_stepper->sph_dt_s());
      };
      if (stepper)
        hooks.advance_balls = [&] {
          // The pulp's kick on the structure at the start of each SPH step (half at the start).
          if (pulp_on_structure && dem->steps() % pulp_dem_steps_ == 0)
            stepper->kick_next_step(pulp_on_structure, dem->steps() == 0
                                                           ? 0.5 * wet_stepper->sph_dt_s()
                                                           : wet_stepper->sph_dt_s());
          stepper->step(t - dt, on_substep);
        };
      if (pulp_on_structure)
        hooks.after_sph = [&] { pulp_on_structure->gather(pulp->system(), to_node_owners); };
      wet_stepper->step(angle, drive_.omega_at(t), hooks);
    } else if (stepper) {
      stepper->step(t - dt, on_substep);
    } else if (dem)
      dem->step(angle, drive_.omega_at(t));
    else if (pulp)
      pulp->step(dt, angle, drive_.omega_at(t));
    double torque = dem ? dem->drive_torque_Nm() : 0.0;
    if (pulp) {
      // Pulp leaving the mill stops the run, checked each time t passes a multiple of 10 ms.
      if (std::floor(t / kContainmentInterval_s) != std::floor((t - dt) / kContainmentInterval_s))
        pulp->check_contained(t, s.pulp.max_leaked_fraction);
      torque += pulp->drive_torque_Nm();
      if (t > s.torque.settling_time_s) {
        rs.pulp_torque_integral_Nms += pulp->mill_torque_Nm() * dt;
        rs.pulp_torque_window_s += dt;
      }
      if (fe) {
        // Sampled at every SPH step; the structure's probe rows carry them.
        if (wet_stepper->sph_stepped()) write_pulp_probes(t, angle);
      } else if (probes_csv && t >= rs.next_probe_s - 1e-12) {
        write_pulp_probes(t, angle);
        rs.next_probe_s += s.pulp.probe_interval_s > 0 ? s.pulp.probe_interval_s : dt;
      }
    }
    if (stepper) {
      torque += stepper->structure_drive_torque_Nm();
      if (t > s.torque.settling_time_s) {
        rs.structure_torque_integral_Nms += stepper->structure_drive_torque_Nm() * dt;
        rs.contact_torque_integral_Nms += contact->drive_torque_Nm() * dt;
        rs.coupled_torque_window_s += dt;
      }
    } else if (fe) {
      // Sub-steps of the structure to the same time (without coupling they are independent).
      const double t0 = t - dt;
      for (int k = 0; k < fe_substeps_; ++k) {
        const double ta = t0 + k * dt_fe, tb = t0 + (k + 1) * dt_fe;
        fe->step(dt_fe, drive_.angle_at(tb), drive_.omega_at(ta));
        on_substep(ta);
      }
      torque += fe->drive_torque_Nm();
    }
    if (fe) {
      if (!rs.peaks_reset && t >= s.torque.settling_time_s) {
        fe->reset_peaks();  // lifter peaks over the averaging window, not the start-up
        rs.peaks_reset = true;
      }
    }
    meter.add(t, dt, angle, torque);
    if (full_csv) full_csv->write_row({t, std::fmod(angle * kDegPerRad, 360.0), torque});
    const auto& samples = meter.samples();
    for (; rs.written_samples < samples.size(); ++rs.written_samples) {
      const auto& smp = samples[rs.written_samples];
      torque_csv->write_row(
          {smp.time_s, std::fmod(smp.angle_rad * kDegPerRad, 360.0), smp.torque_Nm});
    }
    if (dem && t > s.torque.settling_time_s) {
      for (double e : dem->pair_impacts_J()) impacts.add(0, e);
      for (double e : dem->wall_impacts_J()) impacts.add(1, e);
      if (contact)
        for (double e : contact->impacts_J()) impacts.add(1, e);
    }
    if (!rs.drive_started && t >= s.drive.start_time_s) {
      rs.drive_started = true;
      rs.e_drive_start = dem_energy();
      if (contact) {
        rs.total_supplied_start_J = total_supplied_J();
        rs.total_residual_start_J =
            residual(rs.e0, rs.e_drive_start) + fe_residual() - exchange_J();
      }
    }
    if (dem && t >= rs.next_shape_s) {
      const dem::Balls gathered = spread ? dem->gather_balls() : dem::Balls{};
      const dem::Balls& b = spread ? gathered : dem->balls();  // all balls on rank 0
      shape.add_snapshot(b.position_m, b.radius_m);
      rs.pair_contacts_sum += static_cast<double>(dem->pair_contacts());
      ++rs.contact_samples;
      rs.next_shape_s += s.charge_shape_interval_s;
    }
    if (t >= rs.next_energy_s - 1e-12) {
      write_energy(t);
      rs.next_energy_s += s.output.energy_interval_s;
    }
    if (s.output.vtk_interval_s > 0 && t >= rs.next_frame_s - 1e-12) {
      write_frame(t);
      rs.next_frame_s += s.output.vtk_interval_s;
    }
    const auto now = std::chrono::steady_clock::now();
    bool checkpoint_due = false;
    if (s.checkpoint.interval_s > 0.0 && t >= rs.next_checkpoint_s - 1e-12) {
      rs.next_checkpoint_s += s.checkpoint.interval_s;
      checkpoint_due = true;
    }
    if (s.checkpoint.wall_interval_s > 0.0) {
      bool wall_due = std::chrono::duration<double>(now - last_checkpoint).count() >=
                      s.checkpoint.wall_interval_s;
      // Each rank has its own clock: over ranks they agree every 16 steps.
      if (spread) wall_due = rs.step % 16 == 0 && comm.any(wall_due);
      if (wall_due) checkpoint_due = true;
    }
    if (checkpoint_due && rs.step < total_steps) write_checkpoint_now(t);
    if (options.progress) {
      const double since = std::chrono::duration<double>(now - last_progress).count();
      if (since >= s.output.progress_interval_s || rs.step == total_steps) {
        last_progress = now;
        const double elapsed = std::chrono::duration<double>(now - wall_start).count();
        const double rate = static_cast<double>(rs.step - first_step) / std::max(elapsed, 1e-9);
        const double frac = static_cast<double>(rs.step) / static_cast<double>(total_steps);
        const int bar = static_cast<int>(frac * 30);
        std::fprintf(stderr, "%s[%s%s] t = %.3f / %.3f s  %5.1f%%  %.3g steps/s  ETA %s%s",
                     tty ? "\r" : "", std::string(static_cast<std::size_t>(bar), '#').c_str(),
                     std::string(static_cast<std::size_t>(30 - bar), '.').c_str(), t, s.end_time_s,
                     100.0 * frac, rate,
                     duration_text(static_cast<double>(total_steps - rs.step) / rate).c_str(),
                     tty ? "   " : "\n");
        std::fflush(stderr);
      }
    }
  }
  if (options.progress && tty) std::fprintf(stderr, "\n");
  // The checkpoint comes before the closing rows and frame below, so that a resumed run drops them
  // and its files continue exactly as an uninterrupted run's would.
  if (s.checkpoint.at_end) write_checkpoint_now(t);
  torque_csv->flush();
  if (full_csv) full_csv->flush();
  write_energy(t);
  energy_csv->flush();
  if (probes_csv) probes_csv->flush();
  if (s.output.vtk_interval_s > 0 && rs.frame > 0) write_frame(t);
  const long long step = rs.step;
  const double wall_time = rs.wall_time_s + elapsed_s();

  // Results.
  const analysis::TorqueResult tr = meter.result();
  io::write_torque_by_angle(out / "torque_by_angle.csv", tr);
  const analysis::ChargeShapeResult cs = shape.result();
  const dem::EnergyBudget e_end = dem_energy();
  const dem::EnergyBudget& e_drive_start = rs.e_drive_start;
  const double drive_work = e_end.drive_work_J - e_drive_start.drive_work_J;
  double balance_error = rs.drive_started && drive_work > 0.0
                             ? std::abs(residual(e_drive_start, e_end)) / drive_work
                             : std::numeric_limits<double>::quiet_NaN();
  double charge_balance_error = balance_error;
  if (contact) {
    // The coupled mill: balls, contacts and structure together, against the drives' work.
    const double supplied = total_supplied_J() - rs.total_supplied_start_J;
    const double res =
        residual(rs.e0, e_end) + fe_residual() - exchange_J() - rs.total_residual_start_J;
    balance_error = rs.drive_started && supplied > 0.0 ? std::abs(res) / supplied
                                                       : std::numeric_limits<double>::quiet_NaN();
  }
  if (spread) {  // each rank binned the impacts of its own balls and pairs
    analysis::ImpactHistogram::State st = impacts.state();
    const auto sum_counts = [&](std::vector<std::uint64_t>& v) {
      std::vector<long long> x(v.begin(), v.end());
      comm.sum(x);
      v.assign(x.begin(), x.end());
    };
    sum_counts(st.counts);
    sum_counts(st.below);
    sum_counts(st.above);
    sum_counts(st.rejected);
    comm.sum(st.energy_sums_J);
    comm.sum(st.below_energy_sums_J);
    comm.sum(st.above_energy_sums_J);
    impacts.restore(std::move(st));
  }
  io::write_impact_csv(out / "collisions.csv", impacts);
  // Amplitude spectra of the probes' accelerations after the settling time (shock waves).
  bool spectra_written = false;
  if (probes_csv) {
    const io::CsvTable table = io::read_csv(out / "probes.csv");
    std::vector<double> time;
    std::size_t first_row = 0;
    const double from = s.structure.spectrum_window_s > 0.0
                            ? std::max(s.torque.settling_time_s, t - s.structure.spectrum_window_s)
                            : s.torque.settling_time_s;
    for (; first_row < table.rows.size() && table.rows[first_row][0] < from; ++first_row) {
    }
    const std::size_t samples = table.rows.size() - first_row;
    if (samples >= 16) {
      const double dt_probe =
          (table.rows.back()[0] - table.rows[first_row][0]) / static_cast<double>(samples - 1);
      std::vector<std::string> names;
      std::vector<std::vector<double>> amplitudes;
      std::vector<double> frequency;
      for (std::size_t col = 1; col < table.columns.size(); ++col) {
        const std::string& name = table.columns[col];
        if (name.find("_acc_") == std::string::npos) continue;
        std::vector<double> signal(samples);
        for (std::size_t r = 0; r < samples; ++r) signal[r] = table.rows[first_row + r][col];
        analysis::Spectrum sp = analysis::amplitude_spectrum(signal, dt_probe);
        frequency = sp.frequency_Hz;
        names.push_back(name);
        amplitudes.push_back(std::move(sp.amplitude));
      }
      if (!names.empty()) {
        io::write_spectra_csv(out / "spectra.csv", frequency, names, amplitudes);
        spectra_written = true;
      }
    }
  }
  const int threads = thread_count();

  nlohmann::json j;
  j["millsim_version"] = MILLSIM_VERSION;
  j["scenario"] = s.source.string();
  j["scenario_hash"] = fmt::format("{:016x}", fnv1a(s.canonical_text));
  j["completed"] = !interrupted;
  j["end_time_s"] = t;
  j["steps"] = step;
  j["dt_s"] = dt;
  j["contact_time_s"] = info_.contact_time_s;
  j["wall_time_s"] = wall_time;
  j["threads"] = threads;
  j["ranks"] = comm.size();
  if (dem && spread) {
    std::vector<long long> owned(static_cast<std::size_t>(comm.size()), 0);
    owned[static_cast<std::size_t>(comm.rank())] = static_cast<long long>(dem->owned_count());
    comm.sum(owned);
    j["rank_balls"] = owned;  // balls each rank owned at the end
    j["rank_slab_cuts_m"] = dem->slabs().cuts_m();
  }
  j["balls"] = info_.balls;
  j["ball_mass_kg"] = info_.ball_mass_kg;
  j["filling_fraction"] = info_.filling_fraction;
  j["speed_rpm"] = s.drive.speed_rpm;
  j["critical_speed_rpm"] = s.drive.critical_speed_rpm;
  j["fraction_of_critical"] = s.drive.speed_rpm / s.drive.critical_speed_rpm;
  put_torque_result(j, tr);
  j["toe_angle_deg"] = cs.toe_deg;
  j["shoulder_angle_deg"] = cs.shoulder_deg;
  j["charge_shape_valid"] = cs.valid;
  // The classical power models beside the simulated net power (docs/theory.md sec. 16).
  if (const auto in = mill_power_input(s, info_)) put_power_reference(j, power_reference(*in));
  j["energy_balance_error"] = balance_error;
  if (contact) j["charge_energy_balance_error"] = charge_balance_error;
  j["energy_J"] = {
      {"drive_work", drive_work},
      {"kinetic_change", e_end.kinetic_J - e_drive_start.kinetic_J},
      {"potential_change", e_end.potential_J - e_drive_start.potential_J},
      {"elastic_change", e_end.elastic_J - e_drive_start.elastic_J},
      {"dissipated_normal", e_end.dissipated_normal_J - e_drive_start.dissipated_normal_J},
      {"dissipated_tangential",
       e_end.dissipated_tangential_J - e_drive_start.dissipated_tangential_J},
      {"dissipated_rolling", e_end.dissipated_rolling_J - e_drive_start.dissipated_rolling_J}};
  j["pair_contacts_mean"] =
      rs.contact_samples > 0 ? rs.pair_contacts_sum / static_cast<double>(rs.contact_samples) : 0.0;
  // Throughput of this part of the run (a resumed run's earlier parts are not timed here).
  j["ball_steps_per_s"] = static_cast<double>(step - first_step) *
                          static_cast<double>(info_.balls) / std::max(elapsed_s(), 1e-9);
  j["restarts"] = rs.restarts;
  j["neighbour_rebuilds"] = dem ? dem->neighbour_rebuilds() : 0;
  if (fe) {
    j["fe_elements"] = info_.fe_elements;
    j["fe_nodes"] = info_.fe_nodes;
    j["fe_dt_s"] = info_.fe_dt_s;
    j["fe_substeps"] = fe_substeps_;
    j["coupling_stepping"] = info_.lockstep ? "lockstep" : "multirate";
    j["spectra_written"] = spectra_written;
    if (contact) {
      // The torque the structure's driven surface takes against the torque of the contact forces
      // the charge puts on it, averaged over the window: equal when the structure holds no
      // changing angular momentum (DESIGN.md sec. 5).
      const double w = rs.coupled_torque_window_s;
      j["torque_structure_drive_mean_Nm"] =
          w > 0.0 ? rs.structure_torque_integral_Nms / w : std::numeric_limits<double>::quiet_NaN();
      j["torque_structure_contact_mean_Nm"] =
          w > 0.0 ? rs.contact_torque_integral_Nms / w : std::numeric_limits<double>::quiet_NaN();
      j["structure_contacts"] = contact->contacts();
      // Where this part of the run spent its time (the probes and outputs are in neither).
      j["time_split_s"] = {{"dem", stepper->timing().dem_s},
                           {"fem", stepper->timing().fem_s},
                           {"coupling", stepper->timing().coupling_s}};
    }
    j["fe_mass_kg"] = info_.fe_mass_kg;
    // Peak von Mises stress of the lifters (and per lifter) since the averaging window opened
    // (analysis.settling_time_s), or since the start if the run ended before it.
    std::vector<double> per_lifter;
    double lining_peak = 0.0;
    for (std::size_t e = 0; e < fe->element_count(); ++e) {
      if (!fe->owns_element(e)) continue;  // over ranks: the maxima below are over the ranks'
      const double vm = fe->von_mises_peak_Pa()[e];
      if (fe->region(e) == fem::Region::lining) {
        lining_peak = std::max(lining_peak, vm);
        continue;
      }
      const std::size_t k = static_cast<std::size_t>(std::max(0, fe->lifter(e)));
      if (per_lifter.size() <= k) per_lifter.resize(k + 1, 0.0);
      per_lifter[k] = std::max(per_lifter[k], vm);
    }
    if (spread) {
      // Every rank owns elements of every lifter only where the lifters span the slabs: size the
      // list alike everywhere first.
      int lifters = 0;
      for (std::size_t e = 0; e < fe->element_count(); ++e)
        if (fe->region(e) != fem::Region::lining)
          lifters = std::max(lifters, std::max(0, fe->lifter(e)) + 1);
      per_lifter.resize(static_cast<std::size_t>(lifters), 0.0);
      for (double& p : per_lifter) p = comm.max(p);
      lining_peak = comm.max(lining_peak);
    }
    j["lifter_von_mises_max_Pa"] =
        per_lifter.empty() ? 0.0 : *std::max_element(per_lifter.begin(), per_lifter.end());
    j["lifter_von_mises_max_per_lifter_Pa"] = per_lifter;
    j["lining_von_mises_max_Pa"] = lining_peak;
    j["von_mises_peak_window"] = rs.peaks_reset ? "averaging window" : "whole run";
    const fem::FeEnergy f = fe->energy();
    j["structure_energy_J"] = {{"kinetic", f.kinetic_J},
                               {"strain", f.strain_J},
                               {"hourglass", f.hourglass_J},
                               {"damping", f.damping_J},
                               {"external_work", f.external_work_J},
                               {"drive_work", f.drive_work_J}};
    j["hourglass_energy_fraction"] =
        f.strain_J + f.hourglass_J > 0.0 ? f.hourglass_J / (f.strain_J + f.hourglass_J) : 0.0;
    j["element_steps_per_s"] = static_cast<double>(step - first_step) * fe_substeps_ *
                               static_cast<double>(info_.fe_elements) / std::max(elapsed_s(), 1e-9);
    j["probes"] = nlohmann::json::array();
    for (std::size_t k = 0; k < probes_.size(); ++k) {
      const Probe& p = probes_[k];
      j["probes"].push_back(
          {{"name", p.name},
           {"point_m", {p.point_m.x(), p.point_m.y(), p.point_m.z()}},
           {"element", p.element},
           {"node", p.node},
           // Largest deflection (displacement from the rigidly turned reference) in the window.
           {"deflection_max_m",
            k < rs.probe_deflection_max_m.size() ? rs.probe_deflection_max_m[k] : 0.0}});
    }
  }
  if (pulp) {
    const sph::SphSystem& sys = pulp->system();
    j["pulp_particles"] = info_.pulp_particles;
    j["pulp_wall_particles"] = info_.pulp_wall_particles;
    j["pulp_mass_kg"] = sys.total_mass_kg();
    j["pulp_volume_l"] = 1e3 * info_.pulp_volume_m3;
    j["pulp_pressure_max_Pa"] = rs.pulp_pressure_max_Pa;
    j["pulp_dp_m"] = info_.pulp_dp_m;
    j["pulp_dt_s"] = info_.pulp_dt_s;
    j["pulp_speed_of_sound_m_s"] = info_.pulp_c0_m_s;
    const std::size_t leaked = pulp->leaked();
    j["pulp_leaked"] = leaked;
    j["pulp_behind_wall_max_m"] = std::max(pulp->deepest_behind_wall_m(), 0.0);
    j["pulp_wall_corrections"] = spread ? comm.sum(sys.wall_corrections()) : sys.wall_corrections();
    j["pulp_neighbour_rebuilds"] = sys.neighbour_rebuilds();
    j["pulp_density_holds"] = spread ? comm.sum(sys.density_holds()) : sys.density_holds();
    if (spread) {
      std::vector<long long> owned(static_cast<std::size_t>(comm.size()), 0);
      owned[static_cast<std::size_t>(comm.rank())] = static_cast<long long>(sys.owned_count());
      comm.sum(owned);
      j["rank_pulp_particles"] = owned;  // pulp particles each rank owned at the end
    }
    j["pulp_steps"] = sys.steps();
    if (leaked > 0 && root)
      std::fprintf(stderr,
                   "millsim: warning: %zu of %zu pulp particles ended behind the mill's walls "
                   "(pulp_leaked), the deepest %.2g m = %.2g dp; the wall treatment does not "
                   "hold them at this resolution (pulp.dp_m = %g m; see docs/theory.md sec. 13)\n",
                   leaked, info_.pulp_particles, std::max(pulp->deepest_behind_wall_m(), 0.0),
                   std::max(pulp->deepest_behind_wall_m(), 0.0) / info_.pulp_dp_m, info_.pulp_dp_m);
    j["pulp_max_speed_m_s"] = sys.max_speed_m_s();
    const double sph_steps =
        static_cast<double>(step - first_step) / static_cast<double>(wet ? pulp_dem_steps_ : 1);
    j["pulp_particle_steps_per_s"] =
        sph_steps * static_cast<double>(info_.pulp_particles) / std::max(elapsed_s(), 1e-9);
    // Averages over the window after analysis.settling_time_s: pressure at each probe, and the
    // pulp's own torque on the mill (its share of torque_mean_Nm; with balls, what the pulp does
    // to the charge reaches the mill through the balls' contacts).
    nlohmann::json mean_p = nlohmann::json::object();
    for (std::size_t k = 0; k < pulp->probes().size(); ++k)
      mean_p[pulp->probes()[k].name] =
          rs.pulp_probe_samples > 0 && k < rs.pulp_probe_sum_Pa.size()
              ? nlohmann::json(rs.pulp_probe_sum_Pa[k] / static_cast<double>(rs.pulp_probe_samples))
              : nlohmann::json(nullptr);
    j["pulp_pressure_mean_Pa"] = mean_p;
    j["torque_pulp_share_Nm"] =
        rs.pulp_torque_window_s > 0.0
            ? nlohmann::json(rs.pulp_torque_integral_Nms / rs.pulp_torque_window_s)
            : nlohmann::json(nullptr);
    if (wet) {
      const dem::Balls gathered = spread ? dem->gather_balls(-1) : dem::Balls{};
      const std::size_t inside = pulp->inside_balls(spread ? gathered : dem->balls());
      j["pulp_inside_balls"] = inside;
      j["pulp_ball_resolution"] = info_.pulp_ball_resolution;
      j["pulp_dem_steps"] = pulp_dem_steps_;
      j["pulp_work_on_balls_J"] = pulp->ball_coupling()->work_on_balls_J();
      const SphDemStepper::Timing& tm = wet_stepper->timing();
      if (stepper) {
        // The DEM-FEM stepper runs inside the wet stepper's DEM step.
        const DemFemStepper::Timing& ft = stepper->timing();
        j["time_split_s"] = {{"dem", tm.dem_s - ft.fem_s - ft.coupling_s},
                             {"fem", ft.fem_s},
                             {"dem_fem_coupling", ft.coupling_s},
                             {"sph", tm.sph_s},
                             {"sph_dem_fem_coupling", tm.coupling_s}};
      } else {
        j["time_split_s"] = {
            {"dem", tm.dem_s}, {"sph", tm.sph_s}, {"sph_dem_coupling", tm.coupling_s}};
      }
      if (pulp_on_structure)
        j["pulp_work_on_structure_J"] = comm.sum(pulp_on_structure->work_on_structure_J());
      if (inside > 0 && root)
        std::fprintf(stderr,
                     "millsim: warning: %zu pulp particles ended more than dp/2 inside a ball "
                     "(pulp_inside_balls); the balls' walls do not hold them at this resolution\n",
                     inside);
    }
    const sph::SphEnergy pe = sys.energy();
    j["pulp_energy_J"] = {{"kinetic", pe.kinetic_J},
                          {"potential_change", pe.potential_J - rs.pulp_potential0_J},
                          {"internal", pe.internal_J},
                          {"wall_work", pe.wall_work_J},
                          {"dissipated", pe.dissipated_J}};
    j["pulp_probes"] = nlohmann::json::array();
    for (const PulpProbe& p : pulp->probes())
      j["pulp_probes"].push_back({{"name", p.name},
                                  {"point_m", {p.point_m.x(), p.point_m.y(), p.point_m.z()}},
                                  {"frame", p.mill_frame ? "mill" : "lab"}});
  }
  io::write_json_atomic(out / "summary.json", j);
  return j;
}

}  // namespace millsim::sim
