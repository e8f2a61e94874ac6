// The hydrostatic tank (cases/verification/sph-hydrostatic.toml): liquid at rest in a closed
// tank against p = rho g (H - y).
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <vector>

#include "millsim/core/constants.hpp"
#include "millsim/sph/lattice.hpp"
#include "millsim/verification/case_config.hpp"
#include "millsim/verification/cases.hpp"
#include "millsim/verification/surfaces.hpp"

namespace millsim::verification {

namespace {

// Hydrostatic tank (Adami, Hu & Adams 2012, §4.1): liquid at rest in a closed tank keeps the
// hydrostatic pressure p = ρ g (H − y); the floor carries the weight ρ g H per unit area.
//
// Settling. The tank is filled on the square lattice in continuous hydrostatic equilibrium
// (sph::fluid_at_rest), so there is no compression wave to avoid and gravity is not ramped in as
// Adami et al. did from a uniform density. What moves the liquid is that a square lattice is not
// a stable equilibrium of the SPH forces: from the floor up, alternate rows slide sideways into a
// closer (hexagonal-like) packing, and the energy set free appears as speeds of ~0.01 m/s. In
// water (ν = 10⁻⁶ m²/s) nothing damps that on the scale of a few spacings (dp²/ν = 100 s), so the
// tank holds a liquid of 1 Pa·s, the most viscous pulp of DESIGN §1: the hydrostatic pressure is
// the same for every Newtonian liquid at rest, and the viscous time dp²/ν = 0.1 s lets the
// rearranged particles come to rest within the 3 s simulated (docs/theory.md sec. 13).
// The cubic spline runs at h = 1.3 dp, its usual range (Monaghan 1992, §2.1: h ≈ 1.2–1.3 dp): at
// 1.5 dp the spacing sits at the inflection of its gradient (q = 2/3) and the particles pair up
// (Price 2012, §3.3).

struct TankResult {
  double floor_pressure_Pa, probe_Pa, probe_expected_Pa, rho_g_H, max_speed, sqrt_gH;
  std::size_t outside;
  std::size_t particles;
};

constexpr double kSettle_s = 2.0;   // settling: rearrangement and its decay (see above)
constexpr double kMeasure_s = 1.0;  // then averages over this window
constexpr double kViscosity_Pa_s = 1.0;

TankResult run_tank(sph::KernelType kernel, double h_factor, int refine) {
  const double width = 0.4, H = 0.2, dp = H / (20.0 * refine);
  const Vec3 lo(0.0, 0.0, -0.05), hi(width, 0.3, 0.05);
  geometry::Surface tank = box_surface(lo, hi, "tank");
  sph::SphSettings st;
  st.dimension = 2;
  st.dp_m = dp;
  st.kernel = kernel;
  st.h_factor = h_factor;
  const double g = kStandardGravity_m_s2;
  // Mach 0.1 at the largest free-fall speed of the column: density varies by g H / c₀² = 1 %.
  st.eos.c0_m_s = 10.0 * std::sqrt(g * H);
  st.viscosity_Pa_s = kViscosity_Pa_s;
  st.diffusion = sph::DensityDiffusion::fourtakas;
  sph::LatticeSpec ls;
  ls.dp_m = dp;
  ls.dimension = 2;
  ls.wall_depth_m = st.support_m();
  ls.seed_m = Vec3(0.5 * width, 0.5 * H, 0.0);
  const sph::Lattice lattice = sph::build_lattice({&tank}, ls);
  const auto points =
      sph::fill_to_volume(lattice.fluid_points_m, lattice.cell_volume, width * H, st.gravity_m_s2);
  st.domain_lower_m = lo - Vec3::Constant(0.05);
  st.domain_upper_m = hi + Vec3::Constant(0.05);
  sph::SphSystem sys(sph::fluid_at_rest(points, lattice.cell_volume, st.eos, st.gravity_m_s2, dp),
                     lattice.walls, {&tank}, st);
  sys.initialise();
  const double dt = sys.stable_dt_s(std::sqrt(2.0 * g * H));
  const long settle_steps = std::lround(kSettle_s / dt);
  const long steps = settle_steps + std::lround(kMeasure_s / dt);

  // The floor load is read over the central half of the floor, away from the corners, where the
  // side walls' boundary particles share the load: the wall particles below the floor plane
  // whose column lies in (W/4, 3W/4), over the width of those columns.
  const auto& w = sys.walls();
  auto in_band = [&](const Vec3& x) {
    return x[1] < 0.0 && x[0] > 0.25 * width && x[0] < 0.75 * width;
  };
  double band_width = 0.0;
  for (std::size_t k = 0; k < w.size(); ++k)
    if (in_band(w.position_m[k]) && w.position_m[k][1] > -dp) band_width += dp;

  double floor_sum = 0.0, probe_sum = 0.0, samples = 0.0, max_speed = 0.0;
  // Pressure probes on a line at a quarter of the depth across the central half, averaged: one
  // point would read the local disorder of the particles as well as the depth.
  const double probe_y = 0.25 * H;
  std::vector<Vec3> probes;
  for (int i = 0; i <= 8; ++i) probes.emplace_back((0.25 + 0.5 * i / 8.0) * width, probe_y, 0.0);
  for (long s = 0; s < steps; ++s) {
    sys.step(dt);
    if (s < settle_steps) continue;
    // Averages: the weakly compressible column still rings acoustically at the 0.1 % level.
    double fy = 0.0;
    for (std::size_t k = 0; k < w.size(); ++k)
      if (in_band(w.position_m[k])) fy += w.force_N[k][1];
    floor_sum += -fy / band_width;
    for (double p : sys.sample_pressure_Pa(probes))
      probe_sum += p / static_cast<double>(probes.size());
    samples += 1.0;
    max_speed = std::max(max_speed, sys.max_speed_m_s());
  }
  TankResult r{};
  r.floor_pressure_Pa = floor_sum / samples;
  r.probe_Pa = probe_sum / samples;
  const double rho = st.eos.rho0_kg_m3;
  r.rho_g_H = rho * g * H;
  r.probe_expected_Pa = rho * g * (H - probe_y);
  r.max_speed = max_speed;
  r.sqrt_gH = std::sqrt(g * H);
  r.particles = sys.fluid().size();
  r.outside = 0;
  for (const Vec3& p : sys.fluid().position_m)
    if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) ++r.outside;
  return r;
}

}  // namespace

