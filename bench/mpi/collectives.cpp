// The cost of the rank traffic of one DEM step over slabs (run under mpirun -np 2): the global
// largest displacement (one allreduce), the ghosts' state twice (positions, velocities and spins,
// then velocities and spins: two alltoall exchanges of GHOSTS balls each) and the sums of torque,
// power, contact counts and wall loads (one allreduce). Prints microseconds per step; with the
// ghosts per rank of `millsim info --ranks N` it gives the communication term of the weak-scaling
// projection in docs/performance.md §8.
//
//   mpirun -np 2 build/release/bench/millsim_mpi_collectives [GHOSTS=65] [STEPS=20000]
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <vector>

#include "millsim/core/comm.hpp"
#include "millsim/core/types.hpp"
#include "millsim/parallel/mpi.hpp"

int main(int argc, char** argv) {
  millsim::parallel::Environment mpi(argc, argv);
  const millsim::Comm& comm = millsim::parallel::world();
  const int ghosts = argc > 1 ? std::atoi(argv[1]) : 65;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 20000;
  const auto ranks = static_cast<std::size_t>(comm.size());
  std::vector<millsim::Vec3> state(static_cast<std::size_t>(ghosts), millsim::Vec3(1.0, 2.0, 3.0));
  std::vector<double> sums(4 + 4 * 8, 1.0);
  double sink = 0.0;
  std::vector<millsim::Bytes> out(ranks), in;  // kept between steps, as DemSystem keeps its own
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) {
    sink += comm.max(static_cast<double>(s));
    for (int pass = 0; pass < 2; ++pass) {
      for (std::size_t r = 0; r < ranks; ++r) {
        out[r].clear();
        if (static_cast<int>(r) == comm.rank()) continue;
        for (const auto& v : state)
          for (int k = 0; k < (pass == 0 ? 3 : 2); ++k) millsim::put_bits(out[r], v);
      }
      comm.exchange(out, in);
      sink += static_cast<double>(in[0].size());
    }
    comm.sum(sums);
    sums.assign(sums.size(), 1.0);
  }
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() -
                                                              start)
                        .count() /
                    steps;
  if (comm.rank() == 0)
    fmt::print("{} ranks, {} ghosts per neighbour: {:.2f} us of rank traffic per DEM step ({})\n",
               comm.size(), ghosts, us, sink > 0 ? "ok" : "?");
  return 0;
}
