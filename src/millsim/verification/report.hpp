// What a verification case returns: its comparisons with the reference, each with its gate, the
// details and the curves for plots (`millsim verify` prints it and writes verification.json).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace millsim::verification {

// One comparison with its gate.
struct Check {
  enum class Kind { abs_at_most, at_most, at_least };
  std::string what;  // e.g. "floor load / (rho g H) - 1"
  double value = 0.0;
  double limit = 0.0;
  Kind kind = Kind::abs_at_most;
  bool passed() const;
  std::string gate_text() const;  // "|x| <= 0.01" etc.
};

Check abs_at_most(std::string what, double value, double limit);  // |value| <= limit
Check at_most(std::string what, double value, double limit);      // value <= limit
Check at_least(std::string what, double value, double limit);     // value >= limit

struct Report {
  std::string title;               // the case and its resolution
  std::string reference;           // what it is compared with
  std::vector<std::string> lines;  // the details, one line each
  std::vector<Check> checks;
  nlohmann::json series = nlohmann::json::object();  // curves for plots, e.g. {"T": [...]}
  bool passed() const;
  nlohmann::json to_json() const;
};

}  // namespace millsim::verification
