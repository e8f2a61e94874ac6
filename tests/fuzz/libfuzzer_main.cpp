// libFuzzer entry point of one target (MILLSIM_FUZZ_TARGET, see fuzz_targets.hpp): a clean
// millsim::Error is the expected answer to bad input; any other exception escapes, terminates
// the process and libFuzzer saves the input as a crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_targets.hpp"
#include "millsim/core/error.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  millsim::fuzz::quiet_logging();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const millsim::fuzz::Target& target = millsim::fuzz::target(MILLSIM_FUZZ_TARGET);
  try {
    target.run(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const millsim::Error&) {
    // A clear error: the right answer to bad input.
  }
  return 0;
}
