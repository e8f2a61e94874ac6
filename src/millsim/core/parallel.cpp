#include "millsim/core/parallel.hpp"

#include <omp.h>

namespace millsim {

int thread_count() {
  return omp_get_max_threads();
}

int team_thread() {
  return omp_get_thread_num();
}

int team_size() {
  return omp_get_num_threads();
}

std::vector<std::size_t> balanced_split(const std::vector<float>& cost, int parts) {
  const std::size_t n = cost.size();
  const std::size_t p = static_cast<std::size_t>(parts > 0 ? parts : 1);
  double total = 0.0;
  for (float c : cost) total += c;
  std::vector<std::size_t> split(p + 1, n);
  split[0] = 0;
  double sum = 0.0;
  std::size_t part = 1;
  for (std::size_t i = 0; i < n && part < p; ++i) {
    sum += cost[i];
    // Close the range at the item that takes its running sum past the next equal share.
    while (part < p && sum >= total * static_cast<double>(part) / static_cast<double>(p))
      split[part++] = i + 1;
  }
  return split;
}

void set_thread_count(int threads) {
  if (threads > 0) omp_set_num_threads(threads);
}

}  // namespace millsim
