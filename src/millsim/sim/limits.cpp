#include "millsim/sim/limits.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <utility>

#include "millsim/analysis/torque_meter.hpp"
#include "millsim/config/schema.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/types.hpp"
#include "millsim/sim/charge.hpp"

namespace millsim::sim {

namespace {

// The neighbour cells of DemSystem have an edge of 2 r_max plus a Verlet skin of 0.1 r_max
// (src/millsim/dem/system.cpp); its wall-contact cells have an edge of r_max and reach r_max.
constexpr double kBallCellRadii = 2.1;
// The densest packing of equal spheres, π/√18 (Kepler; Hales 2005): no charge holds more.
constexpr double kDensestPacking = 0.74048;
// Simulation pads the mill's box by this fraction of its largest extent plus one diameter.
constexpr double kDomainMarginFraction = 0.05;
constexpr double kBytesPerCell = sizeof(Index);

std::string num(double v) {
  return fmt::format("{:.4g}", v);
}

std::string bytes_text(double bytes) {
  constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
  if (bytes >= 1024.0 * kGiB) return fmt::format("{:.3g} TiB", bytes / (1024.0 * kGiB));
  if (bytes >= kGiB) return fmt::format("{:.3g} GiB", bytes / kGiB);
  if (bytes >= 1024.0 * 1024.0) return fmt::format("{:.3g} MiB", bytes / (1024.0 * 1024.0));
  return fmt::format("{:.3g} KiB", bytes / 1024.0);
}

// The key that sets the largest ball.
const char* size_key(const ChargeSpec& c) {
  switch (c.distribution) {
    case SizeDistribution::uniform:
    case SizeDistribution::gaudin_schuhmann:
    case SizeDistribution::rosin_rammler:
      return "charge.diameter_max_m";
    case SizeDistribution::list:
      return "charge.sizes_m";
    case SizeDistribution::mono:
      break;
  }
  return "charge.diameter_m";
}

double largest_diameter_m(const ChargeSpec& c) {
  if (c.distribution == SizeDistribution::list)
    return c.sizes_m.empty() ? 0.0 : *std::max_element(c.sizes_m.begin(), c.sizes_m.end());
  if (c.distribution == SizeDistribution::mono) return c.diameter_m;
  return c.diameter_max_m;
}

// Radius of the walls' nodes: the shell, or the base corners of the lifters, which stand on the
// tangent line and so reach slightly beyond it.
double wall_radius_m(const Scenario& s) {
  const double r = s.mill_radius_m();
  if (!s.liner_stl.empty() || s.drum.lifters.count == 0) return r;
  return std::hypot(r, 0.5 * s.drum.lifters.width_m);
}

double ball_grid_cells(const Scenario& s, double d_max_m) {
  const double rw = wall_radius_m(s);
  const double margin = kDomainMarginFraction * std::max(2.0 * rw, s.drum.length_m) + d_max_m;
  const double cell = kBallCellRadii * 0.5 * d_max_m;
  const auto dim = [&](double extent) { return std::max(1.0, std::floor(extent / cell)); };
  const double xy = dim(2.0 * rw + 2.0 * margin);
  return xy * xy * dim(s.drum.length_m + 2.0 * margin);
}

double wall_grid_cells(const Scenario& s, double d_max_m) {
  const double r = 0.5 * d_max_m;
  const auto dim = [&](double extent) { return std::max(1.0, std::ceil(extent / r + 4.0)); };
  const double xy = dim(2.0 * wall_radius_m(s));
  return xy * xy * dim(s.drum.length_m);
}

// The smallest ball diameter for which both grids stay within their limits (bisection).
double smallest_gridable_diameter_m(const Scenario& s) {
  double lo = 0.0, hi = s.drum.inner_diameter_m;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (ball_grid_cells(s, mid) > kMaxBallGridCells || wall_grid_cells(s, mid) > kMaxWallGridCells)
      lo = mid;
    else
      hi = mid;
  }
  return hi;
}

// Read a cgroup memory limit ("max" or bytes); infinity when there is none.
double cgroup_limit_bytes(const char* path) {
  std::ifstream in(path);
  std::string text;
  if (!(in >> text) || text == "max") return std::numeric_limits<double>::infinity();
  try {
    const double v = std::stod(text);
    return v > 0.0 ? v : std::numeric_limits<double>::infinity();
  } catch (const std::exception&) {
    return std::numeric_limits<double>::infinity();
  }
}

// Refuses a step longer than a torque sampling interval (naming interval_key) or one that gives
// more than run.max_steps steps (naming steps_key); `how` says where the step came from.
struct StepKeys {
  std::string interval_key, interval_value, steps_key, steps_value, how;
};
void check_steps_and_sampling(const Scenario& s, double dt_s, const StepKeys& k) {
  const double sample_interval_s = 1.0 / s.torque.sample_rate_hz;
  if (dt_s > sample_interval_s)
    throw InputError(k.interval_key, k.interval_value,
                     fmt::format("a time step no longer than the torque sampling interval 1 / "
                                 "analysis.sample_rate_hz = {} s, but the step is {} s{}",
                                 num(sample_interval_s), num(dt_s), k.how));
  const double steps = s.end_time_s / dt_s;
  if (steps > static_cast<double>(s.max_steps))
    throw InputError(
        k.steps_key, k.steps_value,
        fmt::format("at most run.max_steps = {} steps, but run.end_time_s / dt = {} s / {} s = "
                    "{:.3g} steps{}; shorten the run, use a longer step, or raise run.max_steps",
                    s.max_steps, num(s.end_time_s), num(dt_s), steps, k.how));
}

}  // namespace

