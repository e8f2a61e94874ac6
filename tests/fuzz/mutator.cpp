#include "mutator.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <limits>

namespace millsim::fuzz {

namespace {

// Text numbers the parsers must refuse or handle: range limits, signed zero, NaN and infinity,
// integer limits, and forms TOML allows or forbids (hex, underscores, leading zeros).
constexpr std::array<const char*, 30> kNumbers = {"1e308",
                                                  "-1e308",
                                                  "1e309",
                                                  "-0",
                                                  "-0.0",
                                                  "0",
                                                  "nan",
                                                  "-nan",
                                                  "+inf",
                                                  "-inf",
                                                  "4294967295",
                                                  "4294967296",
                                                  "2147483647",
                                                  "-2147483648",
                                                  "-1",
                                                  "1e-320",
                                                  "5e-324",
                                                  "1e9",
                                                  "1e18",
                                                  "1e-9",
                                                  "0x10",
                                                  "0o777",
                                                  "1_000_000",
                                                  "007",
                                                  "9223372036854775807",
                                                  "9223372036854775808",
                                                  "-9223372036854775808",
                                                  "18446744073709551615",
                                                  "3.4028235e38",
                                                  "1."};

// 32-bit words at the edges: for a triangle count (0, 1, 2^31, 2^32 - 1) and float coordinates
// (NaN, infinities, -0, largest and smallest, a denormal).
constexpr std::array<std::uint32_t, 14> kWords = {
    0u,          1u,          0x7fffffffu, 0x80000000u, 0xffffffffu, 0x0000ffffu, 0x00010000u,
    0x7fc00000u, 0x7f800000u, 0xff800000u, 0x00800000u, 0x7f7fffffu, 0x00000001u, 0x3f800000u};

constexpr std::array<char, 12> kBytes = {'\0', '\n', '\r', ' ', '"',    '\'',
                                         '[',  ']',  '=',  '.', '\x7f', '\xff'};

bool numeric_char(char c) {
  return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' ||
         c == '+' || c == '-' || c == '_';
}

}  // namespace

std::uint64_t SplitMix64::next() {
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::size_t SplitMix64::below(std::size_t n) {
  return static_cast<std::size_t>(next() % n);
}

Mutator::Mutator(std::uint64_t seed, std::vector<std::string> dictionary,
                 const std::vector<std::string>& corpus)
    : rng_(seed), dictionary_(std::move(dictionary)), corpus_(corpus) {}

std::string Mutator::mutate(std::string input) {
  // Mostly one change, sometimes a few: heavily stacked mutations are refused at the first
  // syntax check and reach nothing deeper.
  const std::size_t rounds = rng_.one_in(2) ? 1 : 2 + rng_.below(3);
  for (std::size_t r = 0; r < rounds; ++r) mutate_once(input);
  if (input.size() > max_size) input.resize(max_size);
  return input;
}

void Mutator::replace_number(std::string& s) {
  // Number-like runs containing a digit; pick one and put a boundary value in its place.
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  for (std::size_t i = 0; i < s.size();) {
    if (!numeric_char(s[i])) {
      ++i;
      continue;
    }
    std::size_t j = i;
    bool digit = false;
    while (j < s.size() && numeric_char(s[j]))
      digit |= std::isdigit(static_cast<unsigned char>(s[j++])) != 0;
    if (digit) runs.emplace_back(i, j - i);
    i = j;
  }
  const std::string value = kNumbers[rng_.below(kNumbers.size())];
  if (runs.empty()) {
    s.insert(rng_.below(s.size() + 1), value);
    return;
  }
  const auto [pos, len] = runs[rng_.below(runs.size())];
  s.replace(pos, len, value);
}

void Mutator::replace_binary_word(std::string& s) {
  if (s.size() < 4) return;
  std::uint32_t word = kWords[rng_.below(kWords.size())];
  if (rng_.one_in(4)) word = static_cast<std::uint32_t>(rng_.next());
  // The triangle count of a binary STL sits at byte 80: aim there a quarter of the time.
  std::size_t pos = s.size() >= 84 && rng_.one_in(4) ? 80 : rng_.below(s.size() - 3);
  // Or at a float of a triangle record (a coordinate or a normal component).
  if (s.size() >= 88 && rng_.one_in(3)) pos = 84 + 4 * rng_.below((s.size() - 84) / 4);
  if (pos + 4 > s.size()) pos = s.size() - 4;
  for (int b = 0; b < 4; ++b) s[pos + b] = static_cast<char>((word >> (8 * b)) & 0xffu);
}

void Mutator::mutate_once(std::string& s) {
  const std::size_t n = s.size();
  switch (rng_.below(12)) {
    case 0:  // flip one bit
      if (n) s[rng_.below(n)] ^= static_cast<char>(1u << rng_.below(8));
      return;
    case 1:  // set one byte to a special or random value
      if (n) {
        s[rng_.below(n)] =
            rng_.one_in(2) ? kBytes[rng_.below(kBytes.size())] : static_cast<char>(rng_.below(256));
      }
      return;
    case 2: {  // insert random bytes
      std::string bytes(1 + rng_.below(8), '\0');
      for (char& c : bytes) c = static_cast<char>(rng_.below(256));
      s.insert(rng_.below(n + 1), bytes);
      return;
    }
    case 3:  // delete a range
      if (n) {
        const std::size_t pos = rng_.below(n);
        s.erase(pos, 1 + rng_.below(std::min<std::size_t>(64, n - pos)));
      }
      return;
    case 4:  // truncate
      s.resize(n ? rng_.below(n) : 0);
      return;
    case 5: {  // splice: a prefix of this input and a suffix of another
      if (corpus_.empty()) return;
      const std::string& other = corpus_[rng_.below(corpus_.size())];
      const std::size_t cut = rng_.below(n + 1);
      const std::size_t from = rng_.below(other.size() + 1);
      s = s.substr(0, cut) + other.substr(from);
      return;
    }
    case 6: {  // duplicate a chunk somewhere else
      if (!n) return;
      const std::size_t pos = rng_.below(n);
      const std::string chunk = s.substr(pos, 1 + rng_.below(std::min<std::size_t>(256, n - pos)));
      const std::size_t copies = rng_.one_in(8) ? 1 + rng_.below(64) : 1;
      std::string repeated;
      for (std::size_t c = 0; c < copies; ++c) repeated += chunk;
      s.insert(rng_.below(n + 1), repeated);
      return;
    }
    case 7:  // insert a dictionary token
    case 8:
      if (!dictionary_.empty())
        s.insert(rng_.below(n + 1), dictionary_[rng_.below(dictionary_.size())]);
      return;
    case 9:  // overwrite a word (letters, digits, _) with a dictionary token
      if (n && !dictionary_.empty()) {
        std::size_t pos = rng_.below(n);
        const auto word = [&](char c) {
          return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
        };
        while (pos > 0 && word(s[pos - 1])) --pos;
        std::size_t end = pos;
        while (end < n && word(s[end])) ++end;
        s.replace(pos, end - pos, dictionary_[rng_.below(dictionary_.size())]);
      }
      return;
    case 10:
      replace_number(s);
      return;
    case 11:
      replace_binary_word(s);
      return;
  }
}

}  // namespace millsim::fuzz
