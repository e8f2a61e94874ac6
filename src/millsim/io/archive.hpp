// Field-by-field serialisation of plain state structs into a checkpoint (io/binary.hpp). Each
// module lists the members of its own state types once, in a function
//   template <class A, class S> void members(A& a, S& s)   (S is T or const T)
// in the type's namespace (found by argument-dependent lookup); the same list writes and reads.
// Inside arrays the member names are not repeated for every element.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "millsim/core/types.hpp"
#include "millsim/io/binary.hpp"

namespace millsim::io {

class ArchiveWriter {
 public:
  explicit ArchiveWriter(ByteWriter& w) : w_(w) {}
  static constexpr bool reading = false;
  template <class T>
  void field(const char* name, const T& value) {
    if (in_array_ == 0) w_.name(name);
    put(value);
  }

 private:
  void put(double v) { w_.f64(v); }
  void put(bool v) { w_.boolean(v); }
  void put(int v) { w_.i64(v); }
  void put(long long v) { w_.i64(v); }
  void put(long v) { w_.i64(v); }
  void put(unsigned long v) { w_.u64(v); }
  void put(unsigned long long v) { w_.u64(v); }
  void put(std::uint8_t v) { w_.u8(v); }
  void put(const std::string& v) { w_.text(v); }
  void put(const Vec3& v) { w_.vec3(v); }
  template <class T, std::size_t N>
  void put(const std::array<T, N>& a) {
    for (const T& v : a) put(v);
  }
  template <class T>
  void put(const std::vector<T>& values) {
    w_.u64(values.size());
    ++in_array_;
    for (const T& v : values) put(v);
    --in_array_;
  }
  template <class T>
  requires std::is_class_v<T>
  void put(const T& s) { members(*this, s); }

  ByteWriter& w_;
  int in_array_ = 0;
};

class ArchiveReader {
 public:
  explicit ArchiveReader(ByteReader& r) : r_(r) {}
  static constexpr bool reading = true;
  template <class T>
  void field(const char* name, T& value) {
    if (in_array_ == 0) r_.name(name);
    get(value);
  }
  ByteReader& bytes() { return r_; }

 private:
  void get(double& v) { v = r_.f64(); }
  void get(bool& v) { v = r_.boolean(); }
  void get(int& v) {
    const std::int64_t x = r_.i64();
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
      r_.fail("int", "a value out of range");
    v = static_cast<int>(x);
  }
  void get(long long& v) { v = r_.i64(); }
  void get(long& v) { v = r_.i64(); }
  void get(unsigned long& v) { v = r_.u64(); }
  void get(unsigned long long& v) { v = r_.u64(); }
  void get(std::uint8_t& v) { v = r_.u8(); }
  void get(std::string& v) { v = r_.text(); }
  void get(Vec3& v) { v = r_.vec3(); }
  template <class T, std::size_t N>
  void get(std::array<T, N>& a) {
    for (T& v : a) get(v);
  }
  template <class T>
  void get(std::vector<T>& values) {
    const std::uint64_t n = r_.u64();
    // Every element takes at least one byte: a longer count is damage, not a request.
    if (n > r_.remaining()) r_.fail("array", "an element count beyond the end of the data");
    values.clear();
    values.resize(static_cast<std::size_t>(n));
    ++in_array_;
    for (T& v : values) get(v);
    --in_array_;
  }
  template <class T>
  requires std::is_class_v<T>
  void get(T& s) { members(*this, s); }

  ByteReader& r_;
  int in_array_ = 0;
};

}  // namespace millsim::io
