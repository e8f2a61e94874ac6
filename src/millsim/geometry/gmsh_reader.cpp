// The tokeniser of the Gmsh MSH 4.1 reader: words, lines, ASCII and little-endian binary
// numbers, with the place of every error (gmsh_reader.hpp).
#include "millsim/geometry/gmsh_reader.hpp"

#include <fmt/format.h>

#include <bit>
#include <charconv>
#include <limits>
#include <system_error>

#include "millsim/core/error.hpp"
#include "millsim/core/text.hpp"

namespace millsim::geometry::gmsh {

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::string Reader::section_end_hint(std::string_view token) {
  return token.starts_with('$')
             ? " (the section ends early: a count before this point is larger than its data)"
             : "";
}

std::string_view Reader::rest_of_line() const {
  const std::size_t end = bytes_.find('\n', pos_);
  return trim(bytes_.substr(pos_, end == std::string_view::npos ? end : end - pos_));
}

void Reader::need(std::size_t n, std::string_view what) const {
  if (remaining() < n) {
    fail(fmt::format("the file ends inside {} ({} bytes needed, {} left): truncated file?", what, n,
                     remaining()));
  }
}

template <class T>
T Reader::read_le(std::string_view what) {
  need(sizeof(T), what);
  last_ = pos_;
  T value = 0;
  for (std::size_t k = 0; k < sizeof(T); ++k) {
    value |=
        static_cast<T>(static_cast<T>(static_cast<unsigned char>(bytes_[pos_ + k])) << (8 * k));
  }
  pos_ += sizeof(T);
  return value;
}

template <class T>
T Reader::ascii_integer(std::string_view what) {
  const std::string_view token = word(what);
  std::string_view digits = token;
  if (digits.starts_with('+')) digits.remove_prefix(1);
  T value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec == std::errc::result_out_of_range) {
    fail_at(last_, fmt::format("{} = {} is out of range ({} to {})", what, quote(token),
                               std::numeric_limits<T>::min(), std::numeric_limits<T>::max()));
  }
  if (ec != std::errc() || end != digits.data() + digits.size()) {
    fail_at(last_, fmt::format("expected {} (an integer), found {}{}", what, quote(token),
                               section_end_hint(token)));
  }
  return value;
}

std::string Reader::location(std::size_t at) const {
  if (binary_file_) return fmt::format("byte offset {}", at);
  const auto end = bytes_.begin() + static_cast<std::ptrdiff_t>(std::min(at, bytes_.size()));
  return fmt::format("line {}", 1 + std::count(bytes_.begin(), end, '\n'));
}

[[noreturn]] void Reader::fail_at(std::size_t at, std::string_view what) const {
  throw Error(fmt::format("Gmsh file '{}': {}: {}", source_, location(at), what));
}

void Reader::skip_space() {
  while (pos_ < bytes_.size() && is_space(bytes_[pos_])) ++pos_;
}

std::string_view Reader::line() {
  last_ = pos_;
  const std::size_t end = bytes_.find('\n', pos_);
  const std::size_t stop = end == std::string_view::npos ? bytes_.size() : end;
  const std::string_view text = bytes_.substr(pos_, stop - pos_);
  pos_ = end == std::string_view::npos ? bytes_.size() : end + 1;
  return trim(text);
}

std::string_view Reader::word(std::string_view what) {
  skip_space();
  last_ = pos_;
  if (at_end()) fail(fmt::format("the file ends where {} was expected (truncated file?)", what));
  while (pos_ < bytes_.size() && !is_space(bytes_[pos_])) ++pos_;
  return bytes_.substr(last_, pos_ - last_);
}

std::string_view Reader::quoted(std::string_view what) {
  while (pos_ < bytes_.size() && (bytes_[pos_] == ' ' || bytes_[pos_] == '\t')) ++pos_;
  last_ = pos_;
  if (at_end() || bytes_[pos_] != '"') {
    fail(fmt::format("expected {} in double quotes, found {}", what,
                     at_end() ? std::string("the end of the file") : quote(rest_of_line())));
  }
  const std::size_t close = bytes_.find_first_of("\"\n", pos_ + 1);
  if (close == std::string_view::npos || bytes_[close] != '"') {
    fail(fmt::format("{} has no closing double quote on its line", what));
  }
  const std::string_view text = bytes_.substr(pos_ + 1, close - pos_ - 1);
  pos_ = close + 1;
  return text;
}

std::uint64_t Reader::size(std::string_view what) {
  if (binary_numbers_) return read_le<std::uint64_t>(what);
  return ascii_integer<std::uint64_t>(what);
}

int Reader::integer(std::string_view what) {
  if (binary_numbers_) return std::bit_cast<std::int32_t>(read_le<std::uint32_t>(what));
  return ascii_integer<int>(what);
}

double Reader::real(std::string_view what) {
  if (binary_numbers_) return std::bit_cast<double>(read_le<std::uint64_t>(what));
  const std::string_view token = word(what);
  std::string_view digits = token;
  if (digits.starts_with('+')) digits.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec == std::errc::result_out_of_range) {
    fail_at(last_, fmt::format("{} = {} is out of the range of a double", what, quote(token)));
  }
  if (ec != std::errc() || end != digits.data() + digits.size()) {
    fail_at(last_, fmt::format("expected {} (a number), found {}{}", what, quote(token),
                               section_end_hint(token)));
  }
  return value;
}

std::array<unsigned char, 4> Reader::raw4(std::string_view what) {
  need(4, what);
  std::array<unsigned char, 4> out{};
  for (std::size_t k = 0; k < 4; ++k) out[k] = static_cast<unsigned char>(bytes_[pos_ + k]);
  pos_ += 4;
  return out;
}

void Reader::check_count(std::uint64_t count, std::size_t ascii_bytes, std::size_t binary_bytes,
                         std::string_view what) const {
  const std::size_t each = binary_numbers_ ? binary_bytes : ascii_bytes;
  const std::size_t room = remaining() / each;
  if (count > room) {
    fail_at(last_, fmt::format("{} = {}, but the {} bytes left in the file hold at most {}: the "
                               "file is truncated or the count is corrupt",
                               what, count, remaining(), room));
  }
}

}  // namespace millsim::geometry::gmsh
