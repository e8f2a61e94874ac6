// The tokeniser of the Gmsh MSH 4.1 reader (gmsh.hpp): the words, numbers and lines of a file,
// numbers as ASCII text or little-endian binary, every error naming its line or byte offset.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace millsim::geometry::gmsh {

class Reader {
 public:
  Reader(std::string_view bytes, const std::string& source) : bytes_(bytes), source_(source) {}

  std::string_view bytes() const { return bytes_; }
  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  bool at_end() const { return pos_ >= bytes_.size(); }
  void seek(std::size_t at) { pos_ = std::min(at, bytes_.size()); }
  // Where the last word or number began.
  std::size_t last() const { return last_; }

  void set_binary_file(bool on) { binary_file_ = on; }
  void set_binary_numbers(bool on) { binary_numbers_ = on; }

  std::string location(std::size_t at) const;
  [[noreturn]] void fail_at(std::size_t at, std::string_view what) const;
  [[noreturn]] void fail(std::string_view what) const { fail_at(pos_, what); }

  void skip_space();
  // The rest of the current line without surrounding white space; moves to the next line.
  std::string_view line();
  // The next white-space-separated word.
  std::string_view word(std::string_view what);
  // A double-quoted string on the current line (a physical name).
  std::string_view quoted(std::string_view what);

  // size_t, int and double fields of the format.
  std::uint64_t size(std::string_view what);
  int integer(std::string_view what);
  double real(std::string_view what);

  // Four raw bytes (the byte-order word of a binary $MeshFormat).
  std::array<unsigned char, 4> raw4(std::string_view what);

  // Refuses a count of items, each at least ascii_bytes (or binary_bytes) long, that cannot fit
  // in the rest of the data: a lying count must not size an allocation.
  void check_count(std::uint64_t count, std::size_t ascii_bytes, std::size_t binary_bytes,
                   std::string_view what) const;

 private:
  static std::string section_end_hint(std::string_view token);
  std::string_view rest_of_line() const;
  void need(std::size_t n, std::string_view what) const;
  template <class T>
  T read_le(std::string_view what);
  template <class T>
  T ascii_integer(std::string_view what);

  std::string_view bytes_;
  const std::string& source_;
  std::size_t pos_ = 0;
  std::size_t last_ = 0;
  bool binary_file_ = false;
  bool binary_numbers_ = false;
};

// The line without surrounding white space.
std::string_view trim(std::string_view s);

}  // namespace millsim::geometry::gmsh
