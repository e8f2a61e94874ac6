// MPI for a run spread over ranks (docs/parallel.md). The program starts MPI only when an MPI
// launcher started it (`mpirun -np N millsim run CASE`); run any other way it is one rank and
// never touches MPI. The physics sees the ranks only through millsim::Comm (core/comm.hpp).
#pragma once

#include "millsim/core/comm.hpp"

namespace millsim::parallel {

// Starts MPI when launched by mpirun/srun (their environment variables say so) and ends it on
// destruction. One per program, in main(), before anything calls world().
class Environment {
 public:
  Environment(int& argc, char**& argv);
  ~Environment();
  Environment(const Environment&) = delete;
  Environment& operator=(const Environment&) = delete;
};

// True when the process was started by an MPI launcher.
bool launched_by_mpi();

// All ranks of the run: MPI_COMM_WORLD once Environment started MPI, else one rank.
const Comm& world();

// Ends every rank of the run with this exit code: MPI_Abort on several ranks (a rank that fails
// alone would leave the others waiting in the next collective), std::exit on one.
[[noreturn]] void abort_run(int exit_code);

}  // namespace millsim::parallel
