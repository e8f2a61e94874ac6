#include "millsim/sim/verification.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <unordered_map>
#include <utility>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/slabs.hpp"
#include "millsim/geometry/box.hpp"
#include "millsim/geometry/mill_geometry.hpp"
#include "millsim/sph/lattice.hpp"

namespace millsim::sim::verify {

bool Check::passed() const {
  if (!std::isfinite(value)) return false;
  switch (kind) {
    case Kind::abs_at_most:
      return std::abs(value) <= limit;
    case Kind::at_most:
      return value <= limit;
    case Kind::at_least:
      return value >= limit;
  }
  return false;
}

std::string Check::gate_text() const {
  switch (kind) {
    case Kind::abs_at_most:
      return fmt::format("|x| <= {:.3g}", limit);
    case Kind::at_most:
      return fmt::format("x <= {:.3g}", limit);
    case Kind::at_least:
      return fmt::format("x >= {:.3g}", limit);
  }
  return "";
}

bool Report::passed() const {
  return !checks.empty() &&
         std::all_of(checks.begin(), checks.end(), [](const Check& c) { return c.passed(); });
}

nlohmann::json Report::to_json() const {
  nlohmann::json j;
  j["case"] = title;
  j["reference"] = reference;
  j["passed"] = passed();
  j["details"] = lines;
  j["checks"] = nlohmann::json::array();
  for (const Check& c : checks)
    j["checks"].push_back(
        {{"what", c.what}, {"value", c.value}, {"gate", c.gate_text()}, {"passed", c.passed()}});
  j["series"] = series;
  return j;
}

Check abs_at_most(std::string what, double value, double limit) {
  return Check{std::move(what), value, limit, Check::Kind::abs_at_most};
}
Check at_most(std::string what, double value, double limit) {
  return Check{std::move(what), value, limit, Check::Kind::at_most};
}
Check at_least(std::string what, double value, double limit) {
  return Check{std::move(what), value, limit, Check::Kind::at_least};
}

namespace {

geometry::Surface box_surface(const Vec3& lo, const Vec3& hi, const std::string& name) {
  return geometry::surface_at_rest(geometry::closed_box(lo, hi, name));
}

// A flat rectangular wall: the plane through `origin` spanned by edges `u` and `v`, two
// triangles whose normal u × v points to the fluid side, at rest.
geometry::Surface plate_surface(const Vec3& origin, const Vec3& u, const Vec3& v,
                                const std::string& name) {
  return geometry::surface_at_rest(geometry::rectangle(origin, u, v, name));
}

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
// rearranged particles come to rest within the 3 s simulated. (With water at the same resolution
// the speeds are 0.006 m/s after 3 s and up to 0.014 m/s on the way.)
// The cubic spline runs at h = 1.3 dp, its usual range (Monaghan 1992, §2.1: h ≈ 1.2–1.3 dp): at
// 1.5 dp the spacing sits at the inflection of its gradient (q = 2/3) and the particles pair up
// (Price 2012, §3.3), which throws the liquid about at 0.1 m/s.
namespace hydrostatic_case {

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

}  // namespace hydrostatic_case

// Plane Poiseuille flow started from rest (Morris, Fox & Zhu 1997, §4.1): a channel of width L
// between no-slip walls at y = 0 and y = L, periodic along x, driven by a body force F along x.
// Series solution: u(y, t) = F/(2ν) y (L − y) − Σₙ 4 F L² / (ν π³ (2n+1)³) sin((2n+1) π y / L)
// exp(−(2n+1)² π² ν t / L²), steady u_max = F L² / (8 ν) (benchmarks.md).
namespace poiseuille_case {

constexpr double kL = 1e-3;                               // channel width, m
constexpr double kRho = 1000.0;                           // kg/m³
constexpr double kNu = 1e-6;                              // m²/s
constexpr double kForce = 1e-4;                           // body force per unit mass along x, m/s²
constexpr double kUmax = kForce * kL * kL / (8.0 * kNu);  // 1.25e-5 m/s

double series_u(double y, double t) {
  double u = kForce / (2.0 * kNu) * y * (kL - y);
  for (int n = 0; n < 200; ++n) {
    const double k = 2.0 * n + 1.0;
    u -= 4.0 * kForce * kL * kL / (kNu * kPi * kPi * kPi * k * k * k) * std::sin(k * kPi * y / kL) *
         std::exp(-k * k * kPi * kPi * kNu * t / (kL * kL));
  }
  return u;
}

struct Profile {
  double t_s;
  double max_error;                 // max over rows of |u_row − u(y_row, t)| / u_max
  double centre_sph, centre_exact;  // u/u_max of the row nearest the centre line
  double drag, drag_exact;          // x-force of the fluid on both walls over the steady one, M F
};

// Wall shear from the series, τ(t) = μ ∂u/∂y at y = 0, over its steady value ρ F L / 2:
// 1 − (8/π²) Σₙ exp(−(2n+1)² π² ν t / L²) / (2n+1)².
double series_drag(double t) {
  double d = 1.0;
  for (int n = 0; n < 2000; ++n) {
    const double k = 2.0 * n + 1.0;
    d -= 8.0 / (kPi * kPi * k * k) * std::exp(-k * k * kPi * kPi * kNu * t / (kL * kL));
  }
  return d;
}

// The flow keeps the particles in their rows (every row slides along x at its own speed), so the
// profile is the mean of u_x over each row, compared with the series at the row's mean height.
Profile measure(const sph::SphSystem& sys, double t, double dp) {
  std::map<long, std::pair<double, double>> sum_u, sum_y;  // row → (Σ u, n), (Σ y, n)
  const auto& f = sys.fluid();
  for (std::size_t a = 0; a < f.size(); ++a) {
    const long row = std::lround(std::floor(f.position_m[a][1] / dp));
    sum_u[row].first += f.velocity_m_s[a][0];
    sum_u[row].second += 1.0;
    sum_y[row].first += f.position_m[a][1];
    sum_y[row].second += 1.0;
  }
  Profile p{t, 0.0, 0.0, 0.0, 0.0, series_drag(t)};
  for (const auto& load : sys.surface_loads()) p.drag += load.force_N[0];
  p.drag /= sys.total_mass_kg() * kForce;
  double best = 1e300;
  for (const auto& [row, su] : sum_u) {
    const double u = su.first / su.second;
    const double y = sum_y[row].first / sum_y[row].second;
    const double exact = series_u(y, t);
    p.max_error = std::max(p.max_error, std::abs(u - exact) / kUmax);
    if (std::abs(y - 0.5 * kL) < best) {
      best = std::abs(y - 0.5 * kL);
      p.centre_sph = u / kUmax;
      p.centre_exact = exact / kUmax;
    }
  }
  return p;
}

std::vector<Profile> run_poiseuille(int rows_across, const std::vector<double>& times_s,
                                    std::string& info) {
  const double dp = kL / rows_across;
  sph::SphSettings st;
  st.dimension = 2;
  st.dp_m = dp;
  st.eos.rho0_kg_m3 = kRho;
  // Morris et al. (1997) keep the density variation below δ with c₀² ≥ max(U²/δ, ν U/(L δ),
  // F L/δ); the largest, F L/δ, asks c₀ ≥ 3.2e-3 m/s for δ = 1 %. c₀ = 2 ν/h makes the acoustic
  // step C_a h/c₀ equal to the viscous one C_v h²/ν, the step the flow needs anyway, and is still
  // 8 to 16 times that bound (Mach ~ 5e-4).
  st.eos.c0_m_s = (st.courant / st.viscous_coefficient) * kNu / st.h_m();
  // A background pressure keeps the channel in compression: no pressure field drives the flow,
  // and without one the density drift (about −1e-6 Pa in 1 s here) turns the pressure negative.
  // It is kept at the scale of the flow's own stresses, p_b = ρ F L = 1e-4 Pa (twice the wall
  // shear stress). In the momentum equation a uniform p_b acts through the registry of the
  // particle rows sliding over the wall particles, a force ∝ p_b: the steady profile error is
  // 0.72 % of u_max at p_b = 0, 0.81 % at 1e-4 Pa, 1.6 % at 1e-3 Pa, 9.3 % at 1e-2 Pa, and at
  // ρ₀ c₀² (0.7 Pa, the level of the linear equation of state p = c² ρ) the flow runs away.
  st.eos.background_Pa = kRho * kForce * kL;
  st.viscosity_Pa_s = kRho * kNu;
  st.alpha = 0.0;  // laminar viscosity only, as Morris et al.
  // Molteni diffusion: the Fourtakas correction assumes the body force is balanced by a pressure
  // gradient, which along a periodic channel it is not.
  st.diffusion = sph::DensityDiffusion::molteni;
  st.gravity_m_s2 = Vec3(kForce, 0.0, 0.0);
  st.periodic = {true, false, false};
  const double period = 16.0 * dp;  // ≥ 3 neighbour cells of 2h (1 + skin)
  const double wall = std::ceil(st.support_m() / dp) * dp;
  st.domain_lower_m = Vec3(0.0, -wall - 2.0 * dp, -dp);
  st.domain_upper_m = Vec3(period, kL + wall + 2.0 * dp, dp);

  // Walls: the planes y = 0 (normal +y) and y = L (normal −y), a little longer than the period.
  const double z0 = -0.5 * dp, zl = dp;
  geometry::Surface bottom = plate_surface(Vec3(-2.0 * dp, 0.0, z0), Vec3(0.0, 0.0, zl),
                                           Vec3(period + 4.0 * dp, 0.0, 0.0), "bottom");
  geometry::Surface top = plate_surface(Vec3(-2.0 * dp, kL, z0), Vec3(period + 4.0 * dp, 0.0, 0.0),
                                        Vec3(0.0, 0.0, zl), "top");
  sph::LatticeSpec ls;
  ls.dp_m = dp;
  ls.dimension = 2;
  ls.wall_depth_m = st.support_m();
  ls.seed_m = Vec3(0.5 * period, 0.5 * kL, 0.0);
  ls.periodic = st.periodic;
  ls.lower_m = Vec3(0.0, -wall - dp, -0.5 * dp);
  ls.upper_m = Vec3(period, kL + wall + dp, 0.5 * dp);
  const sph::Lattice lattice = sph::build_lattice({&bottom, &top}, ls);
  sph::SphSystem sys(sph::fluid_uniform(lattice.fluid_points_m, lattice.cell_volume, kRho),
                     lattice.walls, {&bottom, &top}, st);
  sys.initialise();

  // A step that divides the first sampling time, so that every time is hit exactly.
  const double dt_stable = sys.stable_dt_s(kUmax);
  const double t0 = times_s.front();
  const double dt = t0 / std::ceil(t0 / dt_stable);
  std::vector<Profile> out;
  double t = 0.0;
  long step = 0;
  for (double target : times_s) {
    const long until = std::lround(target / dt);
    for (; step < until; ++step) sys.step(dt);
    t = static_cast<double>(step) * dt;
    out.push_back(measure(sys, t, dp));
  }
  info = fmt::format("{} rows across: {} particles, c0 {:.3g} m/s, dt {:.3g} s, {} steps",
                     rows_across, sys.fluid().size(), st.eos.c0_m_s, dt, step);
  return out;
}

}  // namespace poiseuille_case

// Dam break (Martin & Moyce 1952, Phil. Trans. R. Soc. A 244:312, n² = 2): a water column a wide
// and 2a high, released at t = 0 in a closed tank, spreads along the floor; the surge front
// Z = x/a, measured from the back wall, against T = t √(2g/a), in 2-D and in a 3-D channel.
//
// Gate-opening shift: yes. The simulated column is released at once; in the experiment the
// column was freed by removing a barrier, which takes a finite time, and the common practice
// (benchmarks.md) adds ΔT = 0.175 to the simulated T before comparing. The test compares Z_sim at
// T − 0.175 with the measured Z at T. Without the shift the simulated front leads the measured
// one by 8–12 % RMS (printed).
//
// Front: the largest x of the largest cluster of fluid particles linked within 1.5 dp (so that
// droplets and thin sprays thrown ahead do not count), plus dp/2, the half width a particle
// stands for (the column starts at Z = 1 exactly).
namespace dam_break_case {

// Martin & Moyce (1952), n² = 2 (benchmarks.md).
constexpr std::array<double, 13> kT = {0.41, 0.84, 1.19, 1.43, 1.63, 1.82, 1.97,
                                       2.20, 2.32, 2.50, 2.64, 2.82, 2.96};
constexpr std::array<double, 13> kZ = {1.11, 1.23, 1.44, 1.67, 1.89, 2.11, 2.33,
                                       2.56, 2.78, 3.00, 3.22, 3.44, 3.67};
constexpr double kGateShiftT = 0.175;
constexpr double kTFirst = 0.8, kTLast = 3.0;  // compared range

// The front of the largest cluster (particles linked when closer than 1.5 dp), plus dp/2.
double front_x(const sph::Fluid& f, double dp) {
  const double link = 1.5 * dp, inv = 1.0 / link;
  const int n = static_cast<int>(f.size());
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  auto key = [](long i, long j, long k) {
    return (i * 73856093L) ^ (j * 19349663L) ^ (k * 83492791L);
  };
  std::unordered_multimap<long, int> grid;
  std::vector<std::array<long, 3>> cell(static_cast<std::size_t>(n));
  for (int a = 0; a < n; ++a) {
    for (int d = 0; d < 3; ++d) cell[a][d] = std::lround(std::floor(f.position_m[a][d] * inv));
    grid.emplace(key(cell[a][0], cell[a][1], cell[a][2]), a);
  }
  for (int a = 0; a < n; ++a)
    for (long di = -1; di <= 1; ++di)
      for (long dj = -1; dj <= 1; ++dj)
        for (long dk = -1; dk <= 1; ++dk) {
          const auto [first, last] =
              grid.equal_range(key(cell[a][0] + di, cell[a][1] + dj, cell[a][2] + dk));
          for (auto it = first; it != last; ++it) {
            const int b = it->second;
            if (b <= a || (f.position_m[a] - f.position_m[b]).squaredNorm() >= link * link)
              continue;
            const int ra = find(a), rb = find(b);
            if (ra != rb) parent[ra] = rb;
          }
        }
  std::vector<int> size(static_cast<std::size_t>(n), 0);
  for (int a = 0; a < n; ++a) ++size[find(a)];
  const int big = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
  double x = f.position_m[big][0];
  for (int a = 0; a < n; ++a)
    if (find(a) == big) x = std::max(x, f.position_m[a][0]);
  return x + 0.5 * dp;
}

struct DamBreakResult {
  std::vector<double> T, Z;  // the simulated front history
  double mass_change = 0.0;
  std::size_t outside = 0;
  std::size_t particles = 0;
  int cells_per_a = 0;
  double dt_s = 0.0;
  long steps = 0;
  int ranks = 1;
};

// The front over ranks: of the fluid gathered on rank 0, known to every rank.
double front_x(const sph::SphSystem& sys, const Comm* comm, double dp) {
  if (!sys.distributed()) return front_x(sys.fluid(), dp);
  const sph::Fluid all = sys.gather_fluid(0);
  return comm->max(comm->rank() == 0 ? front_x(all, dp) : -std::numeric_limits<double>::infinity());
}

// Column a × 2a (× the channel width in 3-D) against the back wall of a tank 5a long and 2.2a
// high; the front meets the far wall after T ≈ 4, past the compared range. Over the ranks of
// `comm`, in slabs of equal length along the tank (x), which the front crosses.
DamBreakResult run_dam_break(int dimension, int cells_per_a, const Comm* comm) {
  const double a = 0.05715;  // 2.25 in, the smaller of Martin & Moyce's columns
  const double dp = a / cells_per_a;
  const double g = kStandardGravity_m_s2;
  const double width_z = a;  // 3-D channel as wide as the column base, walls at both sides
  const Vec3 lo(0.0, 0.0, dimension == 2 ? -0.5 * a : 0.0);
  const Vec3 hi(5.0 * a, 2.2 * a, dimension == 2 ? 0.5 * a : width_z);
  geometry::Surface tank = box_surface(lo, hi, "tank");
  sph::SphSettings st;
  st.dimension = dimension;
  st.dp_m = dp;
  // Mach 0.1 at the free-fall speed of the column's height, √(2 g 2a); the front runs at up to
  // about that speed.
  const double v_fall = std::sqrt(2.0 * g * 2.0 * a);
  st.eos.c0_m_s = 10.0 * v_fall;
  st.viscosity_Pa_s = 1e-3;  // water; α = 0.01 artificial viscosity for stability (default)
  st.diffusion = sph::DensityDiffusion::fourtakas;
  st.domain_lower_m = lo - Vec3::Constant(st.support_m() + dp);
  st.domain_upper_m = hi + Vec3::Constant(st.support_m() + dp);
  sph::LatticeSpec ls;
  ls.dp_m = dp;
  ls.dimension = dimension;
  ls.wall_depth_m = st.support_m();
  ls.seed_m = Vec3(0.5 * a, a, dimension == 2 ? 0.0 : 0.5 * width_z);
  const sph::Lattice lattice = sph::build_lattice({&tank}, ls);
  const auto column =
      sph::points_in_box(lattice.fluid_points_m, Vec3(0.0, 0.0, -1.0), Vec3(a, 2.0 * a, 1.0));
  sph::SphSystem sys(sph::fluid_at_rest(column, lattice.cell_volume, st.eos, st.gravity_m_s2, dp),
                     lattice.walls, {&tank}, st);
  if (comm && comm->size() > 1)
    sys.distribute(*comm, Slabs::uniform(lo[0], hi[0], comm->size()), /*axis=*/0);
  sys.initialise();
  const double mass0 = sys.total_mass_kg();

  const double t_scale = std::sqrt(2.0 * g / a);  // T = t_scale t
  const double dt = sys.stable_dt_s(2.0 * v_fall);
  const long steps = std::lround(kTLast / t_scale / dt);
  const long every = std::max(1L, std::lround(0.02 / t_scale / dt));  // a sample per ΔT = 0.02
  DamBreakResult r;
  r.T.push_back(0.0);
  r.Z.push_back(front_x(sys, comm, dp) / a);
  for (long s = 1; s <= steps; ++s) {
    sys.step(dt);
    if (s % every == 0 || s == steps) {
      r.T.push_back(static_cast<double>(s) * dt * t_scale);
      r.Z.push_back(front_x(sys, comm, dp) / a);
    }
  }
  r.mass_change = sys.total_mass_kg() / mass0 - 1.0;
  long long outside = 0;
  for (std::size_t k = 0; k < sys.fluid().size(); ++k) {
    const Vec3& p = sys.fluid().position_m[k];
    if (sys.is_owned(k) && ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()))
      ++outside;
  }
  r.outside = static_cast<std::size_t>(sys.distributed() ? comm->sum(outside) : outside);
  r.particles = sys.global_particles();
  r.ranks = sys.distributed() ? comm->size() : 1;
  r.cells_per_a = cells_per_a;
  r.dt_s = dt;
  r.steps = steps;
  return r;
}

double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (x <= xs.front()) return ys.front();
  for (std::size_t i = 1; i < xs.size(); ++i)
    if (xs[i] >= x) return ys[i - 1] + (ys[i] - ys[i - 1]) * (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return ys.back();
}

// RMS over the measured points in [0.8, 3.0] of (Z_sim(T − shift) − Z)/Z; the compared points
// go to `lines` when given.
double rms_error(const DamBreakResult& r, double shift, std::vector<std::string>* lines) {
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < kT.size(); ++i) {
    if (kT[i] < kTFirst || kT[i] > kTLast) continue;
    const double z = interpolate(r.T, r.Z, kT[i] - shift);
    if (lines)
      lines->push_back(fmt::format("T {:.2f}: Z sim {:.3f}, measured {:.2f} ({:+.1f} %)", kT[i], z,
                                   kZ[i], 100.0 * (z / kZ[i] - 1.0)));
    sum += (z / kZ[i] - 1.0) * (z / kZ[i] - 1.0);
    ++count;
  }
  return std::sqrt(sum / count);
}

}  // namespace dam_break_case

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
namespace spin_up_case {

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

}  // namespace spin_up_case

