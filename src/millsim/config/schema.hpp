// The scenario schema: every key a scenario file may hold, with its type, default, unit, range and
// meaning. Parsing validates against it; docs/input-reference.md is generated from it.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace millsim::config {

enum class KeyType { real, integer, boolean, string, real_list, integer_list };

struct KeySpec {
  std::string key;  // dotted path, e.g. "mill.inner_diameter_m"
  KeyType type = KeyType::real;
  std::string default_text;  // TOML literal of the default; empty: the key has no default
  std::string unit;          // SI unit, "-" for dimensionless
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;
  std::vector<std::string>
      choices;  // allowed strings, if restricted; a real key: words it takes too
  std::string doc;
};

class Schema {
 public:
  Schema& add(KeySpec spec);
  const KeySpec* find(const std::string& key) const;
  bool is_section(const std::string& prefix) const;  // some key starts with "prefix."
  const std::vector<KeySpec>& keys() const { return keys_; }
  std::vector<std::string> sections() const;
  std::string range_text(const KeySpec& spec) const;                    // "(0, 20]" etc.
  std::string markdown() const;                                         // the input reference
  void set_preamble(std::string text) { preamble_ = std::move(text); }  // markdown()'s opening
  std::string suggestion(const std::string& unknown_key) const;         // closest known key, or ""

 private:
  std::vector<KeySpec> keys_;
  std::string preamble_;
};

// The schema of millsim scenario files.
const Schema& scenario_schema();

}  // namespace millsim::config
