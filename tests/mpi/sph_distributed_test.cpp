// The SPH fluid over ranks (run under `mpirun -np 2`, and on one rank): the dam break of the
// verification cases with its tank cut into slabs along x, which the front crosses. Its particles
// must be one rank's to round-off (tests/support/sph_ranks.hpp), and the verification case run
// over the ranks must pass its gates (Martin & Moyce's front within 5 % RMS, mass conserved, no
// particle outside the tank) with the front of one rank's run at every sample, to within the
// spacing the front is read to.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../support/sph_ranks.hpp"
#include "millsim/parallel/mpi.hpp"
#include "millsim/verification/cases.hpp"

namespace {

namespace verify = millsim::verification;

TEST(DistributedSph, FluidIsThatOfOneRank) {
  const millsim::Comm& comm = millsim::parallel::world();
  millsim::test::SphDamBreak serial(10);
  const auto reference = millsim::test::run_dam_break(serial, 400);
  millsim::test::expect_one_rank_fluid(comm, reference, 10, 400);
}

void expect_same_report(int dimension, double spacings_per_a) {
  const millsim::Comm& comm = millsim::parallel::world();
  const verify::Report one = verify::dam_break(dimension, 1);
  const verify::Report ranks = verify::dam_break(dimension, 1, &comm);
  for (const auto& c : ranks.checks) EXPECT_TRUE(c.passed()) << ranks.title << ": " << c.what;
  const auto& z1 = one.series.at("Z");
  const auto& zr = ranks.series.at("Z");
  ASSERT_EQ(z1.size(), zr.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < z1.size(); ++k)
    worst = std::max(worst, std::abs(z1[k].get<double>() - zr[k].get<double>()));
  // Z is in units of a: one spacing is 1/spacings_per_a.
  EXPECT_LE(worst, 1.0 / spacings_per_a) << ranks.title;
  if (comm.rank() == 0)
    std::fprintf(stderr, "%s: largest front difference to one rank %.3g a (%s; one rank: %s)\n",
                 ranks.title.c_str(), worst, ranks.lines.back().c_str(), one.lines.back().c_str());
}

TEST(DistributedSph, DamBreak2DPassesOnTheRanksAsOnOne) {
  expect_same_report(2, 20.0);
}
TEST(DistributedSph, DamBreak3DChannelPassesOnTheRanksAsOnOne) {
  expect_same_report(3, 10.0);
}

}  // namespace