// Conservation in the SPH pulp, which the couplings and the torque rely on: mass exactly (particle
// masses never change and no particle is removed), momentum to round-off (every pair force is
// antisymmetric, and the fluid's load on the walls is the exact reaction of the walls' force on
// the fluid), and results that do not depend on the number of threads.
namespace conservation_case {

// Masses in the order of the particles' identities (the system reorders particles).
std::vector<double> masses_by_id(const sph::Fluid& f) {
  std::vector<double> m(f.size(), -1.0);
  for (std::size_t a = 0; a < f.size(); ++a) m[static_cast<std::size_t>(f.id[a])] = f.mass_kg[a];
  return m;
}

// A dam break in a closed tank: a column a wide and 2a high collapses, hits the far wall and
// runs up it, so the walls take large, changing loads.
struct ClosedTank {
  geometry::Surface tank;
  sph::SphSettings st;
  sph::Lattice lattice;
  std::vector<Vec3> column;
  ClosedTank(int dimension, int cells_per_a) {
    const double a = 0.05, dp = a / cells_per_a;
    const Vec3 lo(0.0, 0.0, dimension == 2 ? -0.5 * a : 0.0);
    const Vec3 hi(2.5 * a, 2.2 * a, dimension == 2 ? 0.5 * a : 0.5 * a);
    tank = box_surface(lo, hi, "tank");
    st.dimension = dimension;
    st.dp_m = dp;
    st.eos.c0_m_s = 10.0 * std::sqrt(2.0 * kStandardGravity_m_s2 * 2.0 * a);
    st.diffusion = sph::DensityDiffusion::fourtakas;
    st.shifting = true;  // every term that acts: shifting moves particles, not momentum
    st.domain_lower_m = lo - Vec3::Constant(st.support_m() + dp);
    st.domain_upper_m = hi + Vec3::Constant(st.support_m() + dp);
    sph::LatticeSpec ls;
    ls.dp_m = dp;
    ls.dimension = dimension;
    ls.wall_depth_m = st.support_m();
    ls.seed_m = Vec3(0.5 * a, a, dimension == 2 ? 0.0 : 0.25 * a);
    lattice = sph::build_lattice({&tank}, ls);
    column =
        sph::points_in_box(lattice.fluid_points_m, Vec3(0.0, 0.0, -1.0), Vec3(a, 2.0 * a, 1.0));
  }
  sph::SphSystem system() const {
    return sph::SphSystem(
        sph::fluid_at_rest(column, lattice.cell_volume, st.eos, st.gravity_m_s2, st.dp_m),
        lattice.walls, {&tank}, st);
  }
};

}  // namespace conservation_case

}  // namespace

