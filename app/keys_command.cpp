// millsim keys: the input reference of the scenario (or verification) keys, as Markdown.
#include <iostream>

#include "commands.hpp"
#include "millsim/config/config.hpp"
#include "millsim/core/error.hpp"
#include "millsim/verification/schema.hpp"

namespace millsim::app {

CLI::App* add_keys(CLI::App& app, KeysArgs& args) {
  auto* keys = app.add_subcommand("keys", "Print the scenario input reference (Markdown)");
  keys->add_flag("--verification", args.verification,
                 "The keys of the verification scenarios (cases/verification/) instead");
  return keys;
}

int run_keys(const KeysArgs& args) {
  std::cout
      << (args.verification ? verification::schema() : config::scenario_schema()).markdown();
  return kExitOk;
}

}  // namespace millsim::app
