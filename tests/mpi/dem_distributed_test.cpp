// The DEM over ranks (run under `mpirun -np 2`, and on one rank): a random polydisperse charge
// tumbling in a turning closed box, its balls crossing the cut between the slabs many times. A pair
// across the cut is evaluated in the order of global numbers on both ranks and forces are summed
// per ball in that order, so the trajectories must be those of one rank bit for bit; the ball
// count and mass are conserved exactly at every rebuild; sums over balls (drive torque, energies)
// agree to round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/geometry/box.hpp"
#include "millsim/parallel/mpi.hpp"

namespace {

using millsim::Vec3;
using namespace millsim::dem;

constexpr double kHalfWidth_m = 0.03;
constexpr double kLength_m = 0.12;
constexpr double kOmega_rad_s = 4.0;
constexpr int kSteps = 6000;

Balls random_charge() {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> radius(0.0035, 0.0045), unit(-1.0, 1.0);
  Balls balls;
  constexpr double spacing = 0.0095;  // > the largest diameter: no initial overlaps
  for (int iz = 0; iz < 12; ++iz)
    for (int iy = 0; iy < 4; ++iy)
      for (int ix = 0; ix < 5; ++ix) {
        const Vec3 p(-0.024 + ix * 0.012, -0.025 + iy * 0.012, 0.006 + iz * spacing);
        balls.add(p, radius(rng), 7800.0, 2.0 * Vec3(unit(rng), unit(rng), unit(rng)),
                  50.0 * Vec3(unit(rng), unit(rng), unit(rng)));
      }
  return balls;
}

DemSystem make_system() {
  Material soft;  // soft enough for a 4 µs step at these speeds
  soft.youngs_modulus_Pa = 5e8;
  soft.poisson_ratio = 0.3;
  soft.density_kg_m3 = 7800.0;
  const PairLaw law = make_pair_law(NormalLaw::hertz, RollingLaw::epsd, soft, soft,
                                    PairProperties{0.5, 0.4, 0.05, 0.3});
  DemSettings settings;
  settings.dt_s = 4e-6;
  settings.domain_lower_m = Vec3(-0.1, -0.1, -0.05);
  settings.domain_upper_m = Vec3(0.1, 0.1, 0.2);
  std::vector<millsim::geometry::TriangleMesh> walls = {millsim::geometry::closed_box(
      Vec3(-kHalfWidth_m, -kHalfWidth_m, 0.0), Vec3(kHalfWidth_m, kHalfWidth_m, kLength_m), "box")};
  return DemSystem(random_charge(), law, law, std::move(walls), settings);
}

struct Trace {
  std::vector<double> torque_Nm;
  std::vector<std::uint8_t> crossed;  // per ball: its centre was in another slab than at the start
  std::vector<std::size_t> pair_contacts;
  EnergyBudget energy;
  long long rebuilds = 0;
};

Trace run(DemSystem& system, bool check_counts, const millsim::Slabs& slabs) {
  system.set_wall_motion(0.0, kOmega_rad_s);
  system.initialise();
  Trace t;
  const Balls start = random_charge();
  t.crossed.assign(start.size(), 0);
  const long long first_rebuilds = system.neighbour_rebuilds();
  for (int s = 1; s <= kSteps; ++s) {
    system.step(kOmega_rad_s * s * system.dt_s(), kOmega_rad_s);
    t.torque_Nm.push_back(system.drive_torque_Nm());
    t.pair_contacts.push_back(system.pair_contacts());
    if (check_counts) {
      EXPECT_EQ(system.global_ball_count(), start.size()) << "step " << s;
    } else {
      for (std::size_t b = 0; b < start.size(); ++b)
        t.crossed[b] |=
            slabs.owner(system.balls().position_m[b].z()) != slabs.owner(start.position_m[b].z());
    }
  }
  t.energy = system.energy();
  t.rebuilds = system.neighbour_rebuilds() - first_rebuilds;
  return t;
}

TEST(DistributedDem, TrajectoriesAreThoseOfOneRankBitForBit) {
  const millsim::Comm& comm = millsim::parallel::world();
  const millsim::Slabs slabs = millsim::Slabs::uniform(0.0, kLength_m, comm.size());
  DemSystem serial = make_system();
  const Trace reference = run(serial, false, slabs);

  DemSystem spread = make_system();
  spread.distribute(comm, slabs);
  const Trace trace = run(spread, true, slabs);
  ASSERT_GT(trace.rebuilds, 10) << "the balls must move enough to migrate";
  EXPECT_EQ(trace.rebuilds, reference.rebuilds);

  // Each rank held a share, and ghosts whenever there is more than one rank.
  if (comm.size() > 1) {
    EXPECT_LT(spread.owned_count(), serial.balls().size());
    EXPECT_GT(spread.balls().size(), spread.owned_count());
  }

  const Balls all = spread.gather_balls(0);
  if (comm.rank() == 0) {
    const Balls& ref = serial.balls();
    ASSERT_EQ(all.size(), ref.size());
    double mass = 0.0, ref_mass = 0.0;
    int crossed = 0;
    for (std::size_t b = 0; b < ref.size(); ++b) {
      ASSERT_EQ(all.position_m[b], ref.position_m[b]) << "ball " << b;
      ASSERT_EQ(all.velocity_m_s[b], ref.velocity_m_s[b]) << "ball " << b;
      ASSERT_EQ(all.omega_rad_s[b], ref.omega_rad_s[b]) << "ball " << b;
      mass += all.mass_kg[b];
      ref_mass += ref.mass_kg[b];
      crossed += reference.crossed[b];
    }
    EXPECT_EQ(mass, ref_mass);
    if (comm.size() > 1) {
      EXPECT_GE(crossed, 10) << "balls must have changed slab";
    }
  }
  // Sums over balls in another order: equal to round-off.
  for (std::size_t s = 0; s < reference.torque_Nm.size(); ++s) {
    EXPECT_NEAR(trace.torque_Nm[s], reference.torque_Nm[s],
                1e-9 * (1e-3 + std::abs(reference.torque_Nm[s])))
        << "step " << s + 1;
    EXPECT_EQ(trace.pair_contacts[s], reference.pair_contacts[s]) << "step " << s + 1;
  }
  const auto near = [](double a, double b) {
    return std::abs(a - b) <= 1e-9 * (1e-9 + std::abs(b));
  };
  EXPECT_TRUE(near(trace.energy.kinetic_J, reference.energy.kinetic_J));
  EXPECT_TRUE(near(trace.energy.potential_J, reference.energy.potential_J));
  EXPECT_TRUE(near(trace.energy.elastic_J, reference.energy.elastic_J));
  EXPECT_TRUE(near(trace.energy.drive_work_J, reference.energy.drive_work_J));
  EXPECT_TRUE(near(trace.energy.dissipated_normal_J, reference.energy.dissipated_normal_J));
  EXPECT_TRUE(near(trace.energy.dissipated_tangential_J, reference.energy.dissipated_tangential_J));
  EXPECT_TRUE(near(trace.energy.dissipated_rolling_J, reference.energy.dissipated_rolling_J));
}

}  // namespace

int main(int argc, char** argv) {
  millsim::parallel::Environment mpi(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  // Only rank 0 reports; every rank runs and asserts.
  if (millsim::parallel::world().rank() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int failed = RUN_ALL_TESTS();
  // A failure on any rank fails the run.
  const double any_failed = millsim::parallel::world().max(failed != 0 ? 1.0 : 0.0);
  return any_failed > 0.0 ? 1 : 0;
}
