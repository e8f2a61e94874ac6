// The FE structure over ranks (run under `mpirun -np 2`, and on one rank): a cantilever cut into
// slabs along its length, under gravity and a pulse at its free end; its motion must be one
// rank's bit for bit (tests/support/fem_ranks.hpp).
#include <gtest/gtest.h>

#include "../support/fem_ranks.hpp"
#include "millsim/parallel/mpi.hpp"

namespace {

TEST(DistributedFem, MotionIsThatOfOneRankBitForBit) {
  const millsim::Comm& comm = millsim::parallel::world();
  millsim::test::FeBeam serial(millsim::fem::HexFormulation::reduced);
  const auto reference = millsim::test::run_beam(serial, 600);
  millsim::test::expect_one_rank_structure(comm, reference, millsim::fem::HexFormulation::reduced,
                                           600);
}

}  // namespace
