// millsim_scale_bench: the cost of a DEM ball-step and the memory per ball as the charge grows
// from the default SALA mill (1 367 balls) to an industrial-diameter slice of about 10⁵ balls.
//
// Each size is cases/sala/dry.toml with the drum's diameter and length changed (same 20 mm balls,
// same filling, same lifters and walls), so the contacts per ball stay alike and only N changes.
// The charge falls from its placement onto the bed for --settle-time seconds with the mill at
// rest (the scenario's drive starts at 0.4 s), then --steps steps are timed from copies of that
// state at each thread count. Memory per ball: the growth of the resident set from before the DEM
// system is copied and initialised to after the settling (its neighbour list and contact
// histories grown with the bed), over N.
//
//   millsim_scale_bench [--sizes D:L,...] [--settle-time S] [--steps N] [--threads 1,2]
//                       [--csv FILE]
#include <CLI/CLI.hpp>

#include <fmt/format.h>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../driven_mill.hpp"
#include "millsim/config/config.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/sim/scenario.hpp"
#include "millsim/sim/simulation.hpp"

namespace {

using millsim::bench::DrivenMill;

// Resident set size of this process in bytes (/proc/self/statm, in pages).
double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  double pages_total = 0.0, pages_resident = 0.0;
  statm >> pages_total >> pages_resident;
  return pages_resident * 4096.0;
}

struct Size {
  double diameter_m, length_m;
};

std::vector<Size> parse_sizes(const std::string& text) {
  std::vector<Size> sizes;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto colon = item.find(':');
    if (colon == std::string::npos)
      throw millsim::Error(
          fmt::format("--sizes: '{}' is not DIAMETER:LENGTH in metres (e.g. 2.0:0.5)", item));
    sizes.push_back({std::stod(item.substr(0, colon)), std::stod(item.substr(colon + 1))});
  }
  return sizes;
}

struct Timing {
  double seconds = 0.0, contacts_per_step = 0.0;
};

Timing time_steps(const DrivenMill& settled, int threads, long long steps) {
  millsim::set_thread_count(threads);
  DrivenMill mill = settled;
  mill.advance(10);  // first touch of the copy by this team
  double contacts = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (long long s = 0; s < steps; ++s) {
    mill.advance(1);
    contacts += static_cast<double>(mill.dem().pair_contacts() + mill.dem().wall_contacts());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {seconds, contacts / static_cast<double>(steps)};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DEM cost per ball-step and memory per ball against the charge size"};
  std::string sizes_text = "0.3:0.45,1.0:0.5,2.0:0.5";
  double settle_time_s = 0.15;
  long long steps = 400;
  std::vector<int> thread_counts = {1, 2};
  std::string csv_path;
  app.add_option("--sizes", sizes_text, "drum DIAMETER:LENGTH pairs in metres")
      ->capture_default_str();
  app.add_option("--settle-time", settle_time_s, "fall onto the bed before timing [s]")
      ->capture_default_str();
  app.add_option("--steps", steps, "timed steps per size and thread count")->capture_default_str();
  app.add_option("--threads", thread_counts, "thread counts to time")->capture_default_str();
  app.add_option("--csv", csv_path, "also write the table as CSV");
  CLI11_PARSE(app, argc, argv);

  try {
    const std::vector<Size> sizes = parse_sizes(sizes_text);
    const std::string path = std::string(MILLSIM_SOURCE_DIR) + "/cases/sala/dry.toml";
    std::string csv =
        "diameter_m,length_m,balls,threads,contacts_per_ball,ns_per_ball_step,"
        "ball_steps_per_s,bytes_per_ball\n";
    std::printf("%8s %8s %8s %8s %10s %12s %14s %14s\n", "D [m]", "L [m]", "balls", "threads",
                "contacts/N", "ns/ball-step", "ball-steps/s", "bytes/ball");
    const int default_threads = millsim::thread_count();
    for (const Size& size : sizes) {
      const std::vector<std::string> sets = {
          fmt::format("mill.inner_diameter_m={}", size.diameter_m),
          fmt::format("mill.length_m={}", size.length_m)};
      const millsim::sim::Simulation simulation(
          millsim::sim::build_scenario(millsim::config::load_config(path, sets)));
      const double rss_before = resident_bytes();
      millsim::set_thread_count(default_threads);
      DrivenMill settled(simulation);
      const auto start = std::chrono::steady_clock::now();
      settled.advance_to(settle_time_s);
      const double balls = static_cast<double>(settled.dem().balls().size());
      const double bytes_per_ball = (resident_bytes() - rss_before) / balls;
      std::fprintf(stderr, "settled D = %.2f m, L = %.2f m: %.0f balls, %lld steps in %.1f s\n",
                   size.diameter_m, size.length_m, balls, settled.step(),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      for (int threads : thread_counts) {
        const Timing t = time_steps(settled, threads, steps);
        const double ball_steps = balls * static_cast<double>(steps);
        std::printf("%8.2f %8.2f %8.0f %8d %10.3f %12.1f %14.3e %14.0f\n", size.diameter_m,
                    size.length_m, balls, threads, t.contacts_per_step / balls,
                    1e9 * t.seconds / ball_steps, ball_steps / t.seconds, bytes_per_ball);
        std::fflush(stdout);
        csv += fmt::format("{},{},{:.0f},{},{:.4f},{:.2f},{:.4e},{:.0f}\n", size.diameter_m,
                           size.length_m, balls, threads, t.contacts_per_step / balls,
                           1e9 * t.seconds / ball_steps, ball_steps / t.seconds, bytes_per_ball);
      }
    }
    millsim::set_thread_count(default_threads);
    if (!csv_path.empty()) std::ofstream(csv_path) << csv;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "millsim_scale_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
