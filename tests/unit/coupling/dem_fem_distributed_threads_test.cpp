// Balls on the FE structure over slabs on in-process ranks (threads meeting at a barrier,
// tests/support/thread_comm.hpp): the test of tests/mpi without MPI, so that it also runs under
// the sanitizers. Balls sliding across the cut keep their contact history as they change rank,
// and the run is one rank's to round-off (tests/support/dem_fem_ranks.hpp).
#include <gtest/gtest.h>

#include "../../support/dem_fem_ranks.hpp"
#include "../../support/thread_comm.hpp"
#include "millsim/core/parallel.hpp"

namespace {

constexpr long kSteps = 6000;  // 6 ms: every ball of the row crosses the cut

void check_ranks(int ranks) {
  millsim::set_thread_count(1);
  millsim::test::BallsOnPlate serial;
  const millsim::test::BallsOnPlateRun reference =
      millsim::test::run_balls_on_plate(serial, kSteps);
  millsim::test::ThreadRanks world(ranks);
  world.run([&](const millsim::Comm& comm) {
    millsim::set_thread_count(1);  // one OpenMP thread per in-process rank
    millsim::test::expect_one_rank_balls_on_plate(comm, reference, kSteps);
  });
}

TEST(DistributedDemFem, TwoInProcessRanksKeepTheContactsOfMigratingBalls) {
  check_ranks(2);
}

// Three slabs of 67 mm: every ball lies in the middle one, 30 mm or more from its cuts, so the
// outer ranks hold no ball at all (not even a ghost) and must still take part in every collective
// of the contact (a rank without balls once skipped the migration exchange and broke the others').
TEST(DistributedDemFem, ThreeInProcessRanksWithOuterRanksWithoutBalls) {
  check_ranks(3);
}

}  // namespace
