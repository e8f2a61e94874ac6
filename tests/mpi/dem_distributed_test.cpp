// The DEM over ranks (run under `mpirun -np 2`, and on one rank): a random polydisperse charge
// tumbling in a turning closed box, its balls crossing the cut between the slabs many times. A pair
// across the cut is evaluated in the order of global numbers on both ranks and forces are summed
// per ball in that order, so the trajectories must be those of one rank bit for bit; the ball
// count and mass are conserved exactly at every rebuild; sums over balls (drive torque, energies)
// agree to round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../support/tumbling_box.hpp"
#include "millsim/parallel/mpi.hpp"

namespace {

using millsim::Vec3;
using namespace millsim::dem;

using Box = millsim::test::TumblingBox;
TEST(DistributedDem, TrajectoriesAreThoseOfOneRankBitForBit) {
  const millsim::Comm& comm = millsim::parallel::world();
  DemSystem serial = Box::system();
  const auto reference = millsim::test::run_tumbling(
      serial, false, millsim::Slabs::uniform(0.0, Box::kLength_m, comm.size()));
  millsim::test::expect_one_rank_trajectories(comm, serial, reference);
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
