// The checks and reports of the verification cases: gates, pass/fail and JSON.
#include "millsim/verification/report.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <utility>

namespace millsim::verification {

bool Check::passed() const {
  if (!std::isfinite(value)) return false;
  switch (kind) {
    case Kind::abs_at_most:
      return std::abs(value) <= limit;
    case Kind::at_most:
      return value <= limit;
    case Kind::at_least:
      return value >= limit;
  }
  return false;
}

std::string Check::gate_text() const {
  switch (kind) {
    case Kind::abs_at_most:
      return fmt::format("|x| <= {:.3g}", limit);
    case Kind::at_most:
      return fmt::format("x <= {:.3g}", limit);
    case Kind::at_least:
      return fmt::format("x >= {:.3g}", limit);
  }
  return "";
}

bool Report::passed() const {
  return !checks.empty() &&
         std::all_of(checks.begin(), checks.end(), [](const Check& c) { return c.passed(); });
}

nlohmann::json Report::to_json() const {
  nlohmann::json j;
  j["case"] = title;
  j["reference"] = reference;
  j["passed"] = passed();
  j["details"] = lines;
  j["checks"] = nlohmann::json::array();
  for (const Check& c : checks)
    j["checks"].push_back(
        {{"what", c.what}, {"value", c.value}, {"gate", c.gate_text()}, {"passed", c.passed()}});
  j["series"] = series;
  return j;
}

Check abs_at_most(std::string what, double value, double limit) {
  return Check{std::move(what), value, limit, Check::Kind::abs_at_most};
}
Check at_most(std::string what, double value, double limit) {
  return Check{std::move(what), value, limit, Check::Kind::at_most};
}
Check at_least(std::string what, double value, double limit) {
  return Check{std::move(what), value, limit, Check::Kind::at_least};
}

}  // namespace millsim::verification
