// MPI implementation of Comm over MPI_COMM_WORLD, and the run's MPI environment.
#include "millsim/parallel/mpi.hpp"

#include <fmt/format.h>
#include <mpi.h>

#include <cstdlib>
#include <limits>

namespace millsim::parallel {

namespace {

bool g_started = false;

void check(int code, const char* what) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw Error(
      fmt::format("MPI: {} failed: {}", what, std::string(text, static_cast<std::size_t>(length))));
}

int as_count(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw Error(fmt::format("MPI: a message of {} bytes is beyond the 2 GiB MPI counts allow", n));
  return static_cast<int>(n);
}

class MpiComm final : public Comm {
 public:
  MpiComm() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void sum(std::span<double> values) const override {
    check(MPI_Allreduce(MPI_IN_PLACE, values.data(), as_count(values.size()), MPI_DOUBLE, MPI_SUM,
                        MPI_COMM_WORLD),
          "MPI_Allreduce");
  }
  void sum(std::span<long long> values) const override {
    check(MPI_Allreduce(MPI_IN_PLACE, values.data(), as_count(values.size()), MPI_LONG_LONG,
                        MPI_SUM, MPI_COMM_WORLD),
          "MPI_Allreduce");
  }
  double max(double value) const override {
    check(MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD),
          "MPI_Allreduce");
    return value;
  }
  double min(double value) const override {
    check(MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD),
          "MPI_Allreduce");
    return value;
  }
  void exchange(const std::vector<Bytes>& to, std::vector<Bytes>& from) const override {
    const auto p = static_cast<std::size_t>(size_);
    if (to.size() != p)
      throw Error(fmt::format("MPI exchange: {} buffers for {} ranks", to.size(), p));
    std::vector<int> send_count(p), recv_count(p), send_at(p), recv_at(p);
    std::size_t total = 0;
    for (std::size_t r = 0; r < p; ++r) {
      send_count[r] = r == static_cast<std::size_t>(rank_) ? 0 : as_count(to[r].size());
      send_at[r] = as_count(total);
      total += static_cast<std::size_t>(send_count[r]);
    }
    Bytes& send = send_;  // kept between calls: no allocation (and page faults) per step
    send.resize(total);
    for (std::size_t r = 0; r < p; ++r)
      if (send_count[r] > 0) std::copy(to[r].begin(), to[r].end(), send.begin() + send_at[r]);
    check(
        MPI_Alltoall(send_count.data(), 1, MPI_INT, recv_count.data(), 1, MPI_INT, MPI_COMM_WORLD),
        "MPI_Alltoall");
    std::size_t recv_total = 0;
    for (std::size_t r = 0; r < p; ++r) {
      recv_at[r] = as_count(recv_total);
      recv_total += static_cast<std::size_t>(recv_count[r]);
    }
    Bytes& recv = recv_;
    recv.resize(recv_total);
    check(MPI_Alltoallv(send.data(), send_count.data(), send_at.data(), MPI_BYTE, recv.data(),
                        recv_count.data(), recv_at.data(), MPI_BYTE, MPI_COMM_WORLD),
          "MPI_Alltoallv");
    from.resize(p);
    for (std::size_t r = 0; r < p; ++r) {
      if (r == static_cast<std::size_t>(rank_)) {
        from[r] = to[r];
        continue;
      }
      from[r].assign(recv.begin() + recv_at[r], recv.begin() + recv_at[r] + recv_count[r]);
    }
  }
  std::vector<Bytes> gather(const Bytes& mine, int root) const override {
    const int count = as_count(mine.size());
    std::vector<int> counts(static_cast<std::size_t>(size_)), at(static_cast<std::size_t>(size_));
    check(MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, root, MPI_COMM_WORLD),
          "MPI_Gather");
    Bytes all;
    if (rank_ == root) {
      std::size_t total = 0;
      for (std::size_t r = 0; r < counts.size(); ++r) {
        at[r] = as_count(total);
        total += static_cast<std::size_t>(counts[r]);
      }
      all.resize(total);
    }
    check(MPI_Gatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), at.data(), MPI_BYTE,
                      root, MPI_COMM_WORLD),
          "MPI_Gatherv");
    std::vector<Bytes> parts;
    if (rank_ != root) return parts;
    for (std::size_t r = 0; r < counts.size(); ++r)
      parts.emplace_back(all.begin() + at[r], all.begin() + at[r] + counts[r]);
    return parts;
  }

 private:
  int rank_ = 0, size_ = 1;
  mutable Bytes send_, recv_;  // exchange()'s staging buffers
};

}  // namespace

bool launched_by_mpi() {
  // Open MPI's mpirun, MPICH's Hydra and Slurm's srun (PMI/PMIx) each set one of these.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

Environment::Environment(int& argc, char**& argv) {
  if (!launched_by_mpi()) return;
  int provided = 0;
  // MPI is called only outside the OpenMP regions, by the thread that started the run.
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  g_started = true;
}

Environment::~Environment() {
  if (g_started) MPI_Finalize();
  g_started = false;
}

const Comm& world() {
  static const SerialComm serial;
  if (!g_started) return serial;
  static const MpiComm mpi;
  return mpi;
}

void abort_run(int exit_code) {
  if (g_started && world().size() > 1) MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::exit(exit_code);
}

}  // namespace millsim::parallel