Report hydrostatic_tank(sph::KernelType kernel, int refine) {
  using namespace hydrostatic_case;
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

Report poiseuille(int refine) {
  using namespace poiseuille_case;
  // Centre-line u/u_max of the series at 0.0225, 0.045, 0.1125, 0.225 s (benchmarks.md); then
  // the steady state at t = 45 × 0.0225 s ≈ 1 s (the slowest mode has decayed to e^−π² ~ 5e-5).
  const std::vector<double> times{0.0225, 0.045, 0.1125, 0.225, 45 * 0.0225};
  const std::vector<double> centre_reference{0.1786, 0.3388, 0.6600, 0.8880, 1.0};
  std::string info;
  const auto profiles = run_poiseuille(20 * refine, times, info);
  Report rep;
  rep.title = fmt::format("SPH plane Poiseuille flow from rest, 2-D, {} rows across", 20 * refine);
  rep.reference = "series solution (Morris, Fox & Zhu 1997, sec. 4.1)";
  rep.lines.push_back(info);
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    const Profile& p = profiles[i];
    rep.lines.push_back(fmt::format(
        "t = {:.4f} s: centre u/u_max SPH {:.4f}, series {:.4f} (table {:.4f}); profile max "
        "error {:.2f} % of u_max; wall drag / M F {:.4f} (series {:.4f})",
        p.t_s, p.centre_sph, p.centre_exact, centre_reference[i], 100.0 * p.max_error, p.drag,
        p.drag_exact));
    rep.series["t_s"].push_back(p.t_s);
    rep.series["centre_u_over_umax"].push_back(p.centre_sph);
    rep.series["centre_series"].push_back(p.centre_exact);
    // The series on the centre line reproduces the table (a check of the series itself).
    rep.checks.push_back(abs_at_most(fmt::format("series centre line - table, t = {:.4g} s", p.t_s),
                                     series_u(0.5 * kL, p.t_s) / kUmax - centre_reference[i],
                                     1e-4));
    rep.checks.push_back(
        at_most(fmt::format("profile max error / u_max, t = {:.4g} s", p.t_s), p.max_error, 0.02));
    // The load on the walls (what couplings and torques read) follows the series' wall shear,
    // to the same 2 % (of the steady load M F) as the profile whose slope sets it; at steady
    // state the walls carry the whole body force.
    rep.checks.push_back(abs_at_most(fmt::format("wall drag / M F - series, t = {:.4g} s", p.t_s),
                                     p.drag - p.drag_exact, 0.02));
  }
  return rep;
}

