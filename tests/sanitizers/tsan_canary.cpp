// Proof that the ThreadSanitizer build gives true results over millsim::parallel_for (OpenMP):
//   tsan_canary clean  two loops, the second reading what other threads wrote in the first: race
//                      free, ordered only by the OpenMP barrier. Without Archer, TSan cannot see
//                      libomp's barrier and reports a false race here.
//   tsan_canary race   every iteration adds to one shared total: a real race TSan must report.
// Built and run only in the tsan preset (tests labelled tsan).
#include <cstdio>
#include <cstring>
#include <vector>

#include "millsim/core/parallel.hpp"

int main(int argc, char** argv) {
  const bool race = argc > 1 && std::strcmp(argv[1], "race") == 0;
  millsim::set_thread_count(2);
  constexpr std::size_t n = 1 << 12;
  std::vector<double> a(n, 0.0), b(n, 0.0);
  double total = 0.0;
  for (int repeat = 0; repeat < 4; ++repeat) {
    millsim::parallel_for(n, [&](std::size_t i) { a[i] = static_cast<double>(i + repeat); });
    // Reads a[] of the other half, written by the other thread in the loop before.
    millsim::parallel_for(n, [&](std::size_t i) {
      b[i] = a[n - 1 - i];
      if (race) total += b[i];
    });
  }
  std::printf("threads %d, b[0] = %g, total = %g\n", millsim::thread_count(), b[0], total);
  return 0;
}
