// Exceptions with messages a user can act on. The CLI maps them to one line and an exit code.
// A module's message names a parameter to change as {dem.dt_fraction} (core/parameter_refs.hpp).
#pragma once

#include <stdexcept>
#include <string>

namespace millsim {

// Any failure the user can fix: a broken file, an impossible request.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad scenario input: names the key, the offending value and what was expected (exit code 2).
class InputError : public Error {
 public:
  InputError(std::string key, std::string value, std::string expected)
      : Error(key + " = " + value + ": expected " + expected),
        key_(std::move(key)),
        value_(std::move(value)),
        expected_(std::move(expected)) {}
  const std::string& key() const { return key_; }
  const std::string& value() const { return value_; }
  const std::string& expected() const { return expected_; }

 private:
  std::string key_;
  std::string value_;
  std::string expected_;
};

// A run that became physically or numerically invalid (NaN, lost particle, ...): exit code 3.
class InstabilityError : public Error {
 public:
  using Error::Error;
};

// Exit codes of the command line program.
inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntimeError = 1;
inline constexpr int kExitInputError = 2;
inline constexpr int kExitInstability = 3;
inline constexpr int kExitInterrupted = 130;

}  // namespace millsim