Report dam_break(int dimension, int refine, const Comm* comm) {
  using namespace dam_break_case;
  const DamBreakResult r = run_dam_break(dimension, (dimension == 2 ? 20 : 10) * refine, comm);
  Report rep;
  rep.title = fmt::format("SPH dam break, n^2 = 2, {}, a = {} dp{}",
                          dimension == 2 ? "2-D" : "3-D channel a wide", r.cells_per_a,
                          r.ranks > 1 ? fmt::format(", {} ranks (slabs along x)", r.ranks) : "");
  rep.reference = "measured surge front Z(T) (Martin & Moyce 1952), T shifted by +0.175";
  rep.lines.push_back(
      fmt::format("{} particles, dt {:.3g} s, {} steps; with the gate shift +{:.3f}:", r.particles,
                  r.dt_s, r.steps, kGateShiftT));
  const double shifted = rms_error(r, kGateShiftT, &rep.lines);
  const double unshifted = rms_error(r, 0.0, nullptr);
  rep.lines.push_back(fmt::format("RMS error {:.2f} % (without the shift {:.2f} %)",
                                  100.0 * shifted, 100.0 * unshifted));
  rep.series["T"] = r.T;
  rep.series["Z"] = r.Z;
  // 5 % RMS (the project's gate): the front, a tongue a few particles thick, is read to within
  // dp, which is 1.4 % (2-D) to 2.7 % (3-D) of Z at the end of the range and 4 to 8 % at its
  // start. (The table's steps in Z of 0.222 = ½ in / 2¼ in suggest Martin & Moyce timed the
  // front at half-inch marks: their scatter is in T.)
  rep.checks.push_back(
      at_most("RMS of Z_sim(T - 0.175) / Z - 1 over 0.8 <= T <= 3", shifted, 0.05));
  // Particle masses never change and none is removed (the sum differs by round-off only, the
  // particles being reordered).
  rep.checks.push_back(abs_at_most("total mass / initial - 1", r.mass_change, 1e-12));
  rep.checks.push_back(at_most("particles outside the tank", static_cast<double>(r.outside), 0.0));
  return rep;
}

