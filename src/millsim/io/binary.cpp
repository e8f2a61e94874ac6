#include "millsim/io/binary.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <limits>

#include "millsim/core/error.hpp"
#include "millsim/io/files.hpp"

namespace millsim::io {

namespace {

constexpr char kMagic[8] = {'M', 'S', 'I', 'M', 'C', 'K', 'P', 'T'};
constexpr std::uint32_t kByteOrderMark = 0x01020304u;
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8;

std::uint32_t crc32_of(std::string_view bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib takes uInt lengths: feed large payloads in pieces.
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    const std::size_t n = std::min<std::size_t>(bytes.size() - pos, 1u << 30);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + pos), static_cast<uInt>(n));
    pos += n;
  }
  return static_cast<std::uint32_t>(crc);
}

// write(2) all of it, retrying short writes; false with errno set on failure.
bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

void ByteWriter::raw(const void* data, std::size_t size) {
  bytes_.append(static_cast<const char*>(data), size);
}
void ByteWriter::name(std::string_view field) {
  text(field);
}
void ByteWriter::u8(std::uint8_t v) {
  raw(&v, sizeof v);
}
void ByteWriter::u32(std::uint32_t v) {
  raw(&v, sizeof v);
}
void ByteWriter::u64(std::uint64_t v) {
  raw(&v, sizeof v);
}
void ByteWriter::i64(std::int64_t v) {
  raw(&v, sizeof v);
}
void ByteWriter::f64(double v) {
  raw(&v, sizeof v);
}
void ByteWriter::text(std::string_view s) {
  u64(s.size());
  raw(s.data(), s.size());
}
void ByteWriter::vec3(const Vec3& v) {
  f64(v.x());
  f64(v.y());
  f64(v.z());
}

void ByteReader::fail(std::string_view field, std::string_view what) const {
  throw Error(fmt::format("{}: field '{}': {} (the file is damaged or from another version)",
                          source_, field, what));
}
void ByteReader::raw(void* data, std::size_t size) {
  if (size > bytes_.size() - pos_) fail(field_, "unexpected end of the data");
  std::memcpy(data, bytes_.data() + pos_, size);
  pos_ += size;
}
void ByteReader::name(std::string_view field) {
  field_ = std::string(field);
  const std::string found = text();
  if (found != field) fail(field, fmt::format("found field '{}' in its place", found));
}
std::uint8_t ByteReader::u8() {
  std::uint8_t v;
  raw(&v, sizeof v);
  return v;
}
std::uint32_t ByteReader::u32() {
  std::uint32_t v;
  raw(&v, sizeof v);
  return v;
}
std::uint64_t ByteReader::u64() {
  std::uint64_t v;
  raw(&v, sizeof v);
  return v;
}
std::int64_t ByteReader::i64() {
  std::int64_t v;
  raw(&v, sizeof v);
  return v;
}
double ByteReader::f64() {
  double v;
  raw(&v, sizeof v);
  return v;
}
bool ByteReader::boolean() {
  const std::uint8_t v = u8();
  if (v > 1) fail(field_, "a boolean that is neither 0 nor 1");
  return v == 1;
}
std::string ByteReader::text() {
  const std::uint64_t n = u64();
  if (n > bytes_.size() - pos_) fail(field_, "a text longer than the rest of the data");
  std::string s(bytes_.substr(pos_, static_cast<std::size_t>(n)));
  pos_ += static_cast<std::size_t>(n);
  return s;
}
Vec3 ByteReader::vec3() {
  const double x = f64(), y = f64(), z = f64();
  return Vec3(x, y, z);
}

void write_container_file(const std::filesystem::path& path, std::uint32_t format_version,
                          const std::string& payload) {
  std::string header(kMagic, sizeof kMagic);
  const std::uint64_t length = payload.size();
  const std::uint32_t crc = crc32_of(payload);
  header.append(reinterpret_cast<const char*>(&format_version), 4);
  header.append(reinterpret_cast<const char*>(&kByteOrderMark), 4);
  header.append(reinterpret_cast<const char*>(&length), 8);

  const std::filesystem::path temp = temp_path_for(path);
  auto fail = [&](const std::string& what) {
    const std::string reason = std::strerror(errno);
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    throw Error(fmt::format("cannot write the checkpoint {}: {}: {}{}", path.string(), what, reason,
                            errno == ENOSPC ? " (the disk is full: free space and resume)" : ""));
  };
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create " + temp.string());
  const bool ok = write_all(fd, header.data(), header.size()) &&
                  write_all(fd, payload.data(), payload.size()) &&
                  write_all(fd, reinterpret_cast<const char*>(&crc), 4) && ::fsync(fd) == 0;
  const int saved = errno;
  if (::close(fd) != 0 || !ok) {
    if (!ok) errno = saved;
    fail("writing " + temp.string());
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) fail("renaming " + temp.string());
  // Make the rename itself durable.
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

std::string read_container_file(const std::filesystem::path& path, std::uint32_t format_version) {
  const std::string bytes = read_file(path);
  const std::string where = path.string();
  if (bytes.size() < kHeaderBytes + 4 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw Error(where + " is not a millsim checkpoint (no checkpoint header)");
  std::uint32_t version = 0, bom = 0;
  std::uint64_t length = 0;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&bom, bytes.data() + 12, 4);
  std::memcpy(&length, bytes.data() + 16, 8);
  if (bom != kByteOrderMark)
    throw Error(where + " was written on a machine of the other byte order");
  if (version != format_version)
    throw Error(fmt::format("{} has checkpoint format version {}; this millsim reads version {}",
                            where, version, format_version));
  if (length != bytes.size() - kHeaderBytes - 4)
    throw Error(
        fmt::format("{} is truncated or padded: the header says {} payload bytes, the file "
                    "holds {}",
                    where, length, bytes.size() - kHeaderBytes - 4));
  std::string payload = bytes.substr(kHeaderBytes, static_cast<std::size_t>(length));
  std::uint32_t crc = 0;
  std::memcpy(&crc, bytes.data() + kHeaderBytes + length, 4);
  if (crc != crc32_of(payload))
    throw Error(where + " is damaged: its CRC-32 checksum does not match its contents");
  return payload;
}

}  // namespace millsim::io
