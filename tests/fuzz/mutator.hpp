// Deterministic mutations of parser inputs for the corpus-replay test: the same seed gives the
// same inputs on every machine and compiler (own generator, no std:: distributions).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace millsim::fuzz {

// SplitMix64 (Steele, Lea & Flood 2014): tiny, fast, and the same sequence everywhere.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  std::size_t below(std::size_t n);  // uniform enough in [0, n); n > 0
  bool one_in(std::size_t n) { return below(n) == 0; }

 private:
  std::uint64_t state_;
};

// Mutates inputs with the operations of coverage-guided fuzzers (libFuzzer, AFL): bit flips,
// byte changes, insertion and deletion, truncation, duplication, splicing with another corpus
// input, dictionary tokens, and substitution of number texts and 32-bit binary words by
// boundary values (1e308, -0, nan, 4294967295, ...).
class Mutator {
 public:
  Mutator(std::uint64_t seed, std::vector<std::string> dictionary,
          const std::vector<std::string>& corpus);

  // One to four stacked mutations of `input`, at most max_size bytes.
  std::string mutate(std::string input);

  static constexpr std::size_t max_size = 1 << 16;

 private:
  void mutate_once(std::string& s);
  void replace_number(std::string& s);
  void replace_binary_word(std::string& s);

  SplitMix64 rng_;
  std::vector<std::string> dictionary_;
  const std::vector<std::string>& corpus_;
};

}  // namespace millsim::fuzz