Report drum_spin_up(int refine) {
  using namespace spin_up_case;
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

Report conservation(int dimension, int refine) {
  using namespace conservation_case;
  Report rep;
  rep.title = fmt::format("SPH conservation: closed {}-D tank and periodic 3-D box", dimension);
  rep.reference = "exact: mass, and momentum against gravity's and the walls' impulses";
  // Fluid momentum P, gravity impulse M g t and the impulse I the fluid gave the walls (the
  // surface loads integrated with the trapezoidal rule of the kick-drift-kick step) balance:
  // P(t) − P(0) − M g t + I(t) = 0, checked every step against the scale of the impulses
  // exchanged (Σ |load| dt + M |g| t); and the particles and their masses are the ones of the
  // start.
  {
    const int cells = (dimension == 2 ? 20 : 8) * refine;
    const long steps = (dimension == 2 ? 3000L : 600L) * refine;
    ClosedTank tank(dimension, cells);
    sph::SphSystem sys = tank.system();
    sys.initialise();
    const double dt = sys.stable_dt_s(2.0 * std::sqrt(2.0 * kStandardGravity_m_s2 * 0.1));
    const double mass0 = sys.total_mass_kg();
    const std::vector<double> masses0 = masses_by_id(sys.fluid());
    const std::size_t count0 = sys.fluid().size();
    const Vec3 g = tank.st.gravity_m_s2;
    auto wall_load = [&] {
      Vec3 f = Vec3::Zero();
      for (const auto& l : sys.surface_loads()) f += l.force_N;
      return f;
    };
    const Vec3 p0 = sys.total_momentum();
    Vec3 impulse = Vec3::Zero(), load_before = wall_load();
    double scale = 0.0, worst = 0.0, peak_load = 0.0;
    for (long s = 1; s <= steps; ++s) {
      sys.step(dt);
      const Vec3 load = wall_load();
      impulse += 0.5 * dt * (load_before + load);
      scale += 0.5 * dt * (load_before.norm() + load.norm());
      peak_load = std::max(peak_load, load.norm());
      load_before = load;
      const double t = static_cast<double>(s) * dt;
      const Vec3 gravity_impulse = mass0 * t * g;
      const Vec3 imbalance = sys.total_momentum() - p0 - gravity_impulse + impulse;
      worst = std::max(worst, imbalance.norm() / (scale + gravity_impulse.norm()));
    }
    rep.lines.push_back(fmt::format(
        "{}-D closed tank, {} particles, {} steps: peak wall load {:.3g} x weight, largest "
        "momentum imbalance {:.2e} of the impulses exchanged",
        dimension, count0, steps, peak_load / (mass0 * g.norm()), worst));
    // Round-off: the wall reaction and the fluid's gather sum the same pair terms in different
    // orders (≈ 1e-16 each), accumulated over the steps.
    rep.checks.push_back(
        at_most("closed tank: largest |P - P0 - M g t + I| / impulses", worst, 1e-12));
    // The walls were really loaded: the splash on the far wall carries more than the weight.
    rep.checks.push_back(
        at_least("closed tank: peak wall load / weight", peak_load / (mass0 * g.norm()), 1.0));
    rep.checks.push_back(at_most(
        "closed tank: particles gained or lost",
        std::abs(static_cast<double>(sys.fluid().size()) - static_cast<double>(count0)), 0.0));
    rep.checks.push_back(at_most("closed tank: particle masses changed",
                                 masses_by_id(sys.fluid()) == masses0 ? 0.0 : 1.0, 0.0));
  }
  // A fully periodic 3-D box of liquid, no walls, no gravity, random velocities of zero mean:
  // nothing acts from outside, so the total momentum stays zero.
  {
    const int n = 12;  // the period must hold three neighbour cells of 2h (1 + skin) = 3.45 dp
    const double dp = 0.01, side = n * dp;
    sph::SphSettings st;
    st.dimension = 3;
    st.dp_m = dp;
    st.eos.c0_m_s = 10.0;
    st.eos.background_Pa = 0.05 * st.eos.rho0_kg_m3 * st.eos.c0_m_s * st.eos.c0_m_s;
    st.gravity_m_s2 = Vec3::Zero();
    st.viscosity_Pa_s = 1e-3;
    st.alpha = 0.1;  // artificial viscosity active in the colliding streams
    st.shifting = true;
    st.domain_lower_m = Vec3::Zero();
    st.domain_upper_m = Vec3::Constant(side);
    st.periodic = {true, true, true};
    sph::Fluid f;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-0.5, 0.5);  // m/s: Mach 0.05 at most
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const Vec3 jitter(u(rng), u(rng), u(rng));
          f.add(Vec3((i + 0.5) * dp, (j + 0.5) * dp, (k + 0.5) * dp) + 0.1 * dp * jitter,
                Vec3(u(rng), u(rng), u(rng)), 1000.0, 1000.0 * dp * dp * dp);
        }
    Vec3 mean = Vec3::Zero();
    for (const Vec3& v : f.velocity_m_s) mean += v;
    mean /= static_cast<double>(f.size());
    for (Vec3& v : f.velocity_m_s) v -= mean;
    sph::SphSystem sys(std::move(f), sph::WallParticles{}, {}, st);
    sys.initialise();
    const std::vector<double> masses0 = masses_by_id(sys.fluid());
    const double p_scale = sys.total_mass_kg() * 0.5;  // M × the velocity scale
    const double dt = sys.stable_dt_s(1.0);
    double worst = 0.0;
    for (int s = 0; s < 200; ++s) {
      sys.step(dt);
      worst = std::max(worst, sys.total_momentum().norm() / p_scale);
    }
    rep.lines.push_back(
        fmt::format("periodic box, {} particles, 200 steps: largest |P| {:.2e} of M v",
                    sys.fluid().size(), worst));
    rep.checks.push_back(at_most("periodic box: largest |P| / (M v)", worst, 1e-12));
    rep.checks.push_back(at_most("periodic box: particle masses changed",
                                 masses_by_id(sys.fluid()) == masses0 ? 0.0 : 1.0, 0.0));
  }
  return rep;
}

