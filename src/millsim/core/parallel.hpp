// The one place where loops over particles, pairs and elements meet threads. Physics code passes
// a per-item function and never writes a pragma itself; a GPU back end would replace this file
// (ranks are core/comm.hpp's).
#pragma once

#include <cstddef>
#include <vector>

namespace millsim {

// The calling thread's number in its team and the team's size (0 and 1 outside a parallel region).
int team_thread();
int team_size();
int thread_count();  // the team size parallel_for uses (below, with set_thread_count)

// Calls body(i) for i in [0, n) on the OpenMP thread team. Iterations must be independent.
template <class Body>
void parallel_for(std::size_t n, const Body& body) {
  const long long count = static_cast<long long>(n);
#pragma omp parallel for schedule(static)
  for (long long i = 0; i < count; ++i) body(static_cast<std::size_t>(i));
}

// As parallel_for, but the threads take the iterations in blocks of `block` as they become free:
// for loops whose iterations differ much in cost (boundary particles with and without fluid near
// them, chunks of a pair list). Each iteration still writes only its own results, so the bits do
// not depend on which thread ran it.
template <class Body>
void parallel_for_balanced(std::size_t n, std::size_t block, const Body& body) {
  const long long count = static_cast<long long>(n);
  const long long b = block > 0 ? static_cast<long long>(block) : 1;
#pragma omp parallel for schedule(dynamic, b)
  for (long long i = 0; i < count; ++i) body(static_cast<std::size_t>(i));
}

// As parallel_for, but the iterations are dealt to the threads in blocks of `block`, round robin:
// each thread gets a share of every region of the index range (for loops whose cost varies
// smoothly along it, as balls near the walls or numbered last), and the same iterations in every
// loop of the same n and block, so the data a thread touched in one loop is in its cache in the
// next.
template <class Body>
void parallel_for_interleaved(std::size_t n, std::size_t block, const Body& body) {
  const long long count = static_cast<long long>(n);
  const long long b = block > 0 ? static_cast<long long>(block) : 1;
#pragma omp parallel for schedule(static, b)
  for (long long i = 0; i < count; ++i) body(static_cast<std::size_t>(i));
}

// As parallel_for, but thread t of the team takes the contiguous range [split[t], split[t + 1]):
// for per-item loops whose cost is uneven but known (a ball's contacts), split so that each
// thread gets the same cost while keeping its items together in memory. split holds
// thread_count() + 1 bounds from 0 to n (balanced_split below); a team of another size falls back
// to parallel_for. Each iteration writes only its own results, so the bits do not depend on it.
template <class Body>
void parallel_for_split(const std::vector<std::size_t>& split, const Body& body) {
  const int parts = static_cast<int>(split.size()) - 1;
  if (parts < 1) return;
  if (parts == 1 && thread_count() == 1) {  // one thread: no team to start
    for (std::size_t i = 0; i < split[1]; ++i) body(i);
    return;
  }
#pragma omp parallel
  {
    const int t = team_thread();
    if (team_size() == parts) {
      for (std::size_t i = split[static_cast<std::size_t>(t)];
           i < split[static_cast<std::size_t>(t) + 1]; ++i)
        body(i);
    } else {
#pragma omp for schedule(static)
      for (long long i = 0; i < static_cast<long long>(split.back()); ++i)
        body(static_cast<std::size_t>(i));
    }
  }
}

// As parallel_for_split for several loops over the same split, one after the other on one thread
// team, with a barrier between each two: one team start per step instead of one per loop (a start
// costs 5 to 20 µs on a virtual machine, a barrier about half that).
template <class... Bodies>
void parallel_for_split_phases(const std::vector<std::size_t>& split, const Bodies&... bodies) {
  const int parts = static_cast<int>(split.size()) - 1;
  if (parts < 1) return;
  if (parts == 1 && thread_count() == 1) {  // one thread: the phases in turn, no team
    const auto phase = [&](const auto& body) {
      for (std::size_t i = 0; i < split[1]; ++i) body(i);
    };
    (phase(bodies), ...);
    return;
  }
#pragma omp parallel
  {
    const auto t = static_cast<std::size_t>(team_thread());
    const bool own_range = team_size() == parts;
    std::size_t phases_left = sizeof...(bodies);  // the region's end is the last phase's barrier
    const auto phase = [&](const auto& body) {
      --phases_left;
      if (own_range) {
        for (std::size_t i = split[t]; i < split[t + 1]; ++i) body(i);
        if (phases_left > 0) {
#pragma omp barrier
        }
      } else {
#pragma omp for schedule(static)
        for (long long i = 0; i < static_cast<long long>(split.back()); ++i)
          body(static_cast<std::size_t>(i));
      }
    };
    (phase(bodies), ...);
  }
}

// Bounds for parallel_for_split: `parts` contiguous ranges of [0, cost.size()) with sums of cost as
// equal as the items allow.
std::vector<std::size_t> balanced_split(const std::vector<float>& cost, int parts);

// Number of threads parallel_for uses, and a way to set it (0 keeps the OpenMP default).
int thread_count();
void set_thread_count(int threads);

}  // namespace millsim