Report hydrostatic_tank(sph::KernelType kernel, int refine) {
  const bool wendland = kernel == sph::KernelType::wendland_c2;
  const TankResult r = run_tank(kernel, wendland ? 1.5 : 1.3, refine);
  Report rep;
  rep.title = fmt::format("SPH hydrostatic tank, 2-D, {} at h = {} dp, dp = H/{}",
                          sph::kernel_name(kernel), wendland ? 1.5 : 1.3, 20 * refine);
  rep.reference = "p = rho g (H - y) (Adami, Hu & Adams 2012, sec. 4.1)";
  rep.lines.push_back(fmt::format(
      "{} particles; floor {:.5g} Pa (rho g H {:.5g}, {:+.2f} %), probe {:.5g} Pa (expected "
      "{:.5g}, {:+.2f} %), max speed {:.3g} m/s over the last {:.1f} s (1 % of sqrt(gH) = {:.3g})",
      r.particles, r.floor_pressure_Pa, r.rho_g_H, 100.0 * (r.floor_pressure_Pa / r.rho_g_H - 1.0),
      r.probe_Pa, r.probe_expected_Pa, 100.0 * (r.probe_Pa / r.probe_expected_Pa - 1.0),
      r.max_speed, kMeasure_s, 0.01 * r.sqrt_gH));
  // Adami et al. (2012), Fig. 4: the settled column holds the hydrostatic pressure to about 1 %.
  // What remains is the SPH gradient's consistency error on a disordered particle set (the
  // kernel moment Σ V_b x_ab ∇W_ab of the rearranged particles differs from the identity by up
  // to about 1 % at h = 1.3–1.5 dp), which does not shrink with dp at a fixed h/dp (Quinlan, Basa
  // & Lastiwka 2006).
  rep.checks.push_back(
      abs_at_most("floor load / (rho g H) - 1", r.floor_pressure_Pa / r.rho_g_H - 1.0, 0.01));
  rep.checks.push_back(abs_at_most("pressure at 1/4 depth / rho g (H - y) - 1",
                                   r.probe_Pa / r.probe_expected_Pa - 1.0, 0.01));
  // At rest: below 1 % of the free-fall speed scale √(g H) all through the measuring window.
  rep.checks.push_back(at_most("max speed / sqrt(g H)", r.max_speed / r.sqrt_gH, 0.01));
  rep.checks.push_back(at_most("particles outside the tank", static_cast<double>(r.outside), 0.0));
  return rep;
}

Report run_sph_hydrostatic(const config::Config& cfg) {
  return hydrostatic_tank(kernel_from(cfg), refine_from(cfg));
}

}  // namespace millsim::verification
