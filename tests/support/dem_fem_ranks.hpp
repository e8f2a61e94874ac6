// Balls on the FE structure over ranks (DEM-FEM), for tests/mpi (mpirun) and the in-process ranks
// of the unit tests (tests/support/thread_comm.hpp, under the sanitizers): steel balls rolling on
// a steel plate clamped underneath and tilted by 10 degrees along z, several of them across the
// slab cut at the plate's middle, so that they change rank while in contact. Rolling down the
// slope takes a static friction force, (2/7) m g sin(theta), that only the contact's tangential
// spring holds: a history left behind at a migration drops it for the steps the spring takes to
// build up again, and the balls that crossed end some 4e-10 m away from one rank's positions
// (measured), hundreds of times the tolerance. Against one rank: the balls' contacts are evaluated
// by their owners exactly as one rank evaluates them, but a node the contacts of two ranks load
// sums the two shares in another order than one rank sums the balls, so the structure's motion, and
// through it the balls', departs from one rank's by round-off only.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "fem_box.hpp"
#include "millsim/core/comm.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/core/slabs.hpp"
#include "millsim/coupling/dem_fem.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/fem/system.hpp"
#include "dem_fem_pair.hpp"

namespace millsim::test {

struct BallsOnPlate {
  static constexpr double kSide_m = 0.2, kThickness_m = 0.01, kRadius_m = 0.006;
  static constexpr int kBalls = 6;
  std::unique_ptr<fem::FeSystem> fe;
  std::unique_ptr<dem::DemSystem> dem;
  std::unique_ptr<coupling::DemFemContact> contact;
  std::unique_ptr<test::DemFemPair> stepper;
  Vec3 gravity_ = Vec3::Zero();

  BallsOnPlate() {
    const double slope = 10.0 * kPi / 180.0;  // the plate tilted along z
    gravity_ = Vec3(0.0, -9.80665 * std::cos(slope), 9.80665 * std::sin(slope));
    Box box = box_mesh(10, 1, 10, Vec3(kSide_m, kThickness_m, kSide_m));
    box.mesh.face_sets[fem::kDrivenSet] = box.mesh.face_sets.at("y0");  // clamped underneath
    fem::Material steel;
    steel.youngs_modulus_Pa = 210e9;
    steel.poisson_ratio = 0.3;
    steel.density_kg_m3 = 7850.0;
    fem::FeSettings fe_settings;
    fe_settings.gravity_m_s2 = gravity_;
    fe = std::make_unique<fem::FeSystem>(box.mesh, steel, steel, fe_settings);

    dem::Material ball;
    ball.name = "steel";
    ball.youngs_modulus_Pa = 210e9;
    ball.poisson_ratio = 0.3;
    ball.density_kg_m3 = 7850.0;
    dem::PairProperties pair;
    pair.restitution = 0.5;
    pair.sliding_friction = 0.3;
    const dem::PairLaw law =
        dem::make_pair_law(dem::NormalLaw::hertz, dem::RollingLaw::none, ball, ball, pair);
    // Resting on the plate (at about the static overlap, 3e-8 m) and rolling without slipping: a
    // row across the cut at z = 0.1 m at 0.3 to 0.6 m/s along z, and two along x beside it.
    dem::Balls balls;
    const double y = kThickness_m + kRadius_m - 3e-8;
    for (int i = 0; i < 4; ++i) {
      const double v = (i % 2 ? -1.0 : 1.0) * (0.3 + 0.1 * i);
      balls.add(Vec3(0.03 + 0.035 * i, y, 0.5 * kSide_m + (i % 2 ? 1.0 : -1.0) * 0.0008 * (i + 1)),
                kRadius_m, ball.density_kg_m3, Vec3(0.0, 0.0, v), Vec3(v / kRadius_m, 0.0, 0.0));
    }
    for (const double x : {0.05, 0.15}) {
      const double v = x < 0.1 ? 0.4 : -0.4;
      balls.add(Vec3(x, y, 0.5 * kSide_m + (x < 0.1 ? 0.003 : -0.003)), kRadius_m,
                ball.density_kg_m3, Vec3(v, 0.0, 0.0), Vec3(0.0, 0.0, -v / kRadius_m));
    }
    dem::DemSettings settings;
    settings.gravity_m_s2 = gravity_;
    settings.dt_s = 1e-6;
    settings.domain_lower_m = Vec3(-0.1, -0.1, -0.1);
    settings.domain_upper_m = Vec3(0.3, 0.3, 0.3);
    dem = std::make_unique<dem::DemSystem>(balls, law, law, std::vector<geometry::TriangleMesh>{},
                                           settings);
    contact = std::make_unique<coupling::DemFemContact>(law, fe->contact_surface(), balls.size(),
                                                        kRadius_m);
  }

