// millsim verify: run a verification scenario and compare it with its reference.
#include <fmt/format.h>
#include <filesystem>
#include <fstream>

#include "commands.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/verification/registry.hpp"
#include "millsim/verification/schema.hpp"

namespace millsim::app {

CLI::App* add_verify(CLI::App& app, VerifyArgs& args) {
  auto* verify = app.add_subcommand(
      "verify",
      "Run a verification scenario (cases/verification/*.toml) and compare it with its reference; "
      "exit code 0 when every check passes, 1 when one fails");
  verify->add_option("case", args.case_file, "Verification scenario file (TOML)")->required();
  verify->add_option("--out", args.out_dir,
                     "Folder for verification.json (the checks, details and curves)");
  verify->add_option("--threads", args.threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  verify->add_option("--set", args.sets,
                     "Override a key: --set verification.refine=2 (repeatable)");
  return verify;
}

int run_verify(const VerifyArgs& args) {
  const auto cfg = millsim::config::load_config(args.case_file, args.sets,
                                                millsim::verification::schema());
  if (!args.out_dir.empty()) std::filesystem::create_directories(args.out_dir);
  if (args.threads > 0) millsim::set_thread_count(args.threads);
  const millsim::verification::Report rep = millsim::verification::run(cfg);
  fmt::print("{}\nreference: {}\n", rep.title, rep.reference);
  for (const auto& line : rep.lines) fmt::print("  {}\n", line);
  for (const auto& c : rep.checks)
    fmt::print("[{}] {} = {:.4g} ({})\n", c.passed() ? "pass" : "FAIL", c.what, c.value,
               c.gate_text());
  fmt::print("{}\n", rep.passed() ? "PASSED" : "FAILED");
  if (!args.out_dir.empty()) {
    const auto path = std::filesystem::path(args.out_dir) / "verification.json";
    std::ofstream out(path);
    out << rep.to_json().dump(2) << "\n";
    if (!out) throw millsim::Error("cannot write " + path.string());
    fmt::print("results in {}\n", path.string());
  }
  return rep.passed() ? millsim::kExitOk : millsim::kExitRuntimeError;
}

}  // namespace millsim::app
