// The schema of the verification scenarios in cases/verification/ (`millsim verify`): their keys,
// with the allowed verification.case names taken from the registry; docs/verification-reference.md
// is generated from it.
#pragma once

#include "millsim/config/schema.hpp"

namespace millsim::verification {

const config::Schema& schema();

}  // namespace millsim::verification
