// A validated scenario file: TOML parsed, command-line overrides applied, every key checked
// against the schema (unknown key, wrong type, out of range: InputError naming key and value).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "millsim/config/schema.hpp"

namespace millsim::config {

class Config {
 public:
  double real(const std::string& key) const;
  // The word a number key was given instead of a number (one of its spec's choices, e.g. "auto"),
  // or "" when it holds a number.
  const std::string& word(const std::string& key) const;
  long long integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  const std::string& string(const std::string& key) const;
  std::vector<double> reals(const std::string& key) const;
  std::vector<long long> integers(const std::string& key) const;
  bool is_set(const std::string& key) const;     // given in the file or by --set (not a default)
  bool has_value(const std::string& key) const;  // set or has a default

  const std::filesystem::path& source() const { return source_; }
  const std::string& canonical_text() const { return canonical_; }  // every key, sorted, TOML
  std::string text_of(const std::string& key) const;                // value as TOML text

 private:
  friend Config parse_config(const std::string&, const std::filesystem::path&,
                             const std::vector<std::string>&, const Schema&);
  struct Value {
    KeyType type;
    double real = 0;
    long long integer = 0;
    bool boolean = false;
    std::string string;
    std::vector<double> reals;
    std::vector<long long> integers;
    std::string text;
    bool from_user = false;
  };
  const Value& get(const std::string& key, KeyType type) const;
  std::map<std::string, Value> values_;
  std::filesystem::path source_;
  std::string canonical_;
};

// Parses TOML text; `overrides` are "key=value" strings (value in TOML syntax, or a bare string).
Config parse_config(const std::string& toml_text, const std::filesystem::path& source,
                    const std::vector<std::string>& overrides,
                    const Schema& schema = scenario_schema());
Config load_config(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                   const Schema& schema = scenario_schema());

}  // namespace millsim::config
