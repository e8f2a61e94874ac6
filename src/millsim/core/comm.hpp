// The ranks a run is spread over, as the physics sees them: reductions over all ranks and the
// exchange of byte buffers between them. The systems (dem/, sph/ and fem/) take a Comm and never
// call MPI themselves; SerialComm is the one-rank run, parallel/mpi.* the MPI one.
//
// Every member is collective: all ranks call it, in the same order, or the run hangs.
#pragma once

#include <cstddef>
#include <cstring>
#include <span>
#include <vector>

#include "millsim/core/error.hpp"

namespace millsim {

using Bytes = std::vector<std::byte>;

class Comm {
 public:
  virtual ~Comm() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // In place: every rank ends with the sum over all ranks, element by element.
  virtual void sum(std::span<double> values) const = 0;
  virtual void sum(std::span<long long> values) const = 0;
  virtual double max(double value) const = 0;
  virtual double min(double value) const = 0;
  // to[r] is what this rank sends rank r (to.size() == size(); to[rank()] is kept, not sent).
  // Fills from[r] with what rank r sent this one (its buffers are reused: a caller that keeps
  // `from` between steps allocates nothing once the messages stop growing).
  virtual void exchange(const std::vector<Bytes>& to, std::vector<Bytes>& from) const = 0;
  // Every rank's buffer, in rank order, on `root`; an empty list elsewhere.
  virtual std::vector<Bytes> gather(const Bytes& mine, int root) const = 0;

  double sum(double value) const {
    sum(std::span<double>(&value, 1));
    return value;
  }
  long long sum(long long value) const {
    sum(std::span<long long>(&value, 1));
    return value;
  }
  bool any(bool value) const { return max(value ? 1.0 : 0.0) > 0.0; }
};

// One rank: reductions return their argument, the exchange returns what this rank kept.
class SerialComm final : public Comm {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void sum(std::span<double>) const override {}
  void sum(std::span<long long>) const override {}
  double max(double value) const override { return value; }
  double min(double value) const override { return value; }
  void exchange(const std::vector<Bytes>& to, std::vector<Bytes>& from) const override {
    from = to;
  }
  std::vector<Bytes> gather(const Bytes& mine, int) const override { return {mine}; }
};

// Appends a value to a byte buffer bit for bit: plain aggregates of numbers and fixed-size Eigen
// vectors (the ranks of one run share a byte order and a layout).
template <class T>
void put_bits(Bytes& out, const T& value) {
  const std::size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, static_cast<const void*>(&value), sizeof(T));
}

// Reads what put_bits wrote, in the same order; reading past the end is an internal error.
class BitReader {
 public:
  explicit BitReader(const Bytes& in) : in_(in) {}
  template <class T>
  void get(T& value) {
    if (pos_ + sizeof(T) > in_.size())
      throw Error("rank exchange: a message ended early (the ranks disagree on its layout)");
    std::memcpy(static_cast<void*>(&value), in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
  }
  template <class T>
  T get() {
    T value{};
    get(value);
    return value;
  }
  bool done() const { return pos_ == in_.size(); }

 private:
  const Bytes& in_;
  std::size_t pos_ = 0;
};

}  // namespace millsim
