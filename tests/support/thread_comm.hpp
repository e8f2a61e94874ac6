// In-process ranks for tests: a Comm whose ranks are threads of one process, meeting at a
// std::barrier. The slabs' code then runs under the sanitizers, which Open MPI does not support,
// and in unit tests without mpirun. Every rank gets the same sums (taken in rank order).
#pragma once

#include <barrier>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

#include "millsim/core/comm.hpp"

namespace millsim::test {

class ThreadRanks {
 public:
  explicit ThreadRanks(int ranks)
      : ranks_(ranks),
        barrier_(ranks),
        doubles_(static_cast<std::size_t>(ranks)),
        longs_(static_cast<std::size_t>(ranks)),
        out_(static_cast<std::size_t>(ranks)) {}

  // Runs body(comm) on `ranks` threads, one Comm each, and waits for all.
  void run(const std::function<void(const Comm&)>& body);

 private:
  friend class ThreadComm;
  int ranks_;
  std::barrier<> barrier_;
  std::vector<std::vector<double>> doubles_;
  std::vector<std::vector<long long>> longs_;
  std::vector<const std::vector<Bytes>*> out_;
};

class ThreadComm final : public Comm {
 public:
  ThreadComm(ThreadRanks& shared, int rank) : s_(shared), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return s_.ranks_; }
  void sum(std::span<double> values) const override { reduce(values, s_.doubles_, std::plus<>{}); }
  void sum(std::span<long long> values) const override { reduce(values, s_.longs_, std::plus<>{}); }
  double max(double value) const override {
    reduce(std::span<double>(&value, 1), s_.doubles_,
           [](double a, double b) { return a > b ? a : b; });
    return value;
  }
  double min(double value) const override {
    reduce(std::span<double>(&value, 1), s_.doubles_,
           [](double a, double b) { return a < b ? a : b; });
    return value;
  }
  void exchange(const std::vector<Bytes>& to, std::vector<Bytes>& from) const override {
    s_.out_[static_cast<std::size_t>(rank_)] = &to;
    s_.barrier_.arrive_and_wait();
    from.resize(static_cast<std::size_t>(s_.ranks_));
    for (int r = 0; r < s_.ranks_; ++r)
      from[static_cast<std::size_t>(r)] =
          (*s_.out_[static_cast<std::size_t>(r)])[static_cast<std::size_t>(rank_)];
    s_.barrier_.arrive_and_wait();  // nobody changes its buffers before everyone has read them
  }
  std::vector<Bytes> gather(const Bytes& mine, int root) const override {
    std::vector<Bytes> to(static_cast<std::size_t>(s_.ranks_));
    to[static_cast<std::size_t>(root)] = mine;
    std::vector<Bytes> from;
    exchange(to, from);
    if (rank_ != root) from.clear();
    return from;
  }

 private:
  template <class T, class Op>
  void reduce(std::span<T> values, std::vector<std::vector<T>>& slots, Op op) const {
    slots[static_cast<std::size_t>(rank_)].assign(values.begin(), values.end());
    s_.barrier_.arrive_and_wait();
    for (std::size_t k = 0; k < values.size(); ++k) {
      T acc = slots[0][k];
      for (std::size_t r = 1; r < slots.size(); ++r) acc = op(acc, slots[r][k]);
      values[k] = acc;
    }
    s_.barrier_.arrive_and_wait();
  }

  ThreadRanks& s_;
  int rank_;
};

inline void ThreadRanks::run(const std::function<void(const Comm&)>& body) {
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks_; ++r)
    threads.emplace_back([this, r, &body] {
      const ThreadComm comm(*this, r);
      try {
        body(comm);
      } catch (const std::exception& e) {
        // The other ranks would wait at the next barrier for ever: end the test here.
        std::fprintf(stderr, "in-process rank %d: %s\n", r, e.what());
        std::abort();
      }
    });
  for (auto& t : threads) t.join();
}

}  // namespace millsim::test
