// The FE structure over slabs on in-process ranks (threads meeting at a barrier, tests/support/
// thread_comm.hpp): the test of tests/mpi without MPI, so that it also runs under the sanitizers.
// Two and three ranks must give one rank's motion bit for bit (tests/support/fem_ranks.hpp).
#include <gtest/gtest.h>

#include "../../support/fem_ranks.hpp"
#include "../../support/thread_comm.hpp"
#include "millsim/core/parallel.hpp"

namespace {

constexpr long kSteps = 600;  // the pulse runs the beam's length and back

void check_ranks(int ranks, millsim::fem::HexFormulation formulation) {
  millsim::set_thread_count(1);
  millsim::test::FeBeam serial(formulation);
  const millsim::test::FeRun reference = millsim::test::run_beam(serial, kSteps);
  millsim::test::ThreadRanks world(ranks);
  world.run([&](const millsim::Comm& comm) {
    millsim::set_thread_count(1);  // one OpenMP thread per in-process rank
    millsim::test::expect_one_rank_structure(comm, reference, formulation, kSteps);
  });
}

TEST(DistributedFem, TwoInProcessRanksGiveOneRanksMotion) {
  check_ranks(2, millsim::fem::HexFormulation::reduced);
}
TEST(DistributedFem, ThreeInProcessRanksGiveOneRanksMotionFullyIntegrated) {
  check_ranks(3, millsim::fem::HexFormulation::full);
}

}  // namespace
