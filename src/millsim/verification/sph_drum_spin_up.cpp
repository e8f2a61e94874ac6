// The spin-up of a drum filled with viscous liquid (cases/verification/sph-drum-spin-up.toml)
// against its series solution.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "millsim/core/constants.hpp"
#include "millsim/geometry/box.hpp"
#include "millsim/geometry/mill_geometry.hpp"
#include "millsim/sph/lattice.hpp"
#include "millsim/verification/case_config.hpp"
#include "millsim/verification/cases.hpp"

namespace millsim::verification {

namespace {

// Spin-up of a closed drum completely filled with a viscous liquid (2-D, the drum's cross-section:
// the diffusion of vorticity from a cylinder started into rotation). The liquid, at rest, is set
// turning by the shell; the azimuthal velocity u(r, t) obeys
// ∂u/∂t = ν (∂²u/∂r² + ∂u/∂r / r − u/r²), u(R, t) = ω(t) R. For an impulsive start
// (ω = Ω for t > 0) the solution is u = Ω r + 2 Ω R Σₙ J₁(αₙ r/R) / (αₙ J₀(αₙ)) e^(−αₙ² ν t/R²),
// αₙ the positive zeros of J₁: with u − Ω r = Σ cₙ J₁(αₙ r/R) and J₁(αₙ) = 0, the projection of
// −Ω r gives cₙ = −Ω ∫₀^R r² J₁ dr / ∫₀^R r J₁² dr = 2 Ω R / (αₙ J₀(αₙ)), using
// ∫₀^α x² J₁ dx = α² J₂(α) = −α² J₀(α) and ∫₀^R r J₁² dr = R² J₀(α)²/2 at the zeros (so u(r, 0) =
// 0). Circular streamlines make this an exact Navier-Stokes solution at any Reynolds number (the
// inertia is balanced by the radial pressure gradient ρ u²/r), stable since the angular momentum
// grows outwards (Rayleigh). The shell is brought to speed by a linear ramp over t_r; the exact
// response to it follows by Duhamel's principle (the ramp is the impulsive start integrated):
// u = (Ω/t_r) [U(t) − U(t − t_r)], U(s) = r s + 2R Σ J₁(αₙ r/R)/(αₙ J₀(αₙ)) R²/(αₙ² ν)
// (1 − e^(−αₙ² ν s/R²)) for s > 0, U = 0 before.
//
// The drum is the project's (geometry::build_drum: the SALA shell Ø 300 mm, no lifters, no end
// walls), its Surface rotated rigidly before each step. Gravity is left out: in a drum full of
// liquid it is balanced by a hydrostatic pressure and does not enter the velocity field.

constexpr double kR = 0.15;   // drum radius, m (SALA mill, DESIGN §1)
constexpr double kNu = 1e-2;  // m²/s: a 10 Pa·s liquid, so that the spin-up is cheap (below)
constexpr double kRho = 1000.0;

// Positive zeros of J₁, by Newton from McMahon's estimate (n + 1/4) π − 3 / (8 (n + 1/4) π).
std::vector<double> bessel_j1_zeros(int count) {
  std::vector<double> zeros;
  for (int n = 1; n <= count; ++n) {
    const double b = (n + 0.25) * kPi;
    double x = b - 3.0 / (8.0 * b);
    for (int it = 0; it < 50; ++it) {
      const double j1 = std::cyl_bessel_j(1.0, x);
      const double dj1 = std::cyl_bessel_j(0.0, x) - j1 / x;
      const double step = j1 / dj1;
      x -= step;
      if (std::abs(step) < 1e-14 * x) break;
    }
    zeros.push_back(x);
  }
  return zeros;
}

// The exact spin-up in a drum of radius R whose shell is ramped to Ω over t_r.
struct SpinUp {
  double omega_rad_s, ramp_s;
  std::vector<double> alpha;  // zeros of J₁
  double radius_m = kR;

