// The DEM over slabs on in-process ranks (threads meeting at a barrier, tests/support/
// thread_comm.hpp): the test of tests/mpi without MPI, so that it also runs under the
// sanitizers. Two and three ranks must give one rank's trajectories bit for bit.
#include <gtest/gtest.h>

#include "../../support/thread_comm.hpp"
#include "../../support/tumbling_box.hpp"
#include "millsim/core/parallel.hpp"

namespace {

using millsim::test::TumblingBox;

void check_ranks(int ranks, bool periodic = false) {
  millsim::set_thread_count(1);
  millsim::dem::DemSystem serial = TumblingBox::system(periodic);
  const auto reference = millsim::test::run_tumbling(
      serial, false, millsim::Slabs::uniform(0.0, TumblingBox::kLength_m, ranks, periodic));
  millsim::test::ThreadRanks world(ranks);
  world.run([&](const millsim::Comm& comm) {
    millsim::set_thread_count(1);  // one OpenMP thread per in-process rank
    millsim::test::expect_one_rank_trajectories(comm, serial, reference, periodic);
  });
}

TEST(DistributedDem, TwoInProcessRanksGiveOneRanksTrajectories) {
  check_ranks(2);
}
TEST(DistributedDem, ThreeInProcessRanksGiveOneRanksTrajectories) {
  check_ranks(3);
}
// Periodic along z: the first and the last slab meet across the seam.
TEST(DistributedDem, PeriodicSlabsGiveOneRanksTrajectories) {
  check_ranks(2, /*periodic=*/true);
  check_ranks(3, /*periodic=*/true);
}

}  // namespace