RunSize estimate_run_size(const Scenario& s) {
  RunSize z;
  const double d_max = largest_diameter_m(s.charge);
  z.balls = ball_count_estimate(s);
  z.lattice_sites = lattice_site_count(s, d_max);
  z.ball_grid_cells = ball_grid_cells(s, d_max);
  z.wall_grid_cells = wall_grid_cells(s, d_max);
  z.torque_samples = s.end_time_s * s.torque.sample_rate_hz;
  z.memory_bytes = z.balls * kBytesPerBall +
                   (z.ball_grid_cells + z.wall_grid_cells) * kBytesPerCell +
                   z.torque_samples * static_cast<double>(sizeof(analysis::TorqueSample));
  return z;
}

double available_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGESIZE);
  double bytes = pages > 0 && page_size > 0
                     ? static_cast<double>(pages) * static_cast<double>(page_size)
                     : std::numeric_limits<double>::infinity();
  bytes = std::min(bytes, cgroup_limit_bytes("/sys/fs/cgroup/memory.max"));                    // v2
  bytes = std::min(bytes, cgroup_limit_bytes("/sys/fs/cgroup/memory/memory.limit_in_bytes"));  // v1
  return bytes;
}

void check_run_size(const Scenario& s, double available_bytes) {
  const ChargeSpec& c = s.charge;
  const RunSize z = estimate_run_size(s);
  const double d_max = largest_diameter_m(c);
  const std::string count_value = sim::count_value(c);
  const std::string sizes =
      c.distribution == SizeDistribution::mono
          ? fmt::format("{} m", num(c.diameter_m))
          : fmt::format("{}–{} m", num(c.diameter_min_m), num(c.diameter_max_m));
  const std::string charge_text =
      c.distribution == SizeDistribution::list && c.mass_fractions.empty()
          ? fmt::format("the list holds {:.4g} balls", z.balls)
          : fmt::format("a filling of {} of the {} m × {} m mill with {} balls holds {:.4g} balls",
                        num(c.filling_fraction), num(s.drum.inner_diameter_m), num(s.drum.length_m),
                        sizes, z.balls);
  if (!(z.balls >= 0.5))
    throw InputError(count_key(c), count_value,
                     fmt::format("a charge of at least one ball, but {}", charge_text));
  if (z.balls > static_cast<double>(c.max_balls))
    throw InputError(
        count_key(c), count_value,
        fmt::format("a charge of at most charge.max_balls = {} balls, but {} (about {} of memory); "
                    "use larger balls, a lower filling or a smaller mill, or raise "
                    "charge.max_balls",
                    c.max_balls, charge_text, bytes_text(z.balls * kBytesPerBall)));
  if (z.ball_grid_cells > kMaxBallGridCells || z.wall_grid_cells > kMaxWallGridCells)
    throw InputError(
        size_key(c), num(d_max),
        fmt::format("balls of at least {} m in a {} m × {} m mill: the contact search grids, "
                    "with cells of one ball radius, would need {:.3g} and {:.3g} cells, beyond "
                    "their limits of {:.3g} and {:.3g}",
                    num(smallest_gridable_diameter_m(s)), num(s.drum.inner_diameter_m),
                    num(s.drum.length_m), z.ball_grid_cells, z.wall_grid_cells, kMaxBallGridCells,
                    kMaxWallGridCells));
  if (z.memory_bytes > kMaxMemoryFraction * available_bytes) {
    const double sample_bytes =
        z.torque_samples * static_cast<double>(sizeof(analysis::TorqueSample));
    const bool samples_dominate = sample_bytes > z.balls * kBytesPerBall;
    throw InputError(
        samples_dominate ? std::string("analysis.sample_rate_hz") : count_key(c),
        samples_dominate ? num(s.torque.sample_rate_hz) : count_value,
        fmt::format("a run that fits in memory, but {:.4g} balls ({} each) and {:.3g} torque "
                    "samples (run.end_time_s × analysis.sample_rate_hz) need about {}, more than "
                    "{:.0f} % of the {} this machine has",
                    z.balls, bytes_text(kBytesPerBall), z.torque_samples,
                    bytes_text(z.memory_bytes), 100.0 * kMaxMemoryFraction,
                    bytes_text(available_bytes)));
  }
  const double n = std::round(z.balls);
  if (c.placement == Placement::lattice && z.lattice_sites < n)
    throw InputError(count_key(c), count_value,
                     fmt::format("a charge that fits the initial lattice ({:.0f} sites for {:.0f} "
                                 "balls); lower the filling or charge.placement_gap, or place the "
                                 "balls in close-packed layers (charge.placement = \"layers\" or "
                                 "\"auto\")",
                                 z.lattice_sites, n));
  // No placement holds more than the densest packing of spheres in the free cylinder.
  const double r_free =
      s.mill_radius_m() - (s.drum.lifters.count > 0 ? s.drum.lifters.height_m : 0.0);
  const double free_m3 = kPi * r_free * r_free * s.drum.length_m;
  const double solid_m3 = charge_solid_volume_m3(s);
  if (solid_m3 > kDensestPacking * free_m3)
    throw InputError(
        count_key(c), count_value,
        fmt::format("a charge that can fit the mill, but its balls ({:.4g} m³) fill more than the "
                    "{:.4g} m³ that the densest packing of spheres (π/√18 = 0.7405) holds in the "
                    "{:.4g} m³ inside the lifters",
                    solid_m3, kDensestPacking * free_m3, free_m3));
}

