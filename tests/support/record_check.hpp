// Verification comparisons as gtest expectations that also record themselves: each check becomes a
// test property `check_<n>` holding a compact JSON object (what, value, reference, unit, error,
// gate, passed, source), so `--gtest_output=json:FILE` carries every number the validation report
// (tools/validation_report.py, docs/validation.md) shows. Each function performs the EXPECT it
// replaces, with the same comparison, so a test's behaviour does not change.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace millsim::test {

// What is compared, in which unit, and where the reference comes from (paper, equation).
struct CheckInfo {
  std::string what;
  std::string unit;    // of value and reference ("" for a ratio)
  std::string source;  // e.g. "Hertz theory (Johnson 1985, eq. 4.22)"
};

// How the gate compares: `at_most` is <= (EXPECT_NEAR, EXPECT_LE), `below` is strict
// (EXPECT_LT, EXPECT_GT).
enum class Bound { at_most, below };

namespace detail {

// Records the check as property check_<n> (n counts the properties of the running test) and
// expects it to have passed.
inline void record(const CheckInfo& info, double value, std::optional<double> reference,
                   std::optional<double> error, const char* error_kind, double limit,
                   const std::string& gate, double gate_used, bool passed) {
  nlohmann::json j;
  j["what"] = info.what;
  j["value"] = value;  // nlohmann writes a non-finite number as null
  j["reference"] = reference ? nlohmann::json(*reference) : nlohmann::json();
  j["unit"] = info.unit;
  j["error"] = error ? nlohmann::json(*error) : nlohmann::json();
  j["error_kind"] = error_kind ? nlohmann::json(error_kind) : nlohmann::json();
  j["limit"] = (limit);
  j["gate"] = gate;
  j["gate_used"] = std::isfinite(gate_used) ? nlohmann::json(gate_used) : nlohmann::json();
  j["passed"] = passed;
  j["source"] = info.source;
  int n = 1;
  if (const auto* test = ::testing::UnitTest::GetInstance()->current_test_info())
    n += test->result()->test_property_count();
  ::testing::Test::RecordProperty("check_" + std::to_string(n), j.dump());
  EXPECT_TRUE(passed) << info.what << " = " << value << " " << info.unit
                      << (reference ? " against " + std::to_string(*reference) : std::string())
                      << ", gate " << gate << " (" << info.source << ")";
}

inline std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

}  // namespace detail

// |value / reference - 1| <= tolerance (or < with Bound::below): the relative error.
inline bool expect_relative(const CheckInfo& info, double value, double reference, double tolerance,
                            Bound bound = Bound::at_most) {
  const double error = value / reference - 1.0;
  const bool passed =
      bound == Bound::at_most ? std::abs(error) <= tolerance : std::abs(error) < tolerance;
  detail::record(info, value, reference, error, "relative", tolerance,
                 std::string("within ") + (bound == Bound::below ? "<" : "") +
                     detail::number(100.0 * tolerance) + " %",
                 std::abs(error) / tolerance, passed);
  return passed;
}

// |value - reference| <= tolerance (EXPECT_NEAR; < with Bound::below): the absolute error, in the
// unit of the value.
inline bool expect_near(const CheckInfo& info, double value, double reference, double tolerance,
                        Bound bound = Bound::at_most) {
  const double error = value - reference;
  const bool passed =
      bound == Bound::at_most ? std::abs(error) <= tolerance : std::abs(error) < tolerance;
  detail::record(info, value, reference, error, "absolute", tolerance,
                 std::string("within ") + (bound == Bound::below ? "<" : "") + "±" +
                     detail::number(tolerance) + (info.unit.empty() ? "" : " ") + info.unit,
                 std::abs(error) / tolerance, passed);
  return passed;
}

// A bound that is not a comparison with a reference (a sanity check): value <= limit (or <).
inline bool expect_at_most(const CheckInfo& info, double value, double limit,
                           Bound bound = Bound::at_most) {
  const bool passed = bound == Bound::at_most ? value <= limit : value < limit;
  detail::record(info, value, std::nullopt, std::nullopt, nullptr, limit,
                 std::string(bound == Bound::at_most ? "<= " : "< ") + detail::number(limit),
                 limit > 0.0 && value >= 0.0 ? value / limit : NAN, passed);
  return passed;
}

// value >= limit (or >): a sanity bound, reference null.
inline bool expect_at_least(const CheckInfo& info, double value, double limit,
                            Bound bound = Bound::at_most) {
  const bool passed = bound == Bound::at_most ? value >= limit : value > limit;
  detail::record(info, value, std::nullopt, std::nullopt, nullptr, limit,
                 std::string(bound == Bound::at_most ? ">= " : "> ") + detail::number(limit),
                 limit > 0.0 && value > 0.0 ? limit / value : NAN, passed);
  return passed;
}

// A condition that is not a number (bit-identical results): value 1 or 0, reference null.
inline bool expect_true(const CheckInfo& info, bool condition, const std::string& gate) {
  detail::record(info, condition ? 1.0 : 0.0, std::nullopt, std::nullopt, nullptr, 1.0, gate,
                 condition ? 0.0 : NAN, condition);
  return condition;
}

// A check of a `millsim verify` report (src/millsim/verification/report.hpp): its value is already
// the deviation (|x| <= limit: error = value) or the bounded quantity (reference null); its source
// the report's reference. gate_used: the fraction of the gate the value uses (NaN when unknown).
inline bool record_report_check(const std::string& what, double value, double limit,
                                const std::string& gate, bool passed, bool is_deviation,
                                double gate_used, const std::string& source) {
  detail::record(CheckInfo{what, "", source}, value, std::nullopt,
                 is_deviation ? std::optional<double>(value) : std::nullopt,
                 is_deviation ? "deviation" : nullptr, limit, gate, gate_used, passed);
  return passed;
}

}  // namespace millsim::test