sph::SphState closed_tank_state(int dimension, int cells_per_a, long steps) {
  const conservation_case::ClosedTank tank(dimension, cells_per_a);
  sph::SphSystem sys = tank.system();
  sys.initialise();
  const double dt = sys.stable_dt_s(2.0);
  for (long s = 0; s < steps; ++s) sys.step(dt);
  return sys.state();
}

Report run(const config::Config& cfg) {
  if (!cfg.is_set("verification.case"))
    throw InputError("verification.case", "(missing)",
                     "one of sph_hydrostatic, sph_poiseuille, sph_dam_break, sph_drum_spin_up, "
                     "sph_conservation, sph_dem_buoyancy, sph_dem_floating, sph_dem_momentum, "
                     "sph_dem_settling, sph_fem_plate");
  const std::string& name = cfg.string("verification.case");
  const int refine = static_cast<int>(cfg.integer("verification.refine"));
  const int dimension = static_cast<int>(cfg.integer("verification.dimension"));
  if (name == "sph_hydrostatic")
    return hydrostatic_tank(cfg.string("verification.kernel") == "cubic_spline"
                                ? sph::KernelType::cubic_spline
                                : sph::KernelType::wendland_c2,
                            refine);
  if (name == "sph_poiseuille") return poiseuille(refine);
  if (name == "sph_dam_break") return dam_break(dimension, refine);
  if (name == "sph_drum_spin_up") return drum_spin_up(refine);
  const double spacings = cfg.real("verification.ball_spacings") * refine;
  if (name == "sph_dem_buoyancy") return ball_buoyancy(spacings);
  if (name == "sph_dem_floating") return ball_floating(spacings);
  if (name == "sph_dem_momentum") return ball_momentum(spacings);
  if (name == "sph_dem_settling") return ball_settling(spacings);
  if (name == "sph_dem_settling_stokes") return ball_settling_stokes(spacings);
  if (name == "sph_fem_plate") return elastic_plate(refine);
  return conservation(dimension, refine);
}

}  // namespace millsim::sim::verify
