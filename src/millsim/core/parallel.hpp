// The one place where loops over particles, pairs and elements meet threads. Physics code passes
// a per-item function and never writes a pragma itself; a GPU or MPI back end replaces this file.
#pragma once

#include <cstddef>

namespace millsim {

// Calls body(i) for i in [0, n) on the OpenMP thread team. Iterations must be independent.
template <class Body>
void parallel_for(std::size_t n, const Body& body) {
  const long long count = static_cast<long long>(n);
#pragma omp parallel for schedule(static)
  for (long long i = 0; i < count; ++i) body(static_cast<std::size_t>(i));
}

// Number of threads parallel_for uses, and a way to set it (0 keeps the OpenMP default).
int thread_count();
void set_thread_count(int threads);

}  // namespace millsim
