#include "commands.hpp"

#include <utility>

#include "millsim/core/parallel.hpp"

namespace millsim::app {

sim::Scenario load_scenario(const config::Config& cfg, int threads, const std::string& out_dir) {
  sim::Scenario scenario = sim::build_scenario(cfg);
  if (threads > 0) scenario.threads = threads;
  set_thread_count(scenario.threads);
  if (!out_dir.empty()) scenario.output.directory = out_dir;
  return scenario;
}

}  // namespace millsim::app
