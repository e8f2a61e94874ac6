// Verification of the pulp on the deforming structure (coupling/sph_fem): an elastic plate under
// a water column (O'Connor & Rogers 2021). docs/theory.md sec. 15 gives the set-up and the
// reference.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <vector>

#include "millsim/core/constants.hpp"
#include "millsim/coupling/sph_fem.hpp"
#include "millsim/fem/box_mesh.hpp"
#include "millsim/fem/system.hpp"
#include "millsim/geometry/box.hpp"
#include "millsim/sph/lattice.hpp"
#include "millsim/verification/case_config.hpp"
#include "millsim/verification/cases.hpp"

namespace millsim::verification {

namespace {

// The set-up of O'Connor & Rogers (2021, J. Fluids Struct. 104:103312, sec. 4.2;
// benchmarks.md): an aluminium plate clamped at both ends under water 2 m deep, in plane strain
// (a slice along z with symmetry planes in the structure and periodic fluid).
constexpr double kSpan_m = 1.0, kThickness_m = 0.05;
constexpr double kYoungs_Pa = 67.5e9, kPoisson = 0.3, kPlateDensity = 2700.0;
constexpr double kWaterDensity = 1000.0, kDepth_m = 2.0;
constexpr double kReference_m = 7.05e-5;  // the paper's mid-span deflection (plate theory)
constexpr double kSliceSpacings = 8.0;    // the slice's width along z, in particle spacings
constexpr double kWindowStart_s = 0.25, kEnd_s = 0.5;  // averaging window, as the paper

struct PlateTheory {
  double q_Pa, D_Nm, thin_m, shear_m, omega1_rad_s;
};

// Cylindrical bending of a plate clamped at both ends under a uniform load q (Timoshenko &
// Woinowsky-Krieger 1959, sec. 1-3): w = q L⁴ / (384 D), D = E t³ / (12 (1 − ν²)); with the
// shear deformation of a thick plate (Mindlin, shear factor 5/6) w grows by q L² / (8 κ G t).
// The load is the water's weight and the plate's own, q = ρ_f g H + ρ_s g t.
PlateTheory plate_theory(double g) {
  PlateTheory p{};
  p.q_Pa = kWaterDensity * g * kDepth_m + kPlateDensity * g * kThickness_m;
  p.D_Nm = kYoungs_Pa * std::pow(kThickness_m, 3) / (12.0 * (1.0 - kPoisson * kPoisson));
  p.thin_m = p.q_Pa * std::pow(kSpan_m, 4) / (384.0 * p.D_Nm);
  const double G = kYoungs_Pa / (2.0 * (1.0 + kPoisson));
  p.shear_m = p.q_Pa * kSpan_m * kSpan_m / (8.0 * (5.0 / 6.0) * G * kThickness_m);
  // First mode of a clamped-clamped beam, (βL)² = 22.373, in air.
  p.omega1_rad_s =
      22.373 / (kSpan_m * kSpan_m) * std::sqrt(p.D_Nm / (kPlateDensity * kThickness_m));
  return p;
}

fem::Material aluminium() {
  fem::Material m;
  m.model = fem::MaterialModel::saint_venant_kirchhoff;
  m.youngs_modulus_Pa = kYoungs_Pa;
  m.poisson_ratio = kPoisson;
  m.density_kg_m3 = kPlateDensity;
  return m;
}

// The plate occupies 0 ≤ x ≤ L, −t ≤ y ≤ 0, 0 ≤ z ≤ width: clamped ("driven", held at rest) at
// x = 0 and L, on symmetry planes at z = 0 and width (plane strain), wetted on top (y = 0).
fem::Mesh plate_mesh(int n_span, int n_thickness, double width_m) {
  fem::BoxMesh b = fem::box_mesh(n_span, n_thickness, 1, Vec3(kSpan_m, kThickness_m, width_m),
                                 Vec3(0.0, -kThickness_m, 0.0));
  auto& sets = b.mesh.face_sets;
  sets[fem::kDrivenSet] = sets["x0"];
  sets[fem::kDrivenSet].insert(sets[fem::kDrivenSet].end(), sets["x1"].begin(), sets["x1"].end());
  sets[fem::kAxialSymmetrySet] = sets["z0"];
  sets[fem::kAxialSymmetrySet].insert(sets[fem::kAxialSymmetrySet].end(), sets["z1"].begin(),
                                      sets["z1"].end());
  sets[fem::kContactSet] = sets["y1"];
  return b.mesh;
}

// Mid-span deflection (downwards positive): the mean over the nodes of the section x = L/2.
double mid_span_deflection_m(const fem::FeSystem& fe, const std::vector<Index>& section) {
  double d = 0.0;
  for (Index n : section) d += fe.mesh().nodes_m[n].y() - fe.positions_m()[n].y();
  return d / static_cast<double>(section.size());
}

// The plate alone under the water's hydrostatic pressure ρ_f g H as a nodal load on its top,
// and its own weight, settled with mass damping to its static shape: the FE's own error.
double static_plate_deflection_m(const fem::Mesh& mesh, double omega1, double g) {
  fem::FeSettings fs;
  fs.gravity_m_s2 = Vec3(0.0, -g, 0.0);
  fs.mass_damping_1_s = 2.0 * omega1;  // critical for the first mode
  fem::FeSystem fe(mesh, aluminium(), aluminium(), fs);
  fe.initialise(0.0, 0.0);
  const double p = kWaterDensity * g * kDepth_m;
  for (const fem::Face& f : mesh.face_sets.at(fem::kContactSet)) {
    const Vec3 &a = mesh.nodes_m[f.nodes[0]], &b = mesh.nodes_m[f.nodes[1]],
               &c = mesh.nodes_m[f.nodes[2]];
    const double area = (b - a).cross(c - a).norm();  // a rectangle
    for (Index n : f.nodes) fe.applied_load_N[n] += Vec3(0.0, -0.25 * p * area, 0.0);
  }
  const double dt = fe.stable_dt_s();
  const long long steps = std::llround(15.0 / omega1 / dt);
  for (long long s = 0; s < steps; ++s) fe.step(dt, 0.0, 0.0);
  return mid_span_deflection_m(fe, fem::nodes_on_plane(mesh, 0, 0.5 * kSpan_m));
}

struct PlateRun {
  std::size_t particles = 0;
  double dp_m = 0.0, dt_sph_s = 0.0, dt_fe_s = 0.0;
  int fe_steps_per_sph_step = 0;
  double mean_m = 0.0, rms_m = 0.0;       // mid-span deflection over the window
  double load_ratio = 0.0;                // plate load over ρ_f g H L width, window mean
  std::size_t below_plate = 0;            // fluid particles that ended below the plate's top
  std::vector<double> t_s, deflection_m;  // the history, for the plot
};

PlateRun run_coupled(int refine, double g) {
  PlateRun r;
  const double dp = 0.05 / refine;
  r.dp_m = dp;
  sph::SphSettings st;
  st.dimension = 3;
  st.dp_m = dp;
  st.eos.rho0_kg_m3 = kWaterDensity;
  st.viscosity_Pa_s = 1e-3;
  st.diffusion = sph::DensityDiffusion::fourtakas;
  st.gravity_m_s2 = Vec3(0.0, -g, 0.0);
  // Mach 0.1 at the free-fall speed over the depth: the column's density varies by g H/c₀² = 1 %.
  st.eos.c0_m_s = 10.0 * std::sqrt(g * kDepth_m);
  // A slice along z between a front and a back wall, which the plate meets on its symmetry
  // planes: a fluid periodic along z over a structure that is not would let the two edges of the
  // plate's surface part at the seam, a step the fluid there cannot follow (docs/theory.md
  // sec. 15).
  const double width = kSliceSpacings * dp;
  const double depth = std::ceil(st.support_m() / dp) * dp;
  const double lid = kDepth_m + 4.0 * dp;  // above the free surface, closes the fluid region
  st.domain_lower_m = Vec3(-depth - 4.0 * dp, -kThickness_m - depth - 4.0 * dp, -depth - 4.0 * dp);
  st.domain_upper_m =
      Vec3(kSpan_m + depth + 4.0 * dp, lid + depth + 4.0 * dp, width + depth + 4.0 * dp);

  // Structure: elements of dp/4 through the thickness (4 at refine 1, t = dp) and dp/2 along the
  // span (the cantilever's 2 % needed 5 through the depth at L/h = 20, docs/theory.md sec. 11).
  const int n_thickness = std::max(4, static_cast<int>(std::lround(4.0 * kThickness_m / dp)));
  const int n_span = 2 * static_cast<int>(std::lround(kSpan_m / dp));
  const fem::Mesh mesh = plate_mesh(n_span, n_thickness, width);
  fem::FeSettings fs;
  fs.gravity_m_s2 = st.gravity_m_s2;
  fem::FeSystem fe(mesh, aluminium(), aluminium(), fs);
  fe.initialise(0.0, 0.0);

  coupling::SphFemCoupling coupling(fe.contact_surface(), 0.0, 0.0, 0);
  const double zl = -depth - 2.0 * dp, zh = width + depth + 2.0 * dp;
  const double yl = -kThickness_m - depth - 2.0 * dp, yh = lid + depth + 2.0 * dp;
  const double xl = -depth - 2.0 * dp, xh = kSpan_m + depth + 2.0 * dp;
  const Vec3 ex(xh - xl, 0.0, 0.0), ey(0.0, yh - yl, 0.0), ez(0.0, 0.0, zh - zl);
  const geometry::Surface left =
      geometry::surface_at_rest(geometry::rectangle(Vec3(0.0, yl, zl), ey, ez, "left"));
  const geometry::Surface right =
      geometry::surface_at_rest(geometry::rectangle(Vec3(kSpan_m, yl, zl), ez, ey, "right"));
  const geometry::Surface front =
      geometry::surface_at_rest(geometry::rectangle(Vec3(xl, yl, 0.0), ex, ey, "front"));
  const geometry::Surface back =
      geometry::surface_at_rest(geometry::rectangle(Vec3(xl, yl, width), ey, ex, "back"));
  const geometry::Surface top =
      geometry::surface_at_rest(geometry::rectangle(Vec3(xl, lid, zl), ex, ez, "lid"));
  const std::vector<const geometry::Surface*> surfaces{&coupling.wall(), &left, &right,
                                                       &front,           &back, &top};

  sph::LatticeSpec ls;
  ls.dp_m = dp;
  ls.dimension = 3;
  ls.wall_depth_m = st.support_m();
  ls.seed_m = Vec3(0.5 * kSpan_m + 0.5 * dp, 0.5 * kDepth_m + 0.5 * dp, 0.5 * width + 0.5 * dp);
  ls.lower_m = Vec3(-depth - dp, -kThickness_m - depth - dp, -depth - dp);
  ls.upper_m = Vec3(kSpan_m + depth + dp, lid + depth + dp, width + depth + dp);
  sph::Lattice lattice = sph::build_lattice(surfaces, ls);
  const std::vector<Vec3> points = sph::fill_to_volume(lattice.fluid_points_m, lattice.cell_volume,
                                                       kSpan_m * kDepth_m * width, st.gravity_m_s2);
  sph::SphSystem sph(sph::fluid_at_rest(points, lattice.cell_volume, st.eos, st.gravity_m_s2, dp),
                     std::move(lattice.walls), surfaces, st);
  sph.initialise();
  coupling.gather(sph);
  r.particles = sph.fluid().size();

  // One SPH step holds n structure steps; the run ends at kEnd_s exactly.
  const double dt_limit = sph.stable_dt_s(std::sqrt(g * kDepth_m));
  const long long sph_steps = static_cast<long long>(std::ceil(kEnd_s / dt_limit));
  const double dt = kEnd_s / static_cast<double>(sph_steps);
  const int n = static_cast<int>(std::ceil(dt / fe.stable_dt_s()));
  const double dt_fe = dt / n;
  r.dt_sph_s = dt;
  r.dt_fe_s = dt_fe;
  r.fe_steps_per_sph_step = n;

  const std::vector<Index> section = fem::nodes_on_plane(mesh, 0, 0.5 * kSpan_m);
  const double column_N = kWaterDensity * g * kDepth_m * kSpan_m * width;
  double sum = 0.0, sum2 = 0.0, load = 0.0;
  long long samples = 0;
  for (long long k = 1; k <= sph_steps; ++k) {
    for (int j = 0; j < n; ++j) {
      const double kick = k == 1 ? 0.5 * dt : dt;  // the fluid's first kick is a half
      if (j == 0) coupling.apply_kick(fe.contact_surface(), kick, dt_fe);
      fe.step(dt_fe, 0.0, 0.0);
      if (j == 0) coupling.book_kick(fe.contact_surface(), kick);
    }
    coupling.move_wall(fe.contact_surface(), 0.0, 0.0, dt);
    sph.step(dt);
    coupling.gather(sph);
    const double t = static_cast<double>(k) * dt;
    const double w = mid_span_deflection_m(fe, section);
    r.t_s.push_back(t);
    r.deflection_m.push_back(w);
    if (t > kWindowStart_s) {
      sum += w;
      sum2 += w * w;
      load += -coupling.total_force_N()[1] / column_N;
      ++samples;
    }
  }
  r.mean_m = sum / static_cast<double>(samples);
  r.rms_m = std::sqrt(std::max(0.0, sum2 / static_cast<double>(samples) - r.mean_m * r.mean_m));
  r.load_ratio = load / static_cast<double>(samples);
  for (const Vec3& x : sph.fluid().position_m)
    if (x[1] < -0.5 * dp) ++r.below_plate;
  return r;
}

}  // namespace

Report elastic_plate(int refine) {
  const double g = kStandardGravity_m_s2;
  const PlateTheory theory = plate_theory(g);
  const PlateRun r = run_coupled(refine, g);
  const int n_thickness = std::max(4, static_cast<int>(std::lround(4.0 * kThickness_m / r.dp_m)));
  const int n_span = 2 * static_cast<int>(std::lround(kSpan_m / r.dp_m));
  const double alone = static_plate_deflection_m(
      plate_mesh(n_span, n_thickness, kSliceSpacings * r.dp_m), theory.omega1_rad_s, g);
  Report rep;
  rep.title = fmt::format(
      "Elastic plate under a water column, 3-D slice in plane strain, dp = {} m, plate {} x {} "
      "elements",
      r.dp_m, n_span, n_thickness);
  rep.reference = fmt::format(
      "mid-span deflection {:.3g} m (O'Connor & Rogers 2021, plate theory q L^4 / 384 D)",
      kReference_m);
  rep.lines.push_back(
      fmt::format("{} fluid particles; SPH step {:.3g} s with {} structure steps of {:.3g} s",
                  r.particles, r.dt_sph_s, r.fe_steps_per_sph_step, r.dt_fe_s));
  rep.lines.push_back(fmt::format(
      "plate theory here (g = {} m/s^2): thin {:.4g} m, with shear deformation {:.4g} m (+{:.1f} "
      "%)",
      g, theory.thin_m, theory.thin_m + theory.shear_m, 100.0 * theory.shear_m / theory.thin_m));
  rep.lines.push_back(fmt::format(
      "plate alone under rho g H as a nodal load: {:.4g} m ({:+.2f} % of thin theory, {:+.2f} % "
      "of theory with shear)",
      alone, 100.0 * (alone / theory.thin_m - 1.0),
      100.0 * (alone / (theory.thin_m + theory.shear_m) - 1.0)));
  rep.lines.push_back(fmt::format(
      "coupled, mean over {} < t <= {} s: {:.4g} m ({:+.2f} % of the reference, {:+.2f} % of the "
      "plate alone), rms about the mean {:.2g} m; plate load / (rho g H) {:.4f}",
      kWindowStart_s, kEnd_s, r.mean_m, 100.0 * (r.mean_m / kReference_m - 1.0),
      100.0 * (r.mean_m / alone - 1.0), r.rms_m, r.load_ratio));
  rep.series["t_s"] = r.t_s;
  rep.series["deflection_m"] = r.deflection_m;
  // The SPH–FEM coupling's acceptance: plate theory within 5 %. The FE alone sits above thin-plate
  // theory by the shear deformation of a plate of L/t = 20 (3.4 %), which the reference leaves out.
  rep.checks.push_back(
      abs_at_most("mean mid-span deflection / 7.05e-5 m - 1", r.mean_m / kReference_m - 1.0, 0.05));
  // The structure alone against plate theory with shear: the cantilever's 2 %, the accuracy
  // asked of the FE verification.
  rep.checks.push_back(abs_at_most("plate alone / theory with shear - 1",
                                   alone / (theory.thin_m + theory.shear_m) - 1.0, 0.02));
  // The fluid's load on the plate: the column's weight, to the hydrostatic tank's 1 % (sec. 13).
  rep.checks.push_back(abs_at_most("plate load / (rho g H L w) - 1", r.load_ratio - 1.0, 0.01));
  rep.checks.push_back(
      at_most("fluid particles below the plate's top", static_cast<double>(r.below_plate), 0.0));
  return rep;
}

Report run_sph_fem_plate(const config::Config& cfg) {
  return elastic_plate(refine_from(cfg));
}

}  // namespace millsim::verification
