// Throughput of the DEM step on the default dry mill (cases/sala/dry.toml) in steady rotation, at
// a given OpenMP thread count: ball-steps and contacts (ball-ball + ball-wall) per second of wall
// time.
//
// The mill is settled once per process (a static fixture): the charge falls and settles with the
// mill at rest, the drive ramps up, then the mill turns at full speed for a while. The bench needs
// a charge in steady rotation, not the scenario's exact history, so it shortens the rest and the
// ramp (kSettleOverrides) and then turns for MILLSIM_BENCH_SPIN_S seconds (environment, default
// kDefaultSpinTime_s) at full speed, on MILLSIM_BENCH_SETTLE_THREADS threads (default: the OpenMP
// default). Every timed run starts from a copy of that state, so all thread counts see the same
// charge. The fixture prints its contact count, to compare with a full-length run.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "driven_mill.hpp"
#include "millsim/config/config.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/sim/scenario.hpp"
#include "millsim/sim/simulation.hpp"

namespace {

using millsim::bench::DrivenMill;

// Rest and ramp shortened from the scenario's 0.4 s + 0.2 s: the balls start a few millimetres
// apart in the lower part of the drum and need well under 0.2 s to fall onto each other.
const std::vector<std::string> kSettleOverrides = {"drive.start_time_s=0.2",
                                                   "drive.ramp_time_s=0.1"};
// Time at full speed before timing: half a revolution at 57.9 rpm, enough for the shoulder and
// the cascade to form, so that the contact count is that of the running mill.
constexpr double kDefaultSpinTime_s = 0.5;

double env_number(const char* name, double fallback) {
  const char* env = std::getenv(name);
  if (env == nullptr || *env == '\0') return fallback;
  return std::stod(env);
}

// The settled mill, built on first use and shared by every benchmark of this process.
const DrivenMill& settled_mill() {
  static const DrivenMill mill = [] {
    const std::string path = std::string(MILLSIM_SOURCE_DIR) + "/cases/sala/dry.toml";
    millsim::sim::Scenario scenario =
        millsim::sim::build_scenario(millsim::config::load_config(path, kSettleOverrides));
    const millsim::sim::Simulation simulation(std::move(scenario));
    const int default_threads = millsim::thread_count();
    millsim::set_thread_count(static_cast<int>(env_number("MILLSIM_BENCH_SETTLE_THREADS", 0.0)));
    DrivenMill m(simulation);
    const double t_end_s = m.drive().start_time_s + m.drive().ramp_time_s +
                           env_number("MILLSIM_BENCH_SPIN_S", kDefaultSpinTime_s);
    const auto start = std::chrono::steady_clock::now();
    m.advance_to(t_end_s);
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr,
                 "dem_throughput: settled %zu balls to t = %.3f s (%lld steps, %.1f s wall, "
                 "%d threads): %zu pair + %zu wall contacts\n",
                 m.dem().balls().size(), m.time_s(), m.step(), wall_s, millsim::thread_count(),
                 m.dem().pair_contacts(), m.dem().wall_contacts());
    millsim::set_thread_count(default_threads);
    return m;
  }();
  return mill;
}

// Argument: number of OpenMP threads.
void BM_DryMillSteadyStep(benchmark::State& state) {
  const DrivenMill& settled = settled_mill();  // settle before the thread count changes
  const int default_threads = millsim::thread_count();
  millsim::set_thread_count(static_cast<int>(state.range(0)));
  DrivenMill mill = settled;
  double contacts = 0.0;
  for (auto _ : state) {
    mill.advance(1);
    contacts += static_cast<double>(mill.dem().pair_contacts() + mill.dem().wall_contacts());
  }
  millsim::set_thread_count(default_threads);

  const double steps = static_cast<double>(state.iterations());
  const double balls = static_cast<double>(mill.dem().balls().size());
  state.counters["ball_steps_per_s"] =
      benchmark::Counter(steps * balls, benchmark::Counter::kIsRate);
  state.counters["contacts_per_s"] = benchmark::Counter(contacts, benchmark::Counter::kIsRate);
  state.counters["contacts_per_step"] = benchmark::Counter(steps > 0.0 ? contacts / steps : 0.0);
  state.counters["balls"] = benchmark::Counter(balls);
}

// Real time, not the main thread's CPU time: the step runs on an OpenMP team.
BENCHMARK(BM_DryMillSteadyStep)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
