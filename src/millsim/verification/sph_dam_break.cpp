// The dam break (cases/verification/sph-dam-break-*.toml): the surge front against the measured
// one of Martin & Moyce (1952), on one rank or over ranks.
#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>
#include <vector>

#include "millsim/core/constants.hpp"
#include "millsim/core/slabs.hpp"
#include "millsim/sph/lattice.hpp"
#include "millsim/verification/case_config.hpp"
#include "millsim/verification/cases.hpp"
#include "millsim/verification/surfaces.hpp"

namespace millsim::verification {

namespace {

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

}  // namespace

Report dam_break(int dimension, int refine, const Comm* comm) {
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

Report run_sph_dam_break(const config::Config& cfg) {
  return dam_break(dimension_from(cfg), refine_from(cfg));
}

}  // namespace millsim::verification
