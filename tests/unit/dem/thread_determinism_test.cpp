// The DEM gathers forces per ball in a fixed order, so a run must give bitwise the same state on
// one thread and on two, and in the balls' spatial storage order the same trajectories as in their
// global order: a random polydisperse packing settling in a slowly turning box.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "millsim/core/parallel.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/geometry/surface.hpp"

namespace {

using millsim::Vec3;
using millsim::geometry::TriangleMesh;
using namespace millsim::dem;

constexpr double kBox_m = 0.06;
constexpr int kSteps = 300;
// Long enough for the spatial order to be renewed after the balls have moved.
constexpr int kLongSteps = 1200;
constexpr double kOmega_rad_s = 2.0;

// Two triangles over the rectangle corner + s u + t v (s, t in [0, 1]), facing along u x v.
TriangleMesh quad(const std::string& name, const Vec3& corner, const Vec3& u, const Vec3& v) {
  return {name, {corner, corner + u, corner + u + v, corner + v}, {{0, 1, 2}, {0, 2, 3}}};
}

// Floor y = 0 and four side walls of the box [0, kBox_m]³, all facing inwards.
std::vector<TriangleMesh> box() {
  const double b = kBox_m;
  const Vec3 ex = b * Vec3::UnitX(), ey = b * Vec3::UnitY(), ez = b * Vec3::UnitZ();
  return {quad("floor", Vec3::Zero(), ez, ex), quad("x0", Vec3::Zero(), ey, ez),
          quad("x1", ex, ez, ey), quad("z0", Vec3::Zero(), ex, ey), quad("z1", ez, ey, ex)};
}

Balls random_packing() {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> radius(0.0035, 0.0045), unit(-1.0, 1.0);
  Balls balls;
  constexpr double spacing = 0.0092;  // > the largest diameter: no initial overlaps
  for (int iy = 0; iy < 6; ++iy)
    for (int iz = 0; iz < 5; ++iz)
      for (int ix = 0; ix < 5; ++ix) {
        const Vec3 p(0.0050 + ix * spacing, 0.0047 + iy * spacing, 0.0050 + iz * spacing);
        balls.add(p, radius(rng), 7800.0, Vec3(unit(rng), unit(rng), unit(rng)),
                  100.0 * Vec3(unit(rng), unit(rng), unit(rng)));
      }
  return balls;
}

struct RunResult {
  Balls balls;
  std::size_t most_pair_contacts = 0, most_wall_contacts = 0;
  long long rebuilds = 0;
  double drive_torque_Nm = 0.0;
  EnergyBudget energy;
};

DemSystem make_system(bool spatial_order) {
  Material soft;  // soft enough for a 4 µs step (t_c/12 at the fastest impacts)
  soft.youngs_modulus_Pa = 5e8;
  soft.poisson_ratio = 0.3;
  soft.density_kg_m3 = 7800.0;
  const PairLaw law = make_pair_law(NormalLaw::hertz, RollingLaw::epsd, soft, soft,
                                    PairProperties{0.5, 0.4, 0.05, 0.3});
  DemSettings settings;
  settings.dt_s = 4e-6;
  settings.domain_lower_m = Vec3::Constant(-0.1);
  settings.domain_upper_m = Vec3::Constant(0.2);
  settings.spatial_order = spatial_order;
  return DemSystem(random_packing(), law, law, box(), settings);
}

void advance(DemSystem& system, int first, int last, RunResult& r) {
  for (int s = first; s <= last; ++s) {
    system.step(kOmega_rad_s * s * system.dt_s(), kOmega_rad_s);
    r.most_pair_contacts = std::max(r.most_pair_contacts, system.pair_contacts());
    r.most_wall_contacts = std::max(r.most_wall_contacts, system.wall_contacts());
  }
}

RunResult result(const DemSystem& system, RunResult r) {
  r.balls = system.gather_balls();  // in global order, whatever the storage order
  r.rebuilds = system.neighbour_rebuilds();
  r.drive_torque_Nm = system.drive_torque_Nm();
  r.energy = system.energy();
  return r;
}

RunResult run(int threads, bool spatial_order = false, int steps = kSteps) {
  millsim::set_thread_count(threads);
  EXPECT_EQ(millsim::thread_count(), threads);
  DemSystem system = make_system(spatial_order);
  system.set_wall_motion(0.0, kOmega_rad_s);
  system.initialise();
  RunResult r;
  advance(system, 1, steps, r);
  return result(system, r);
}

bool bitwise_equal(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

TEST(DemThreads, ResultsDoNotDependOnThreadCount) {
  const int previous = millsim::thread_count();
  const RunResult one = run(1);
  const RunResult two = run(2);
  const RunResult three = run(3);  // more threads than cores: uneven ranges, one per thread
  millsim::set_thread_count(previous);
  EXPECT_TRUE(bitwise_equal(one.balls.position_m, three.balls.position_m));
  EXPECT_TRUE(bitwise_equal(one.balls.velocity_m_s, three.balls.velocity_m_s));
  // The totals are sums over blocks of balls in a fixed order, whatever the split.
  EXPECT_EQ(std::memcmp(&one.drive_torque_Nm, &three.drive_torque_Nm, sizeof(double)), 0);
  EXPECT_EQ(one.energy.dissipated_normal_J, three.energy.dissipated_normal_J);
  EXPECT_EQ(one.energy.dissipated_tangential_J, three.energy.dissipated_tangential_J);
  EXPECT_GT(one.energy.dissipated_normal_J, 0.0);

  // The run must exercise what could break determinism: contacts, walls, list rebuilds.
  EXPECT_GE(one.most_pair_contacts, 10u);
  EXPECT_GE(one.most_wall_contacts, 3u);
  EXPECT_GT(one.rebuilds, 1);

  EXPECT_TRUE(bitwise_equal(one.balls.position_m, two.balls.position_m));
  EXPECT_TRUE(bitwise_equal(one.balls.velocity_m_s, two.balls.velocity_m_s));
  EXPECT_TRUE(bitwise_equal(one.balls.omega_rad_s, two.balls.omega_rad_s));
  EXPECT_TRUE(bitwise_equal(one.balls.force_N, two.balls.force_N));
  EXPECT_EQ(std::memcmp(&one.drive_torque_Nm, &two.drive_torque_Nm, sizeof(double)), 0);
  EXPECT_EQ(one.most_pair_contacts, two.most_pair_contacts);
  EXPECT_EQ(one.rebuilds, two.rebuilds);
  std::printf("[threads] most pair contacts %zu, most wall contacts %zu, rebuilds %lld\n",
              one.most_pair_contacts, one.most_wall_contacts, one.rebuilds);
}

void expect_same_balls(const Balls& a, const Balls& b) {
  EXPECT_TRUE(bitwise_equal(a.position_m, b.position_m));
  EXPECT_TRUE(bitwise_equal(a.velocity_m_s, b.velocity_m_s));
  EXPECT_TRUE(bitwise_equal(a.omega_rad_s, b.omega_rad_s));
  EXPECT_TRUE(bitwise_equal(a.force_N, b.force_N));
}

// Pairs are oriented and gathered by global number, so holding the balls in their cells' order
// changes no trajectory; only the drive torque, a sum over balls, is summed in another order.
TEST(DemSpatialOrder, SameTrajectoriesAsGlobalOrder) {
  const int previous = millsim::thread_count();
  const RunResult numbered = run(1, false, kLongSteps);
  const RunResult spatial = run(1, true, kLongSteps);
  const RunResult spatial_two = run(2, true, kLongSteps);
  millsim::set_thread_count(previous);
  // The order was renewed at least once after the first sort.
  ASSERT_GT(spatial.rebuilds, DemSystem::kSortEveryRebuilds);
  expect_same_balls(numbered.balls, spatial.balls);
  EXPECT_EQ(numbered.rebuilds, spatial.rebuilds);
  EXPECT_EQ(numbered.most_pair_contacts, spatial.most_pair_contacts);
  // The energy ledgers are summed in global order: the same bits.
  EXPECT_EQ(numbered.energy.kinetic_J, spatial.energy.kinetic_J);
  EXPECT_EQ(numbered.energy.elastic_J, spatial.energy.elastic_J);
  EXPECT_EQ(numbered.energy.dissipated_normal_J, spatial.energy.dissipated_normal_J);
  EXPECT_EQ(numbered.energy.dissipated_tangential_J, spatial.energy.dissipated_tangential_J);
  // Reordering a sum of n terms moves it by at most (n − 1) ε Σ|tᵢ| (Higham 2002, eq. 4.4); the
  // wall torques of the 150 balls are each below |Στ| + 1 N m here, a generous Σ|tᵢ|.
  const double sum_bound = 150.0 * (std::abs(numbered.drive_torque_Nm) + 1.0);
  EXPECT_NEAR(spatial.drive_torque_Nm, numbered.drive_torque_Nm,
              149.0 * std::numeric_limits<double>::epsilon() * sum_bound);
  // In spatial order too the thread count changes no bit, totals included.
  expect_same_balls(spatial.balls, spatial_two.balls);
  EXPECT_EQ(std::memcmp(&spatial.drive_torque_Nm, &spatial_two.drive_torque_Nm, sizeof(double)), 0);
}

// A checkpoint keeps the storage order: the restored run continues bit for bit.
TEST(DemSpatialOrder, CheckpointContinuesBitForBit) {
  const int previous = millsim::thread_count();
  millsim::set_thread_count(1);
  DemSystem whole = make_system(true);
  whole.set_wall_motion(0.0, kOmega_rad_s);
  whole.initialise();
  RunResult w;
  advance(whole, 1, kLongSteps / 2, w);
  const DemState saved = whole.state();
  bool reordered = false;
  for (std::size_t b = 0; b < whole.balls().size(); ++b)
    reordered = reordered || whole.global_id(b) != static_cast<millsim::Index>(b);
  EXPECT_TRUE(reordered) << "the balls should be held in another order than their numbers";
  advance(whole, kLongSteps / 2 + 1, kLongSteps, w);

  DemSystem resumed = make_system(true);
  resumed.restore(saved);
  RunResult r;
  advance(resumed, kLongSteps / 2 + 1, kLongSteps, r);
  millsim::set_thread_count(previous);
  const RunResult a = result(whole, w), b = result(resumed, r);
  expect_same_balls(a.balls, b.balls);
  EXPECT_EQ(std::memcmp(&a.drive_torque_Nm, &b.drive_torque_Nm, sizeof(double)), 0);
  EXPECT_EQ(a.energy.dissipated_normal_J, b.energy.dissipated_normal_J);
}

}  // namespace

// The per-ball loops are split over the threads by cost (parallel_for_split): the ranges cover
// every ball once, in order, and each holds a share of the cost within one ball's cost.
TEST(DemThreads, BalancedSplitCoversAllItemsWithEqualShares) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> cost(1.0F, 30.0F);
  std::vector<float> c(1367);
  for (float& x : c) x = cost(rng);
  for (int i = 0; i < 400; ++i) c[static_cast<std::size_t>(i)] *= 4.0F;  // the first are dearer
  double total = 0.0;
  for (float x : c) total += x;
  for (int parts : {1, 2, 3, 8}) {
    const std::vector<std::size_t> split = millsim::balanced_split(c, parts);
    ASSERT_EQ(split.size(), static_cast<std::size_t>(parts) + 1);
    EXPECT_EQ(split.front(), 0u);
    EXPECT_EQ(split.back(), c.size());
    for (int p = 0; p < parts; ++p) {
      ASSERT_LE(split[p], split[p + 1]);
      double share = 0.0;
      for (std::size_t i = split[p]; i < split[p + 1]; ++i) share += c[i];
      EXPECT_NEAR(share, total / parts, 4.0 * 30.0) << parts << " parts, range " << p;
    }
  }
  // Fewer items than parts: empty ranges at the end, nothing lost.
  const std::vector<std::size_t> few = millsim::balanced_split({1.0F, 1.0F}, 4);
  EXPECT_EQ(few.front(), 0u);
  EXPECT_EQ(few.back(), 2u);
}
