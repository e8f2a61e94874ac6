// Unit tests of the SPH parts: kernels, equation of state, lattice generation, periodic bins, and
// the conservation and thread independence of the system on small cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "../../support/sph_cases.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/sph/kernel.hpp"

namespace millsim::sph {
namespace {

// ∫ W dV = 1 (kernel normalisation), by the midpoint rule on a fine grid.
template <class K>
double kernel_integral(const K& k, int dim) {
  const double h = k.h, step = h / (dim == 2 ? 100.0 : 40.0);
  const int n = static_cast<int>(std::ceil(2.0 * h / step));
  double sum = 0.0;
  for (int i = -n; i < n; ++i)
    for (int j = -n; j < n; ++j) {
      const double x = (i + 0.5) * step, y = (j + 0.5) * step;
      if (dim == 2) {
        sum += k.value(std::hypot(x, y)) * step * step;
      } else {
        for (int l = -n; l < n; ++l)
          sum += k.value(std::sqrt(x * x + y * y + (l + 0.5) * step * (l + 0.5) * step)) * step *
                 step * step;
      }
    }
  return sum;
}

TEST(SphKernel, NormalisedIn2DAnd3D) {
  EXPECT_NEAR(kernel_integral(WendlandC2(0.01, 2), 2), 1.0, 1e-4);
  EXPECT_NEAR(kernel_integral(CubicSpline(0.01, 2), 2), 1.0, 1e-4);
  EXPECT_NEAR(kernel_integral(WendlandC2(0.01, 3), 3), 1.0, 1e-3);
  EXPECT_NEAR(kernel_integral(CubicSpline(0.01, 3), 3), 1.0, 1e-3);
}

TEST(SphKernel, GradientFactorIsDerivativeOverR) {
  for (double q : {0.1, 0.5, 0.9, 1.1, 1.5, 1.9}) {
    const double h = 0.02, r = q * h, e = 1e-7 * h;
    const WendlandC2 w(h, 3);
    const CubicSpline c(h, 2);
    EXPECT_NEAR(w.gradient_factor(r), (w.value(r + e) - w.value(r - e)) / (2 * e) / r,
                1e-6 * std::abs(w.gradient_factor(r)));
    EXPECT_NEAR(c.gradient_factor(r), (c.value(r + e) - c.value(r - e)) / (2 * e) / r,
                1e-6 * std::abs(c.gradient_factor(r)));
  }
  EXPECT_EQ(WendlandC2(0.01, 3).value(0.02), 0.0);
  EXPECT_EQ(CubicSpline(0.01, 3).gradient_factor(0.0201), 0.0);
}

TEST(SphTait, InverseEnergyAndSoundSpeed) {
  Tait eos{1000.0, 20.0, 7.0, 50.0};
  for (double rho : {990.0, 1000.0, 1013.0}) {
    EXPECT_NEAR(eos.density(eos.pressure_Pa(rho)), rho, 1e-9);
    // de/dρ = p/ρ² (first law for a barotropic fluid) and c² = dp/dρ.
    const double e = 1e-4;
    EXPECT_NEAR((eos.energy_J_kg(rho + e) - eos.energy_J_kg(rho - e)) / (2 * e),
                eos.pressure_Pa(rho) / (rho * rho), 1e-6);
    const double c = eos.sound_speed_m_s(rho);
    EXPECT_NEAR((eos.pressure_Pa(rho + e) - eos.pressure_Pa(rho - e)) / (2 * e), c * c, 1e-4);
  }
  EXPECT_EQ(eos.pressure_Pa(1000.0), 50.0);
  EXPECT_EQ(eos.energy_J_kg(1000.0), 0.0);
}

TEST(SphLattice, BoxHoldsItsCellsAndWallLayers) {
  // A 0.1 × 0.05 box at dp = 0.01 in 2-D: 10 × 5 fluid points.
  const geometry::Surface box =
      test::box_surface(Vec3(0.0, 0.0, -0.05), Vec3(0.1, 0.05, 0.05), "box");
  LatticeSpec ls;
  ls.dp_m = 0.01;
  ls.dimension = 2;
  ls.wall_depth_m = 0.026;
  ls.seed_m = Vec3(0.05, 0.025, 0.0);
  const Lattice l = build_lattice({&box}, ls);
  EXPECT_EQ(l.fluid_points_m.size(), 50u);
  // Three layers (depths 0.5, 1.5, 2.5 dp < 2.6 dp) round the box, less the three points of each
  // corner block further than the wall depth from both faces' edge: (1.5, 2.5), (2.5, 1.5) and
  // (2.5, 2.5) dp from the corner are 2.9 dp and more away.
  EXPECT_EQ(l.walls.size(), static_cast<std::size_t>((10 + 6) * (5 + 6) - 50 - 4 * 3));
  for (const Vec3& p : l.fluid_points_m) {
    EXPECT_GT(p[0], 0.0);
    EXPECT_LT(p[1], 0.05);
  }
  // Each boundary particle is rebuilt from its triangle exactly where the lattice put it.
  for (std::size_t w = 0; w < l.walls.size(); ++w) {
    const auto& t = box.triangles[l.walls.triangle[w]];
    const Vec3 &a = box.nodes_m[t[0]], &b = box.nodes_m[t[1]], &c = box.nodes_m[t[2]];
    const Vec3 n = (b - a).cross(c - a).normalized();
    const auto& lam = l.walls.weight[w];
    const Vec3 x = lam[0] * a + lam[1] * b + lam[2] * c + l.walls.offset_m[w] * n;
    EXPECT_LT((x - l.walls.position_m[w]).norm(), 1e-12);
    EXPECT_LT(l.walls.offset_m[w], 0.0);
  }
  // Filling: the lowest rows first.
  const auto filled = fill_to_volume(l.fluid_points_m, l.cell_volume, 0.1 * 0.02, Vec3(0, -9.8, 0));
  ASSERT_EQ(filled.size(), 20u);
  for (const Vec3& p : filled) EXPECT_LT(p[1], 0.02);
  // A level filled in part takes its points evenly spread: 25 points are the two lowest rows and
  // every second point of the third, not its first five (a step in the free surface).
  const auto part = fill_to_volume(l.fluid_points_m, l.cell_volume, 0.1 * 0.025, Vec3(0, -9.8, 0));
  ASSERT_EQ(part.size(), 25u);
  std::vector<double> third;
  for (const Vec3& p : part)
    if (p[1] > 0.02) third.push_back(p[0]);
  ASSERT_EQ(third.size(), 5u);
  std::sort(third.begin(), third.end());
  for (std::size_t i = 1; i < third.size(); ++i) EXPECT_NEAR(third[i] - third[i - 1], 0.02, 1e-12);
  EXPECT_THROW(fill_to_volume(l.fluid_points_m, l.cell_volume, 1.0, Vec3(0, -9.8, 0)), Error);
  // A seed outside the walls is refused.
  ls.seed_m = Vec3(0.5, 0.025, 0.0);
  EXPECT_THROW(build_lattice({&box}, ls), Error);
}

TEST(SphCellBins, PeriodicSeparationAndWrap) {
  const CellBins bins(Vec3(0, 0, 0), Vec3(1, 1, 1), 0.2, {true, false, false}, 3);
  EXPECT_NEAR(bins.separation(Vec3(0.95, 0.5, 0.5), Vec3(0.05, 0.5, 0.5))[0], -0.1, 1e-12);
  Vec3 p(1.05, 0.5, 0.5);
  bins.wrap(p);
  EXPECT_NEAR(p[0], 0.05, 1e-12);
  EXPECT_THROW(CellBins(Vec3(0, 0, 0), Vec3(0.3, 1, 1), 0.2, {true, false, false}, 3), Error);
}

// A small periodic box of liquid with random velocities of zero mean and no gravity.
SphSystem periodic_box(unsigned seed) {
  SphSettings st;
  st.dimension = 2;
  st.dp_m = 0.01;
  st.eos.c0_m_s = 10.0;
  st.eos.background_Pa = 1000.0;
  st.gravity_m_s2 = Vec3::Zero();
  st.viscosity_Pa_s = 0.01;
  st.domain_lower_m = Vec3(0, 0, -0.1);
  st.domain_upper_m = Vec3(0.12, 0.12, 0.1);
  st.periodic = {true, true, false};
  Fluid f;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j)
      f.add(Vec3((i + 0.5) * 0.01, (j + 0.5) * 0.01, 0.0), Vec3(u(rng), u(rng), 0.0),
            1000.0 + 2.0 * u(rng), 0.1);
  Vec3 mean = Vec3::Zero();
  for (const Vec3& v : f.velocity_m_s) mean += v;
  mean /= static_cast<double>(f.size());
  for (Vec3& v : f.velocity_m_s) v -= mean;
  return SphSystem(std::move(f), WallParticles{}, {}, st);
}

TEST(SphSystem, PeriodicBoxConservesMassAndMomentum) {
  SphSystem sys = periodic_box(3);
  sys.initialise();
  const double mass = sys.total_mass_kg();
  Vec3 p0 = sys.total_momentum();
  const double scale = mass * 0.05;
  for (int s = 0; s < 200; ++s) sys.step(1e-4);
  EXPECT_EQ(sys.total_mass_kg(), mass);
  // Pair forces are antisymmetric term by term: momentum is kept to round-off.
  EXPECT_LT((sys.total_momentum() - p0).norm(), 1e-12 * scale);
}

TEST(SphSystem, ResultsIndependentOfThreadsAndRestoreContinuesBitForBit) {
  const int threads = thread_count();
  auto run = [](int n, SphState* half) {
    set_thread_count(n);
    SphSystem sys = periodic_box(5);
    sys.initialise();
    for (int s = 0; s < 60; ++s) {
      if (s == 30 && half) *half = sys.state();
      sys.step(1e-4);
    }
    return sys.state();
  };
  SphState half;
  const SphState one = run(1, &half);
  const SphState two = run(2, nullptr);
  set_thread_count(threads);
  EXPECT_EQ(one.fluid.position_m, two.fluid.position_m);
  EXPECT_EQ(one.fluid.density_kg_m3, two.fluid.density_kg_m3);
  SphSystem resumed = periodic_box(5);
  resumed.restore(half);
  for (int s = 30; s < 60; ++s) resumed.step(1e-4);
  EXPECT_EQ(resumed.state().fluid.position_m, one.fluid.position_m);
  EXPECT_EQ(resumed.state().fluid.velocity_m_s, one.fluid.velocity_m_s);
}

// A 2-D tank for the no-penetration tests: the box [lower, upper] (z from −0.05 to 0.05 m), its
// lattice at dp = 10 mm with three layers of boundary particles, and a still liquid without
// gravity (c₀ = 10 m/s) whose particles the walls put back beyond 0.5 dp.
struct GuardedTank2d {
  geometry::Surface box;
  Lattice lattice;
  SphSettings settings;
  GuardedTank2d(double x0, double y0, double x1, double y1)
      : box(test::box_surface(Vec3(x0, y0, -0.05), Vec3(x1, y1, 0.05), "box")) {
    LatticeSpec ls;
    ls.dp_m = 0.01;
    ls.dimension = 2;
    ls.wall_depth_m = 0.03;
    ls.seed_m = Vec3(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0);
    lattice = build_lattice({&box}, ls);
    settings.dimension = 2;
    settings.dp_m = 0.01;
    settings.eos.c0_m_s = 10.0;
    settings.gravity_m_s2 = Vec3::Zero();
    settings.domain_lower_m = Vec3(x0 - 0.05, y0 - 0.05, -0.05);
    settings.domain_upper_m = Vec3(x1 + 0.05, y1 + 0.05, 0.05);
    settings.penetration_limit = 0.5;
  }
};

// No penetration (docs/theory.md §13): a particle found 0.8 dp behind the floor of a tank, moving
// into it, is put back to the limit depth (0.5 dp here) with its velocity into the wall removed,
// and the momentum it lost goes to the wall: over the kick-drift-kick step the fluid's momentum
// changes by −½Δt (L_n + L_n+1) for the boundary particles' loads L plus the correction's impulse,
// exactly.
TEST(SphSystem, ParticleBehindWallIsPutBackAndWallTakesItsMomentum) {
  const GuardedTank2d tank(0.0, 0.0, 0.1, 0.05);
  const geometry::Surface& box = tank.box;
  const Lattice& l = tank.lattice;
  const SphSettings& st = tank.settings;
  Fluid f = fluid_uniform(l.fluid_points_m, l.cell_volume, st.eos.rho0_kg_m3);
  std::size_t k = 0;  // a particle of the bottom row, away from the side walls
  for (std::size_t a = 0; a < f.size(); ++a)
    if (std::abs(f.position_m[a][0] - 0.045) < 1e-9 && f.position_m[a][1] < 0.01) k = a;
  f.position_m[k][1] = -0.008;
  f.velocity_m_s[k] = Vec3(0.1, -0.2, 0.0);
  SphSystem sys(std::move(f), l.walls, {&box}, st);
  sys.initialise();
  auto load = [&] { return sys.surface_loads()[0].force_N; };
  const Vec3 p0 = sys.total_momentum(), l0 = load();
  const double dt = 1e-5;
  sys.step(dt);
  ASSERT_EQ(sys.wall_corrections(), 1);
  ASSERT_EQ(sys.last_wall_corrections().size(), 1u);
  const WallGuardLoad& g = sys.last_wall_corrections()[0];
  std::size_t moved = 0;
  for (std::size_t a = 0; a < sys.fluid().size(); ++a)
    if (sys.fluid().id[a] == static_cast<std::int64_t>(k)) moved = a;
  EXPECT_NEAR(sys.fluid().position_m[moved][1], -0.5 * st.dp_m, 1e-12);
  // The impulse is the particle's velocity into the floor, taken by the floor (downwards).
  EXPECT_LT(g.force_N[1], 0.0);
  EXPECT_NEAR(g.force_N[0], 0.0, 1e-12 * std::abs(g.force_N[1]));
  const Vec3 l1_sph = load() - g.force_N;
  const Vec3 expected = p0 - 0.5 * dt * (l0 + l1_sph) - dt * g.force_N;
  EXPECT_LT((sys.total_momentum() - expected).norm(), 1e-12 * (dt * g.force_N).norm());
}

// The outer radial bound (SphSystem::set_outer_radius, docs/theory.md §13): a particle in front
// of every wall but beyond the bound is put back onto it radially, its outward velocity relative
// to the wall removed, and the wall takes the momentum exactly as for a triangle's correction.
// 2-D box of 0.2 m about the z axis, dp = 10 mm, the bound at 0.13 m + 0.45 dp = 0.1345 m (the
// box's corner particles lie at 0.1344 m); the corner particle moved to (0.097, 0.097), 0.3 dp
// in front of both walls (within their limit of 0.5 dp) and 0.1372 m from the axis. Without the
// bound it is left alone.
TEST(SphSystem, ParticleBeyondTheOuterRadiusIsPutBackRadially) {
  const GuardedTank2d tank(-0.1, -0.1, 0.1, 0.1);
  const geometry::Surface& box = tank.box;
  const Lattice& l = tank.lattice;
  const SphSettings& st = tank.settings;
  for (const bool bounded : {true, false}) {
    Fluid f = fluid_uniform(l.fluid_points_m, l.cell_volume, st.eos.rho0_kg_m3);
    std::size_t k = 0;
    for (std::size_t a = 0; a < f.size(); ++a)
      if ((f.position_m[a] - Vec3(0.095, 0.095, 0.0)).norm() < 1e-9) k = a;
    ASSERT_NEAR(f.position_m[k][0], 0.095, 1e-9);
    f.position_m[k] = Vec3(0.097, 0.097, 0.0);
    f.velocity_m_s[k] = Vec3(0.3, 0.1, 0.0);
    SphSystem sys(std::move(f), l.walls, {&box}, st);
    if (bounded) sys.set_outer_radius(0.13, 0.45, 1);
    sys.initialise();
    const Vec3 p0 = sys.total_momentum(), l0 = sys.surface_loads()[0].force_N;
    const double dt = 1e-5;
    sys.step(dt);
    std::size_t moved = 0;
    for (std::size_t a = 0; a < sys.fluid().size(); ++a)
      if (sys.fluid().id[a] == static_cast<std::int64_t>(k)) moved = a;
    const Vec3& x = sys.fluid().position_m[moved];
    if (!bounded) {
      EXPECT_EQ(sys.wall_corrections(), 0);
      EXPECT_NEAR((x - Vec3(0.097 + 0.3 * dt, 0.097 + 0.1 * dt, 0.0)).norm(), 0.0, 1e-6);
      continue;
    }
    ASSERT_EQ(sys.wall_corrections(), 1);
    const WallGuardLoad& g = sys.last_wall_corrections()[0];
    EXPECT_NEAR(std::hypot(x[0], x[1]), 0.1345, 1e-12);
    // Radially: the angle of the drifted position is kept.
    const double angle = std::atan2(0.097 + 0.1 * dt, 0.097 + 0.3 * dt);
    EXPECT_NEAR(std::atan2(x[1], x[0]), angle, 1e-6);
    const Vec3 radial(std::cos(angle), std::sin(angle), 0.0);
    EXPECT_NEAR(sys.fluid().velocity_m_s[moved].dot(radial), 0.0, 1e-3);
    // The contact point on the bound's radius, the impulse outward along the radius.
    EXPECT_NEAR(std::hypot(g.point_m[0], g.point_m[1]), 0.13, 1e-12);
    EXPECT_GT(g.force_N.dot(radial), 0.0);
    EXPECT_NEAR((g.force_N - g.force_N.dot(radial) * radial).norm(), 0.0, 1e-9 * g.force_N.norm());
    const Vec3 l1_sph = sys.surface_loads()[0].force_N - g.force_N;
    const Vec3 expected = p0 - 0.5 * dt * (l0 + l1_sph) - dt * g.force_N;
    EXPECT_LT((sys.total_momentum() - expected).norm(), 1e-12 * (dt * g.force_N).norm());
  }
}

// A particle caught between two walls (two surfaces within its kernel) beyond the density limit
// is held at the limit and counted; one next to a single wall compressed beyond it stops the run,
// and one in tension next to a wall is held at the lower limit.
// A 2-D liquid without gravity in a box well beyond the particles (c₀ = 10 m/s).
SphSettings still_2d(double dp) {
  SphSettings st;
  st.dimension = 2;
  st.dp_m = dp;
  st.eos.c0_m_s = 10.0;
  st.gravity_m_s2 = Vec3::Zero();
  st.domain_lower_m = Vec3(-0.2, -0.2, -0.05);
  st.domain_upper_m = Vec3(0.3, 0.3, 0.05);
  return st;
}

// Two boxes side by side, 1.5 dp apart (the gap between their facing walls), and the boundary
// particles of the left box alone and of both (surface 0 the left, 1 the right; the boxes' fluid
// lattices are not used).
struct TwoBoxes {
  geometry::Surface left = test::box_surface(Vec3(-0.1, 0.0, -0.05), Vec3(0.0, 0.1, 0.05), "l");
  geometry::Surface right = test::box_surface(Vec3(0.015, 0.0, -0.05), Vec3(0.115, 0.1, 0.05), "r");
  WallParticles one, both;
  explicit TwoBoxes(double dp) {
    LatticeSpec ls;
    ls.dp_m = dp;
    ls.dimension = 2;
    ls.wall_depth_m = 0.03;
    ls.seed_m = Vec3(-0.05, 0.05, 0.0);
    one = build_lattice({&left}, ls).walls;
    both = one;
    ls.seed_m = Vec3(0.065, 0.05, 0.0);
    WallParticles w2 = build_lattice({&right}, ls).walls;
    for (auto& s : w2.surface) s = 1;
    both.append(w2);
  }
};

TEST(SphSystem, ParticleCaughtBetweenTwoWallsIsHeldAtTheDensityLimit) {
  const double dp = 0.01;
  const TwoBoxes boxes(dp);
  SphSettings st = still_2d(dp);
  for (bool between : {true, false}) {
    // The boundary particles of both boxes, or of one only.
    const WallParticles& walls = between ? boxes.both : boxes.one;
    std::vector<const geometry::Surface*> surfaces{&boxes.left};
    if (between) surfaces.push_back(&boxes.right);
    Fluid f;
    const double rho = 1000.0 * 1.2;  // 20 % compressed: beyond the 10 % limit
    f.add(Vec3(0.0075, 0.05, 0.0), Vec3::Zero(), rho, 1000.0 * dp * dp);
    // The walls here are boxes' outsides: their normals face away from the gap's particle, so
    // the no-penetration condition is off for this test of the density alone.
    st.penetration_limit = -1.0;
    SphSystem sys(std::move(f), walls, surfaces, st);
    sys.initialise();
    if (between) {
      sys.step(1e-5);
      EXPECT_EQ(sys.density_holds(), 1);
      EXPECT_NEAR(sys.fluid().density_kg_m3[0], 1000.0 * (1.0 + st.density_hold_variation), 1e-6);
    } else {
      EXPECT_THROW(sys.step(1e-5), InstabilityError);
      // In tension next to a wall it is held at the lower limit (a pressure floor).
      SphSystem stretched(sys.fluid(), walls, surfaces, st);
      stretched.mutable_fluid().density_kg_m3[0] = 800.0;
      stretched.initialise();
      stretched.step(1e-5);
      EXPECT_EQ(stretched.density_holds(), 1);
      EXPECT_NEAR(stretched.fluid().density_kg_m3[0], 1000.0 * (1.0 - st.density_hold_variation),
                  1e-6);
    }
  }
}

// The hold level and the stop level apart (pulp.density_hold_variation 0.05, the stop at 0.25):
// the caught particle 20 % compressed is held at 5 %; the same particle by one wall only, 20 %
// compressed, is within the stop level and goes on unheld; at 30 % it stops the run.
TEST(SphSystem, HoldLevelAndStopLevelAreApart) {
  const double dp = 0.01;
  const TwoBoxes boxes(dp);
  const geometry::Surface &left = boxes.left, &right = boxes.right;
  const WallParticles &one = boxes.one, &two = boxes.both;
  SphSettings st = still_2d(dp);
  st.density_hold_variation = 0.05;
  st.max_density_variation = 0.25;
  st.penetration_limit = -1.0;  // the boxes' outsides: see the test above
  auto system = [&](const WallParticles& walls, std::vector<const geometry::Surface*> surfaces,
                    double rho) {
    Fluid f;
    f.add(Vec3(0.0075, 0.05, 0.0), Vec3::Zero(), rho, 1000.0 * dp * dp);
    SphSystem sys(std::move(f), walls, std::move(surfaces), st);
    sys.initialise();
    return sys;
  };
  SphSystem caught = system(two, {&left, &right}, 1200.0);
  caught.step(1e-5);
  EXPECT_EQ(caught.density_holds(), 1);
  EXPECT_NEAR(caught.fluid().density_kg_m3[0], 1050.0, 1e-6);
  SphSystem by_one = system(one, {&left}, 1200.0);
  EXPECT_NO_THROW(by_one.step(1e-5));
  EXPECT_EQ(by_one.density_holds(), 0);
  EXPECT_GT(by_one.fluid().density_kg_m3[0], 1150.0);
  SphSystem too_far = system(one, {&left}, 1300.0);
  EXPECT_THROW(too_far.step(1e-5), InstabilityError);
}

// A particle caught in a corner of one surface (two of its faces at 90°, as the shell and a
// lifter's face) is held like one between two surfaces; next to one face alone it is not (the
// test above).
TEST(SphSystem, ParticleCaughtInACornerOfOneSurfaceIsHeldAtTheDensityLimit) {
  const double dp = 0.01;
  const geometry::Surface box =
      test::box_surface(Vec3(-0.1, 0.0, -0.05), Vec3(0.0, 0.1, 0.05), "b");
  LatticeSpec ls;
  ls.dp_m = dp;
  ls.dimension = 2;
  ls.wall_depth_m = 0.03;
  ls.seed_m = Vec3(-0.05, 0.05, 0.0);
  const WallParticles walls = build_lattice({&box}, ls).walls;
  SphSettings st = still_2d(dp);
  st.penetration_limit = -1.0;  // the box's outside: see the test above
  Fluid f;
  // 0.75 dp off the side face x = 0 and off the top face y = 0.1, at their common edge.
  f.add(Vec3(0.0075, 0.1075, 0.0), Vec3::Zero(), 1200.0, 1000.0 * dp * dp);
  SphSystem sys(std::move(f), walls, {&box}, st);
  sys.initialise();
  sys.step(1e-5);
  EXPECT_EQ(sys.density_holds(), 1);
  EXPECT_NEAR(sys.fluid().density_kg_m3[0], 1000.0 * (1.0 + st.density_hold_variation), 1e-6);
}

// The pressure floor (docs/theory.md §14): a particle 20 % stretched in a free 9 × 9 patch, at
// its corner or at its centre, is held at the lower density limit (the liquid cavitates); one
// 20 % compressed at the centre, with no walls near, stops the run (the flow would be too fast
// for the speed of sound).
TEST(SphSystem, StretchedParticleIsHeldAtTheFloorCompressedInTheOpenStops) {
  const double dp = 0.01;
  SphSettings st = still_2d(dp);
  for (const auto& [particle, rho] : {std::pair{0, 800.0}, {40, 800.0}, {40, 1200.0}}) {
    Fluid f;
    for (int i = 0; i < 9; ++i)
      for (int j = 0; j < 9; ++j)
        f.add(Vec3(i * dp, j * dp, 0.0), Vec3::Zero(), 1000.0, 1000.0 * dp * dp);
    f.density_kg_m3[static_cast<std::size_t>(particle)] = rho;
    SphSystem sys(std::move(f), WallParticles{}, {}, st);
    sys.initialise();
    if (rho < 1000.0) {
      sys.step(1e-5);
      EXPECT_EQ(sys.density_holds(), 1);
      double lowest = 1e9;
      for (double r : sys.fluid().density_kg_m3) lowest = std::min(lowest, r);
      EXPECT_NEAR(lowest, 1000.0 * (1.0 - st.density_hold_variation), 1e-6);
    } else {
      EXPECT_THROW(sys.step(1e-5), InstabilityError);
    }
  }
}

TEST(SphSystem, NonFiniteStateStopsWithDiagnosis) {
  SphSystem sys = periodic_box(7);
  sys.initialise();
  sys.mutable_fluid().velocity_m_s[3] = Vec3(std::nan(""), 0, 0);
  try {
    sys.step(1e-4);
    FAIL() << "no instability reported";
  } catch (const InstabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace millsim::sph
