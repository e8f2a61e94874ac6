// millsim side of the 3-D dam-break SPH throughput benchmark (bench/pysph/README.md has the case
// and the PySPH side): 102 400 fluid particles at dp = 5 mm in a closed 1.0 × 0.6 × 0.16 m tank,
// Wendland C2 with h = 1.3 dp, c₀ = 10 √(2 g 0.4), α = 0.1, δ = 0.1, Δt = 0.25 h / c₀. Times a
// fixed number of steps after a warm-up and prints one JSON line with the keys report.py reads.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>

#include "millsim/core/constants.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/geometry/box.hpp"
#include "millsim/sph/lattice.hpp"
#include "millsim/sph/system.hpp"

int main(int argc, char** argv) {
  using namespace millsim;
  CLI::App app{"millsim SPH throughput: 3-D dam break (bench/pysph/README.md)"};
  int threads = 1, steps = 200, warmup = 5;
  double dp = 0.005, h_factor = 1.3;
  std::string tag = "default";
  app.add_option("--threads", threads, "OpenMP threads");
  app.add_option("--steps", steps, "timed steps");
  app.add_option("--warmup", warmup, "untimed steps before them");
  app.add_option("--dp", dp, "particle spacing, m");
  app.add_option("--h-factor", h_factor, "h / dp");
  app.add_option("--tag", tag, "label of the run");
  CLI11_PARSE(app, argc, argv);
  set_thread_count(threads);

  const Vec3 lo(0.0, 0.0, 0.0), hi(1.0, 0.6, 0.16);
  const geometry::Surface tank = geometry::surface_at_rest(geometry::closed_box(lo, hi, "tank"));
  sph::SphSettings st;
  st.dimension = 3;
  st.dp_m = dp;
  st.h_factor = h_factor;
  st.eos.c0_m_s = 10.0 * std::sqrt(2.0 * kStandardGravity_m_s2 * 0.4);
  st.alpha = 0.1;
  st.delta = 0.1;
  st.viscosity_Pa_s = 1e-3;
  st.domain_lower_m = lo - Vec3::Constant(0.05);
  st.domain_upper_m = hi + Vec3::Constant(0.05);
  sph::LatticeSpec ls;
  ls.dp_m = dp;
  ls.wall_depth_m = st.support_m();
  ls.seed_m = Vec3(0.1, 0.2, 0.08);
  const sph::Lattice lattice = sph::build_lattice({&tank}, ls);
  const auto column = sph::points_in_box(lattice.fluid_points_m, lo, Vec3(0.2, 0.4, 0.16));
  sph::SphSystem sys(sph::fluid_at_rest(column, lattice.cell_volume, st.eos, st.gravity_m_s2, dp),
                     lattice.walls, {&tank}, st);
  sys.initialise();
  const double dt = 0.25 * st.h_m() / st.eos.c0_m_s;
  for (int s = 0; s < warmup; ++s) sys.step(dt);
  double load[3] = {0, 0, 0};
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) load[0] = -1;
    std::fclose(f);
  }
  const std::clock_t cpu0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) sys.step(dt);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const double nf = static_cast<double>(sys.fluid().size());
  const double nw = static_cast<double>(sys.walls().size());
  nlohmann::json j = {{"code", "millsim"},
                      {"tag", tag},
                      {"threads", threads},
                      {"fluid_particles", sys.fluid().size()},
                      {"wall_particles", sys.walls().size()},
                      {"steps", steps},
                      {"warmup_steps", warmup},
                      {"seconds", seconds},
                      {"cpu_seconds", cpu},
                      {"particle_steps_per_s", nf * steps / seconds},
                      {"total_particle_steps_per_s", (nf + nw) * steps / seconds},
                      {"rhs_evals_per_step", 1},
                      {"dt", dt},
                      {"dp", dp},
                      {"h_factor", h_factor},
                      {"neighbour_rebuilds", sys.neighbour_rebuilds()},
                      {"neighbour_pairs", sys.neighbour_pairs()},
                      {"max_speed_m_s", sys.max_speed_m_s()},
                      {"loadavg_start", {load[0], load[1], load[2]}}};
  std::printf("%s\n", j.dump().c_str());
  return 0;
}
