// The verification cases by name: the one table of the names `verification.case` may take, each
// with a one-line description and the function that runs it from its scenario.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "millsim/config/config.hpp"
#include "millsim/verification/report.hpp"

namespace millsim::verification {

struct Case {
  std::string_view name;         // the value of verification.case
  std::string_view description;  // one line: the set-up and its reference
  Report (*run)(const config::Config& cfg);
};

// Every case, in the order of docs/verification-reference.md.
const std::vector<Case>& cases();

// The case of that name, or null.
const Case* find_case(std::string_view name);

// The names, in the table's order.
std::vector<std::string> case_names();

// "one of "a", "b", ..." for a message about verification.case.
std::string allowed_cases_text();

// Runs the case a verification scenario names (schema: verification::schema()); an unset or
// unknown verification.case is an InputError naming the key, the value and the allowed names.
Report run(const config::Config& cfg);

}  // namespace millsim::verification