  // Ω/t_r [U(r, t) − U(r, t − t_r)], U the response to a unit ramp ω = s (see above).
  double u(double r, double t) const {
    const double R = radius_m;
    auto decay = [&](double a, double s) {
      return s <= 0.0 ? 0.0 : 1.0 - std::exp(-a * a * kNu * s / (R * R));
    };
    const double t1 = t - ramp_s;
    double u = r * (t - std::max(t1, 0.0));
    for (double a : alpha) {
      if (r >= R) break;  // outside this drum (the moved wall of the tolerance): rigid
      u += 2.0 * R * std::cyl_bessel_j(1.0, a * r / R) / (a * std::cyl_bessel_j(0.0, a)) * R * R /
           (a * a * kNu) * (decay(a, t) - decay(a, t1));
    }
    return omega_rad_s / ramp_s * u;
  }
  // Angular momentum over that of rigid rotation at Ω: ∫ u r² dr / (Ω R⁴/4) =
  // 1 − 8 Σ e^(−αₙ² ν t/R²)/αₙ² for the impulsive start (∫₀^R r² J₁ dr = −R³ J₀(α)/α),
  // averaged over the ramp.
  double angular_momentum_ratio(double t) const {
    double l = std::min(t, ramp_s) / ramp_s;
    const double t1 = t - ramp_s;
    for (double a : alpha) {
      const double k = a * a * kNu / (radius_m * radius_m);
      const double e1 = std::exp(-k * t);
      const double change = t1 > 0.0 ? std::exp(-k * t1) - e1 : 1.0 - e1;
      l -= 8.0 / (a * a) * change / (k * ramp_s);
    }
    return l;
  }
  double omega(double t) const { return omega_rad_s * std::min(t / ramp_s, 1.0); }
  double angle(double t) const {
    return t < ramp_s ? 0.5 * omega_rad_s * t * t / ramp_s : omega_rad_s * (t - 0.5 * ramp_s);
  }
};

struct Ring {
  double r = 0.0, u_sph = 0.0, u_exact = 0.0, tolerance = 0.0;
};

struct Snapshot {
  double tau = 0.0;  // ν t / R²
  std::vector<Ring> rings;
  double l_sph = 0.0, l_exact = 0.0;  // angular momentum over Ω Σ m r² (rigid rotation)
  double torque_Nm_m = 0.0;           // of the liquid on the shell, per unit length
  double omega_R = 0.0;               // the shell speed, m/s
};

// Ring r over the ring dp wide around it, against the solution at the ring's mean radius. The
// tolerance: 2 % of Ω R, plus what moving the wall by half a spacing (where boundary particles
// put it, to within dp/2) changes in the solution: the boundary layer is resolved by a few
// spacings only early in the spin-up.
Snapshot measure(const sph::SphSystem& sys, const SpinUp& exact, double t, double dp) {
  std::map<long, std::pair<double, double>> sum_r, sum_u;  // ring → (Σ, n)
  double l = 0.0, l_rigid = 0.0;
  const auto& f = sys.fluid();
  for (std::size_t a = 0; a < f.size(); ++a) {
    const Vec3& x = f.position_m[a];
    const double r = std::hypot(x[0], x[1]);
    const double u = (x[0] * f.velocity_m_s[a][1] - x[1] * f.velocity_m_s[a][0]) / r;
    const long k = std::lround(std::floor(r / dp));
    sum_r[k].first += r;
    sum_r[k].second += 1.0;
    sum_u[k].first += u;
    l += f.mass_kg[a] * r * u;
    l_rigid += f.mass_kg[a] * r * r * exact.omega_rad_s;
  }
  Snapshot s;
  s.tau = kNu * t / (kR * kR);
  s.l_sph = l / l_rigid;
  s.l_exact = exact.angular_momentum_ratio(t);
  s.torque_Nm_m = sys.surface_loads()[0].torque_z_Nm;  // 2-D: per unit length already
  const double omega_R = exact.omega_rad_s * kR;
  s.omega_R = omega_R;
  for (const auto& [k, sr] : sum_r) {
    Ring ring;
    ring.r = sr.first / sr.second;
    ring.u_sph = sum_u[k].first / sr.second;
    ring.u_exact = exact.u(ring.r, t);
    double shift = 0.0;
    for (double dr : {-0.5 * dp, 0.5 * dp}) {
      const SpinUp moved{exact.omega_rad_s, exact.ramp_s, exact.alpha, kR + dr};
      shift = std::max(shift, std::abs(moved.u(ring.r, t) - ring.u_exact));
    }
    ring.tolerance = 0.02 * omega_R + shift;
    s.rings.push_back(ring);
  }
  return s;
}

std::vector<Snapshot> run_spin_up(int cells_per_radius, const std::vector<double>& taus,
                                  std::string& info) {
  const double dp = kR / cells_per_radius;
  sph::SphSettings st;
  st.dimension = 2;
  st.dp_m = dp;
  st.eos.rho0_kg_m3 = kRho;
  st.viscosity_Pa_s = kRho * kNu;
  st.alpha = 0.0;  // the laminar viscosity alone (its artificial share would be 0.3 % of ν)
  st.diffusion = sph::DensityDiffusion::molteni;
  st.gravity_m_s2 = Vec3::Zero();
  // The step: c₀ = 2 ν/h makes the acoustic step C_a h/c₀ equal to the viscous one C_v h²/ν, and
  // the shell speed Ω R = c₀/10 keeps the Mach number at 0.1 (compression (ΩR)²/(2c₀²) = 0.5 %).
  // These fix the Reynolds number Ω R²/ν = 0.2 R/h (4 at R = 30 dp); the solution holds at any.
  st.eos.c0_m_s = (st.courant / st.viscous_coefficient) * kNu / st.h_m();
  const double omega = 0.1 * st.eos.c0_m_s / kR;
  // No background pressure: the liquid fills the lattice up to the shell (sph::build_lattice) and
  // stays in compression under the centrifugal pressure. (A background pressure acts on the
  // rotation through the particles' disorder: p_b = ρ (Ω R)² ran the liquid 0.8 % ahead of the
  // shell, 5 ρ (Ω R)² 2.4 %.)

  geometry::DrumSpec spec;
  spec.inner_diameter_m = 2.0 * kR;
  spec.length_m = 0.1;
  spec.end_walls = false;
  spec.max_facet_angle_deg = 1.0;  // facet sagitta R (1 − cos 0.5°) = 6 µm ≪ dp
  const geometry::MillMeshes meshes = geometry::build_drum(spec);
  geometry::Surface shell = geometry::surface_at_rest(meshes.shell);
  const double z_plane = 0.5 * spec.length_m;
  const double margin = st.support_m() + 2.0 * dp;
  st.domain_lower_m = Vec3(-kR - margin, -kR - margin, 0.0);
  st.domain_upper_m = Vec3(kR + margin, kR + margin, spec.length_m);
  sph::LatticeSpec ls;
  ls.dp_m = dp;
  ls.dimension = 2;
  ls.wall_depth_m = st.support_m();
  ls.seed_m = Vec3(0.5 * dp, 0.5 * dp, z_plane);
  const sph::Lattice lattice = sph::build_lattice({&shell}, ls);
  sph::SphSystem sys(sph::fluid_uniform(lattice.fluid_points_m, lattice.cell_volume, kRho),
                     lattice.walls, {&shell}, st);
  sys.initialise();

  // Ramp over 2 % of the viscous time R²/ν (the shell's acceleration enters the wall pressure).
  const SpinUp exact{omega, 0.02 * kR * kR / kNu, bessel_j1_zeros(200)};
  const double dt = sys.stable_dt_s(omega * kR);
  auto set_shell = [&](double t) {
    const double th = exact.angle(t), w = exact.omega(t);
    const double c = std::cos(th), s = std::sin(th);
    for (std::size_t i = 0; i < shell.nodes_m.size(); ++i) {
      const Vec3& b = meshes.shell.nodes_m[i];
      shell.nodes_m[i] = Vec3(c * b[0] - s * b[1], s * b[0] + c * b[1], b[2]);
      shell.velocities_m_s[i] = Vec3(-w * shell.nodes_m[i][1], w * shell.nodes_m[i][0], 0.0);
    }
  };
  std::vector<Snapshot> out;
  long step = 0;
  for (double tau : taus) {
    const long until = std::lround(tau * kR * kR / kNu / dt);
    for (; step < until; ++step) {
      // The step moves the fluid to t + dt and then reads the walls: set them to t + dt first.
      set_shell(static_cast<double>(step + 1) * dt);
      sys.step(dt);
    }
    out.push_back(measure(sys, exact, static_cast<double>(step) * dt, dp));
  }
  info = fmt::format(
      "R = {} dp: {} particles, {} boundary particles, c0 {:.3g} m/s, Omega {:.3g} rad/s, Re "
      "{:.3g}, dt {:.3g} s, {} steps",
      cells_per_radius, sys.fluid().size(), sys.walls().size(), st.eos.c0_m_s, omega,
      omega * kR * kR / kNu, dt, step);
  return out;
}

}  // namespace

Report drum_spin_up(int refine) {
  // Times in viscous units τ = ν t/R²: the ramp ends at 0.02; the slowest mode decays as
  // e^(−14.68 τ), to 0.07 % of Ω R by τ = 0.5, the steady state.
  const std::vector<double> taus{0.05, 0.1, 0.2, 0.5};
  const int cells = 30 * refine;
  std::string info;
  const auto snaps = run_spin_up(cells, taus, info);
  Report rep;
  rep.title = fmt::format("SPH filled drum spun up from rest, 2-D, R = {} dp", cells);
  rep.reference =
      "series solution of the spun-up cylinder (Bessel modes, Duhamel's integral for the ramp)";
  rep.lines.push_back(info);
  double steady_worst = 0.0;
  for (const Snapshot& s : snaps) {
    rep.lines.push_back(fmt::format(
        "tau {:.2f}: L / (Omega sum m r^2) SPH {:.4f}, series {:.4f}; drive torque {:.3g} N m/m",
        s.tau, s.l_sph, s.l_exact, -s.torque_Nm_m));
    const bool steady = &s == &snaps.back();
    for (const Ring& ring : s.rings) {
      const double x = ring.r / kR;
      if (steady && x >= 0.25)
        steady_worst = std::max(steady_worst, std::abs(ring.u_sph / ring.u_exact - 1.0));
      if (steady) {
        rep.series["r_over_R"].push_back(x);
        rep.series["u_sph"].push_back(ring.u_sph);
        rep.series["u_exact"].push_back(ring.u_exact);
      }
      // The spin-up on the viscous time scale: rings near 0.3, 0.6 and 0.9 R against the series.
      for (double probe : {0.3, 0.6, 0.9}) {
        if (std::abs(x - probe) > 0.5 / cells) continue;
        rep.lines.push_back(fmt::format(
            "  r/R {:.3f}: u SPH {:.5f}, series {:.5f} m/s, error {:+.2f} % of Omega R "
            "(tolerance {:.2f} %)",
            x, ring.u_sph, ring.u_exact, 100.0 * (ring.u_sph - ring.u_exact) / s.omega_R,
            100.0 * ring.tolerance / s.omega_R));
        rep.checks.push_back(abs_at_most(
            fmt::format("(u - series) / (Omega R) at r/R = {:.3f}, tau = {:.2f}", x, s.tau),
            (ring.u_sph - ring.u_exact) / s.omega_R, ring.tolerance / s.omega_R));
      }
    }
  }
  // Rigid rotation reached: the angular velocity of every ring beyond R/4 within 2 %, and the
  // angular momentum within 2 %.
  rep.checks.push_back(
      at_most("steady state: max over rings r >= R/4 of |u / (Omega r) - 1|", steady_worst, 0.02));
  rep.checks.push_back(
      abs_at_most("steady state: L / (Omega sum m r^2) - 1", snaps.back().l_sph - 1.0, 0.02));
  // Not a gate: in rigid rotation the liquid's viscous stress, and so the drive torque, vanish.
  // The pair force of Morris et al.'s viscous term is along v_ab, not x_ab, and does not vanish
  // for a rigid rotation v_ab = Ω × x_ab; its pair torques sum to Σ_pairs 2 μ m_a m_b/(ρ_a ρ_b)
  // F r² Ω = −d ν M Ω (Σ_b V_b F r² = −d), which the shell keeps supplying.
  const double mass = kRho * kPi * kR * kR;
  rep.lines.push_back(fmt::format(
      "steady drive torque {:.3g} N m/m; rigid rotation has none, Morris' term d nu M Omega = "
      "{:.3g} N m/m",
      -snaps.back().torque_Nm_m, 2.0 * kNu * mass * snaps.back().omega_R / kR));
  return rep;
}

Report run_sph_drum_spin_up(const config::Config& cfg) {
  return drum_spin_up(refine_from(cfg));
}

}  // namespace millsim::verification
