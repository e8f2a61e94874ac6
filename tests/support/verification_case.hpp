// Runs a verification scenario of cases/verification/ the way `millsim verify` does and turns its
// checks into test expectations, so that CI checks exactly what a user runs.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "millsim/config/config.hpp"
#include "millsim/verification/registry.hpp"
#include "millsim/verification/schema.hpp"
#include "record_check.hpp"
#include "sph_cases.hpp"

namespace millsim::test {

// cases/verification/<file> with verification.refine = MILLSIM_SPH_REFINE (default 1), printed
// line by line, every check expected to pass and recorded (record_check.hpp) with the report's
// reference as its source; the report, for further checks.
inline verification::Report expect_verification_passes(const std::string& file,
                                                       std::vector<std::string> sets = {}) {
  sets.push_back("verification.refine=" + std::to_string(sph_refinement()));
  const config::Config cfg =
      config::load_config(std::string(MILLSIM_SOURCE_DIR) + "/cases/verification/" + file, sets,
                          verification::schema());
  const verification::Report rep = verification::run(cfg);
  std::printf("%s\n  reference: %s\n", rep.title.c_str(), rep.reference.c_str());
  for (const auto& line : rep.lines) std::printf("  %s\n", line.c_str());
  for (const auto& c : rep.checks) {
    std::printf("  [%s] %s = %.4g (%s)\n", c.passed() ? "pass" : "FAIL", c.what.c_str(), c.value,
                c.gate_text().c_str());
    using Kind = verification::Check::Kind;
    const double used = c.kind == Kind::at_least
                            ? (c.value > 0.0 && c.limit > 0.0 ? c.limit / c.value : NAN)
                            : (c.limit != 0.0 ? std::abs(c.value) / std::abs(c.limit) : NAN);
    record_report_check(file + ": " + c.what, c.value, c.limit, c.gate_text(), c.passed(),
                        c.kind == Kind::abs_at_most, used, rep.title + "; " + rep.reference);
  }
  // The curves (e.g. the surge front against time), for the validation report's figures.
  if (!rep.series.empty())
    ::testing::Test::RecordProperty(
        "series",
        nlohmann::json{{"case", file}, {"title", rep.title}, {"series", rep.series}}.dump());
  EXPECT_FALSE(rep.checks.empty());
  return rep;
}

}  // namespace millsim::test
