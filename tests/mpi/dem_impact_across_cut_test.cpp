// Chung & Ooi (2011) test 1 with the two spheres on different ranks: the head-on elastic impact of
// two glass spheres at ±10 m/s whose contact point lies on the cut between the slabs. Peak force
// and contact duration against Hertz theory, with the tolerance of the one-rank verification
// (tests/verification/dem_chung_ooi_test.cpp: 2 %, measured ~1e-4 at t_c/200), and the elastic
// rebound.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../verification/dem_impact.hpp"
#include "millsim/parallel/mpi.hpp"

namespace {

using millsim::Vec3;
using namespace millsim::dem;
using namespace millsim::dem::testing;

constexpr double kHertzTolerance = 0.02;
constexpr double kElasticRebound = 1e-4;
constexpr double kStepsPerContact = 200.0;

TEST(DistributedDem, HeadOnImpactAcrossTheCutMatchesHertz) {
  const millsim::Comm& comm = millsim::parallel::world();
  const Material glass_ = glass();
  constexpr double kRadius_m = 0.010;
  constexpr double kSpeed_m_s = 10.0;
  const double mass = sphere_mass_kg(glass_, kRadius_m);
  const HertzImpact ref =
      hertz_impact(hertz_modulus_Pa(glass_, glass_), 0.5 * kRadius_m, 0.5 * mass, 2.0 * kSpeed_m_s);
  const double dt = ref.contact_time_s / kStepsPerContact;
  const double gap = 2.0 * kSpeed_m_s * 5.0 * dt;
  Balls balls;  // along z, on either side of the cut at z = 0
  balls.add(Vec3(0.0, 0.0, -kRadius_m - 0.5 * gap), kRadius_m, glass_.density_kg_m3,
            Vec3(0.0, 0.0, kSpeed_m_s));
  balls.add(Vec3(0.0, 0.0, kRadius_m + 0.5 * gap), kRadius_m, glass_.density_kg_m3,
            Vec3(0.0, 0.0, -kSpeed_m_s));
  const PairLaw law = make_pair_law(NormalLaw::hertz, RollingLaw::none, glass_, glass_,
                                    PairProperties{1.0, 0.35, 0.0, 0.0});
  DemSystem system(balls, law, law, {}, settings_without_gravity(dt, 0.1));
  // Two ranks: cut at 0. More: the first cut at 0, the others beyond the spheres.
  std::vector<double> c;
  for (int r = 1; r < comm.size(); ++r) c.push_back(r == 1 ? 0.0 : 0.05 * r);
  system.distribute(comm, millsim::Slabs(c));
  if (comm.size() > 1) {
    EXPECT_EQ(system.owned_count(), comm.rank() < 2 ? 1u : 0u);
  }
  system.initialise();

  double peak = 0.0, previous = -gap, start = -1.0, end = -1.0;
  for (long step = 1; step <= 10 * static_cast<long>(kStepsPerContact); ++step) {
    system.step(0.0, 0.0);
    const Balls all = system.gather_balls(0);
    double overlap = -std::numeric_limits<double>::infinity();
    if (comm.rank() == 0) {
      overlap = all.radius_m[0] + all.radius_m[1] - (all.position_m[0] - all.position_m[1]).norm();
      peak = std::max(peak, all.force_N[0].norm());
    }
    overlap = comm.max(overlap);
    const double t = static_cast<double>(step) * dt;
    if (previous <= 0.0 && overlap > 0.0 && start < 0.0)
      start = t - dt * overlap / (overlap - previous);
    if (start >= 0.0 && previous > 0.0 && overlap <= 0.0) {
      end = t - dt * overlap / (overlap - previous);
      break;
    }
    previous = overlap;
  }
  ASSERT_GT(end, start) << "the spheres did not separate";
  const Balls all = system.gather_balls(0);
  if (comm.rank() == 0) {
    EXPECT_NEAR(peak / ref.peak_force_N - 1.0, 0.0, kHertzTolerance);
    EXPECT_NEAR((end - start) / ref.contact_time_s - 1.0, 0.0, kHertzTolerance);
    EXPECT_NEAR(all.velocity_m_s[0].z(), -kSpeed_m_s, kElasticRebound * kSpeed_m_s);
    EXPECT_NEAR(all.velocity_m_s[1].z(), kSpeed_m_s, kElasticRebound * kSpeed_m_s);
    std::printf("[mpi %d ranks] head-on across the cut: F_max %+.2e, t_c %+.2e against Hertz\n",
                comm.size(), peak / ref.peak_force_N - 1.0,
                (end - start) / ref.contact_time_s - 1.0);
  }
}

}  // namespace
