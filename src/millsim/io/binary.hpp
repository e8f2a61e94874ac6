// A checksummed binary container for checkpoints: a fixed header (magic, format version, byte
// order mark, payload length), a payload of named fields and a CRC-32 of the payload.
//
// Fields are written in a fixed order and read back in the same order; every field carries its
// name, so a reader that meets an unexpected field says which one, instead of misreading bytes.
// Numbers are stored in the host's byte order; the byte-order mark refuses a file written on a
// machine of the other order. Doubles are stored bit for bit, so a restored state is exact.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "millsim/core/types.hpp"

namespace millsim::io {

class ByteWriter {
 public:
  void name(std::string_view field);  // starts a field
  void u8(std::uint8_t v);
  void u32(std::uint32_t v);
  void u64(std::uint64_t v);
  void i64(std::int64_t v);
  void f64(double v);
  void boolean(bool v) { u8(v ? 1 : 0); }
  void text(std::string_view s);
  void vec3(const Vec3& v);
  const std::string& bytes() const { return bytes_; }

 private:
  void raw(const void* data, std::size_t size);
  std::string bytes_;
};

// Reads what a ByteWriter wrote. Every read past the end, a wrong field name or an implausible
// array length throws millsim::Error naming the file and the field.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::string source)
      : bytes_(bytes), source_(std::move(source)) {}

  void name(std::string_view field);  // the next field must be `field`
  std::uint8_t u8();
  std::uint32_t u32();
  std::uint64_t u64();
  std::int64_t i64();
  double f64();
  bool boolean();
  std::string text();
  Vec3 vec3();
  template <class T, class Get>
  std::vector<T> array(std::string_view field, Get get) {
    name(field);
    const std::uint64_t n = u64();
    // Every element takes at least one byte: a longer length is a corrupt file, not a request.
    if (n > bytes_.size() - pos_) fail(field, "array length beyond the end of the file");
    std::vector<T> values;
    values.reserve(static_cast<std::size_t>(n));
    for (std::uint64_t i = 0; i < n; ++i) values.push_back(get(*this));
    return values;
  }
  bool at_end() const { return pos_ == bytes_.size(); }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  [[noreturn]] void fail(std::string_view field, std::string_view what) const;

 private:
  void raw(void* data, std::size_t size);
  std::string_view bytes_;
  std::size_t pos_ = 0;
  std::string source_;
  std::string field_;  // the field being read, for messages
};

// The file around a payload. write_container_file writes `path` crash-safely: temp file, fsync,
// rename over the old file, fsync of the folder; a crash at any point leaves either the old file
// or the new one, complete. read_container_file checks magic, version, byte order, length and
// CRC-32 and returns the payload; a mismatch throws millsim::Error saying which.
void write_container_file(const std::filesystem::path& path, std::uint32_t format_version,
                          const std::string& payload);
std::string read_container_file(const std::filesystem::path& path, std::uint32_t format_version);

}  // namespace millsim::io
