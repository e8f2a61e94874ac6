// fuzz_run TARGET FILE...: feeds files to one fuzz target and prints what each gives (accepted,
// the millsim::Error message, or the exception that escaped), to reproduce a finding without
// libFuzzer. Exit code 1 if anything but millsim::Error escaped.
// fuzz_run --dict TARGET: the target's mutation tokens as a libFuzzer dictionary (-dict=FILE).
#include <cstdio>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>

#include "fuzz_targets.hpp"
#include "millsim/core/error.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: fuzz_run TARGET FILE...   (targets:");
    for (const auto& t : millsim::fuzz::targets())
      std::fprintf(stderr, " %s", std::string(t.name).c_str());
    std::fprintf(stderr, ")\n");
    return 2;
  }
  if (std::string(argv[1]) == "--dict") {
    for (const auto& token : millsim::fuzz::target(argv[2]).dictionary()) {
      std::printf("\"");
      for (const unsigned char c : token) {
        if (c == '"' || c == '\\' || c < 0x20 || c >= 0x7f)
          std::printf("\\x%02X", c);
        else
          std::printf("%c", c);
      }
      std::printf("\"\n");
    }
    return 0;
  }
  const millsim::fuzz::Target& target = millsim::fuzz::target(argv[1]);
  int status = 0;
  for (int i = 2; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    try {
      target.run(bytes.str());
      std::printf("%s: accepted\n", argv[i]);
    } catch (const millsim::Error& e) {
      std::printf("%s: refused: %s\n", argv[i], e.what());
    } catch (const std::exception& e) {
      std::printf("%s: FINDING: std::exception escaped: %s\n", argv[i], e.what());
      status = 1;
    }
  }
  return status;
}