  void spread(const Comm& comm) {
    const Slabs slabs = Slabs::uniform(0.0, kSide_m, comm.size());
    dem->distribute(comm, slabs);
    fe->distribute(comm, slabs, /*axis=*/2, dem->halo_m() + kSide_m / 10.0);
    contact->distribute(comm);
  }

  void run(long steps) {
    fe->initialise(0.0, 0.0);
    stepper = std::make_unique<test::DemFemPair>(*dem, *fe, *contact);
    stepper->initialise();
    for (long s = 0; s < steps; ++s) stepper->step();
  }
};

struct BallsOnPlateRun {
  dem::Balls balls;  // every ball, in global order
  coupling::DemFemEnergy contact;
  std::size_t contacts = 0;
  double structure_kinetic_J = 0.0;
  long long rebuilds = 0;
};

inline BallsOnPlateRun run_balls_on_plate(BallsOnPlate& p, long steps) {
  p.run(steps);
  return {p.dem->gather_balls(-1), p.contact->energy(), p.contact->contacts(),
          p.fe->energy().kinetic_J, p.dem->neighbour_rebuilds()};
}

// Over the ranks of comm (slabs along z, cut through the row of balls): every ball present once,
// in contact with the plate throughout, and at one rank's position and velocity to round-off;
// the contacts' energies and the structure's agree to round-off.
inline void expect_one_rank_balls_on_plate(const Comm& comm, const BallsOnPlateRun& reference,
                                           long steps) {
  BallsOnPlate p;
  p.spread(comm);
  const BallsOnPlateRun r = run_balls_on_plate(p, steps);
  ASSERT_EQ(r.balls.size(), reference.balls.size());
  ASSERT_EQ(r.balls.size(), static_cast<std::size_t>(BallsOnPlate::kBalls));
  EXPECT_GT(reference.rebuilds, 2);  // balls moved far enough to change rank
  EXPECT_EQ(r.rebuilds, reference.rebuilds);
  EXPECT_EQ(r.contacts, reference.contacts);
  EXPECT_EQ(reference.contacts, static_cast<std::size_t>(BallsOnPlate::kBalls));
  if (comm.size() > 1) {
    // The row crossed the cut: balls that started on one side ended on the other.
    int crossed = 0;
    for (int i = 0; i < 4; ++i)
      crossed += (reference.balls.position_m[i].z() > 0.5 * BallsOnPlate::kSide_m) != (i % 2 == 1);
    EXPECT_GE(crossed, 3);
  }
  for (std::size_t b = 0; b < r.balls.size(); ++b) {
    EXPECT_LT((r.balls.position_m[b] - reference.balls.position_m[b]).norm(), 1e-12)
        << "ball " << b;
    EXPECT_LT((r.balls.velocity_m_s[b] - reference.balls.velocity_m_s[b]).norm(), 1e-9)
        << "ball " << b;
    EXPECT_LT((r.balls.omega_rad_s[b] - reference.balls.omega_rad_s[b]).norm(), 1e-7)
        << "ball " << b;
  }
  const auto near = [](double a, double b) {
    return std::abs(a - b) <= 1e-9 * std::abs(b) + 1e-15;
  };
  EXPECT_TRUE(near(r.contact.dissipated_tangential_J, reference.contact.dissipated_tangential_J))
      << r.contact.dissipated_tangential_J << " vs " << reference.contact.dissipated_tangential_J;
  EXPECT_TRUE(near(r.contact.dissipated_normal_J, reference.contact.dissipated_normal_J));
  EXPECT_TRUE(near(r.contact.elastic_J, reference.contact.elastic_J));
  EXPECT_TRUE(near(r.contact.work_on_balls_J, reference.contact.work_on_balls_J))
      << r.contact.work_on_balls_J << " vs " << reference.contact.work_on_balls_J;
  EXPECT_TRUE(near(r.structure_kinetic_J, reference.structure_kinetic_J));
}

}  // namespace millsim::test
