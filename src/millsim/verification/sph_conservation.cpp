// Mass and momentum conservation in the SPH pulp (cases/verification/sph-conservation-*.toml):
// a closed tank and a periodic box, and the closed tank's state for comparisons across threads.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "millsim/core/constants.hpp"
#include "millsim/sph/lattice.hpp"
#include "millsim/verification/case_config.hpp"
#include "millsim/verification/cases.hpp"
#include "millsim/verification/surfaces.hpp"

namespace millsim::verification {

namespace {

// Conservation in the SPH pulp, which the couplings and the torque rely on: mass exactly (particle
// masses never change and no particle is removed), momentum to round-off (every pair force is
// antisymmetric, and the fluid's load on the walls is the exact reaction of the walls' force on
// the fluid), and results that do not depend on the number of threads.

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

}  // namespace

Report conservation(int dimension, int refine) {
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
  const ClosedTank tank(dimension, cells_per_a);
  sph::SphSystem sys = tank.system();
  sys.initialise();
  const double dt = sys.stable_dt_s(2.0);
  for (long s = 0; s < steps; ++s) sys.step(dt);
  return sys.state();
}

Report run_sph_conservation(const config::Config& cfg) {
  return conservation(dimension_from(cfg), refine_from(cfg));
}

}  // namespace millsim::verification