double stable_dt_fraction(const dem::PairLaw& law) {
  return dem::stable_dt_fraction(law);
}

namespace {

// damping_for_restitution integrates a collision per bisection step (~0.2 s); build_scenario runs
// for every scenario, so its values are kept per (law, restitution).
double damping_alpha(dem::NormalLaw law, double restitution) {
  static std::mutex mutex;
  static std::map<std::pair<dem::NormalLaw, double>, double> known;
  const std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_pair(law, restitution);
  auto it = known.find(key);
  if (it == known.end())
    it = known.emplace(key, dem::damping_for_restitution(law, restitution)).first;
  return it->second;
}

// The scenario's law for one pair, with the damping taken from the cache above.
dem::PairLaw pair_law(const Scenario& s, const dem::Material& partner,
                      const dem::PairProperties& props) {
  // The stiffness of the linear law does not enter the ratios: any positive value will do.
  const double k = s.linear_stiffness_N_m.value_or(1.0);
  dem::PairProperties undamped = props;
  undamped.restitution = 1.0;  // α = 0 without integrating; set from the cache below
  dem::PairLaw law = dem::make_pair_law(s.normal_law, s.rolling_law, s.ball_material, partner,
                                        undamped, k, s.tangential_damping);
  law.props = props;
  law.damping_alpha = damping_alpha(s.normal_law, props.restitution);
  return law;
}

}  // namespace

