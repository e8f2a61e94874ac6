// Balls on the FE structure over ranks (run under `mpirun -np 2`, and on one rank): balls sliding
// on a clamped plate across the slab cut keep their contact history as they change rank, and the
// run is one rank's to round-off (tests/support/dem_fem_ranks.hpp).
#include <gtest/gtest.h>

#include "../support/dem_fem_ranks.hpp"
#include "millsim/parallel/mpi.hpp"

namespace {

TEST(DistributedDemFem, MigratingBallsKeepTheirContactsOnTheStructure) {
  const millsim::Comm& comm = millsim::parallel::world();
  millsim::test::BallsOnPlate serial;
  const auto reference = millsim::test::run_balls_on_plate(serial, 6000);
  millsim::test::expect_one_rank_balls_on_plate(comm, reference, 6000);
}

}  // namespace
