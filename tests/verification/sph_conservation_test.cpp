// Conservation in the SPH pulp (cases/verification/sph-conservation-*.toml; set-ups and gates in
// src/millsim/verification/sph_conservation.cpp), and results that do not depend on the number
// of threads.
#include "../support/verification_case.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/verification/cases.hpp"

namespace millsim {
namespace {

TEST(SphConservation, ClosedTankAndPeriodicBox2D) {
  test::expect_verification_passes("sph-conservation-2d.toml");
}
TEST(SphConservation, ClosedTankAndPeriodicBox3D) {
  test::expect_verification_passes("sph-conservation-3d.toml");
}

// Each pair's terms are summed in a fixed order (the fluid's chunks are fixed by the particle
// count, not by the threads), so the threads only divide the work: one and two threads give the
// same bits, walls, neighbour rebuilds and reordering included.
TEST(SphConservation, ClosedTankBitIdenticalOnOneAndTwoThreads) {
  const int threads = thread_count();
  set_thread_count(1);
  const sph::SphState one = verification::closed_tank_state(2, 16, 800);
  set_thread_count(2);
  const sph::SphState two = verification::closed_tank_state(2, 16, 800);
  set_thread_count(threads);
  const std::string source = "determinism: fixed summation order";
  const std::string gate = "bit-identical";
  test::expect_true({"positions on 1 and 2 threads", "", source},
                    one.fluid.position_m == two.fluid.position_m, gate);
  test::expect_true({"velocities on 1 and 2 threads", "", source},
                    one.fluid.velocity_m_s == two.fluid.velocity_m_s, gate);
  test::expect_true({"densities on 1 and 2 threads", "", source},
                    one.fluid.density_kg_m3 == two.fluid.density_kg_m3, gate);
  test::expect_true({"particle order on 1 and 2 threads", "", source}, one.fluid.id == two.fluid.id,
                    gate);
  test::expect_true({"wall forces on 1 and 2 threads", "", source},
                    one.wall_force == two.wall_force, gate);
  test::expect_at_least({"neighbour-list rebuilds (the test covers them)", "", "sanity"},
                        static_cast<double>(one.rebuilds), 1.0, test::Bound::below);
}

}  // namespace
}  // namespace millsim