double max_dt_fraction(const Scenario& s) {
  const double bb = dem::stable_dt_fraction(pair_law(s, s.ball_material, s.ball_ball));
  const double bw = dem::stable_dt_fraction(pair_law(s, s.liner_material, s.ball_liner));
  const double cap = config::scenario_schema().find("contact.dt_fraction")->max;
  return std::min(cap, kStabilitySafety * std::min(bb, bw));
}

void check_time_step_settings(const Scenario& s) {
  if (s.dt_s) {
    const std::string value = num(*s.dt_s);
    check_steps_and_sampling(s, *s.dt_s, {"contact.dt_s", value, "contact.dt_s", value, ""});
    return;
  }
  const double limit = max_dt_fraction(s);
  if (s.dt_fraction > limit)
    throw InputError(
        "contact.dt_fraction", num(s.dt_fraction),
        fmt::format("at most {:.3g} (at least {:.3g} steps per contact) for the {} law with "
                    "restitutions {} (ball-ball) and {} (ball-liner): {:.0f} % of the step beyond "
                    "which the damped contact springs are unstable under velocity Verlet "
                    "(docs/theory.md)",
                    limit, 1.0 / limit, dem::to_string(s.normal_law), num(s.ball_ball.restitution),
                    num(s.ball_liner.restitution), 100.0 * kStabilitySafety));
}

void check_time_step(const Scenario& s, double contact_time_s, double dt_s) {
  const bool explicit_dt = s.dt_s.has_value();
  const std::string key = explicit_dt ? "contact.dt_s" : "contact.dt_fraction";
  const std::string value = explicit_dt ? num(*s.dt_s) : num(s.dt_fraction);
  if (!(std::isfinite(contact_time_s) && contact_time_s > 0.0 && std::isfinite(dt_s) && dt_s > 0.0))
    throw InputError(key, value,
                     fmt::format("a finite time step > 0, but the contact time is {} s and the "
                                 "step {} s: check the densities, moduli, ball sizes and "
                                 "contact.reference_speed_m_s",
                                 num(contact_time_s), num(dt_s)));
  const double limit = max_dt_fraction(s);
  if (explicit_dt && dt_s > limit * contact_time_s)
    throw InputError(
        key, value,
        fmt::format("at most {} s = {:.3g} × the contact time {} s of the stiffest pair (at "
                    "least {:.3g} steps per contact), {:.0f} % of the step beyond which these "
                    "damped contacts are unstable (docs/theory.md); unset contact.dt_s to use "
                    "contact.dt_fraction",
                    num(limit * contact_time_s), limit, num(contact_time_s), 1.0 / limit,
                    100.0 * kStabilitySafety));
  if (explicit_dt) {
    check_steps_and_sampling(s, dt_s, {key, value, key, value, ""});
  } else {
    const std::string how = fmt::format(" (contact.dt_fraction {} × the contact time {} s)",
                                        num(s.dt_fraction), num(contact_time_s));
    check_steps_and_sampling(s, dt_s, {key, value, "run.end_time_s", num(s.end_time_s), how});
  }
}

}  // namespace millsim::sim
