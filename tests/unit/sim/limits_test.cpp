// Absurd but well-typed scenarios are refused before anything is allocated, with an InputError that
// names the key, the value and what is expected (src/millsim/sim/limits.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "millsim/config/config.hpp"
#include "millsim/config/schema.hpp"
#include "millsim/core/error.hpp"
#include "millsim/sim/limits.hpp"
#include "millsim/sim/scenario.hpp"
#include "millsim/sim/simulation.hpp"

using millsim::InputError;
using millsim::sim::Scenario;

namespace {

constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

Scenario scenario(const std::vector<std::string>& sets) {
  return millsim::sim::build_scenario(millsim::config::parse_config("", "case.toml", sets));
}

// Runs f, expects an InputError naming `key` whose message holds every fragment.
template <class F>
void expect_refusal(const F& f, const std::string& key, const std::vector<std::string>& fragments) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one naming " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    const std::string msg = e.what();
    for (const auto& frag : fragments)
      EXPECT_NE(msg.find(frag), std::string::npos) << msg << "\n  lacks: " << frag;
  }
}

void expect_scenario_refused(const std::vector<std::string>& sets, const std::string& key,
                             const std::vector<std::string>& fragments) {
  expect_refusal([&] { scenario(sets); }, key, fragments);
}

// The checks that need the contact time: Simulation computes it; until its constructor calls
// check_time_step itself, call it here with what it computed (either way the scenario is refused).
void expect_simulation_refused(const std::vector<std::string>& sets, const std::string& key,
                               const std::vector<std::string>& fragments) {
  expect_refusal(
      [&] {
        const millsim::sim::Simulation sim(scenario(sets));
        millsim::sim::check_time_step(sim.scenario(), sim.info().contact_time_s, sim.info().dt_s);
      },
      key, fragments);
}

}  // namespace

TEST(Limits, DefaultScenarioIsAccepted) {
  const Scenario s = scenario({});
  EXPECT_NO_THROW(millsim::sim::check_run_size(s, 1.0 * kGiB));
  const auto size = millsim::sim::estimate_run_size(s);
  EXPECT_NEAR(size.balls, 1367.0, 0.5);
  EXPECT_GT(size.lattice_sites, size.balls);
  // 5 s at 100 Hz.
  EXPECT_DOUBLE_EQ(size.torque_samples, 500.0);
}

TEST(Limits, BallCountBeyondMaxBallsNamesCountAndMemory) {
  expect_scenario_refused({"charge.diameter_m=0.0001"}, "charge.filling_fraction",
                          {"charge.max_balls = 2000000", "1.094e+10 balls", "TiB"});
  // Balls of a nanometre: 10^25 balls, beyond any integer, still counted and refused.
  expect_scenario_refused({"charge.diameter_m=1e-9"}, "charge.filling_fraction",
                          {"charge.max_balls", "e+25 balls"});
  expect_scenario_refused({"mill.inner_diameter_m=20", "mill.length_m=50"},
                          "charge.filling_fraction", {"6.75e+08 balls"});
  expect_scenario_refused({"charge.size_distribution=\"list\"", "charge.sizes_m=[0.001, 0.002]",
                           "charge.counts=[2000000, 10]"},
                          "charge.counts", {"[2000000, 10]", "2e+06 balls"});
}

TEST(Limits, MemoryBeyondTheMachineIsRefused) {
  // 2·10⁵ balls need about 1.5 GiB: refused on a machine of 1 GiB, accepted on one of 4 GiB.
  const Scenario s = scenario({"charge.diameter_m=0.0037"});
  const auto size = millsim::sim::estimate_run_size(s);
  ASSERT_GT(size.balls, 1.5e5);
  expect_refusal([&] { millsim::sim::check_run_size(s, 1.0 * kGiB); }, "charge.filling_fraction",
                 {"balls", "8 KiB each", "GiB", "90 %"});
  EXPECT_NO_THROW(millsim::sim::check_run_size(s, 4.0 * kGiB));
  // Torque samples kept in memory: 10^5 s at 10^5 Hz.
  expect_scenario_refused({"run.end_time_s=1e5", "analysis.sample_rate_hz=1e5"},
                          "analysis.sample_rate_hz", {"1e+10 torque samples"});
  EXPECT_GT(millsim::sim::available_memory_bytes(), 0.0);
}

TEST(Limits, BallsTooSmallForTheContactGridsAreRefused) {
  // Few balls (low filling) but of 2 mm in the SALA mill: 4·10⁷ wall-grid cells of one radius.
  expect_scenario_refused({"charge.diameter_m=0.002", "charge.filling_fraction=0.001"},
                          "charge.diameter_m", {"0.002", "balls of at least 0.002", "cells"});
  expect_scenario_refused(
      {"mill.inner_diameter_m=20", "mill.length_m=50", "charge.filling_fraction=0.0001"},
      "charge.diameter_m", {"at least 0.2", "20 m × 50 m"});
  // Just above the smallest diameter the grids allow, the simulation is built.
  EXPECT_NO_THROW(scenario({"charge.diameter_m=0.0026", "charge.filling_fraction=0.001"}));
}

TEST(Limits, ChargeThatDoesNotFitTheLatticeIsRefusedBeforePlacement) {
  // The lattice, asked for, is checked before anything is built ...
  expect_scenario_refused(
      {"charge.filling_fraction=0.6", "charge.bed_porosity=0.2", "charge.placement=lattice"},
      "charge.filling_fraction", {"fits the initial lattice", "3645 balls"});
  // ... and so is a charge beyond the densest packing of spheres, whatever the placement.
  expect_scenario_refused({"charge.filling_fraction=0.6", "charge.bed_porosity=0.2",
                           "mill.lifters.height_m=0.03", "mill.lifters.width_m=0.03"},
                          "charge.filling_fraction", {"densest packing", "0.7405"});
}

TEST(Limits, StableFractionIsBelowTheUndampedLimit) {
  // Undamped linear spring: Δt < 2/ω = (2/π) t_c; the tangential spring (k_t = 2(1−ν)/(2−ν) k_n
  // on (2/7) m*) is stiffer, and damping lowers both.
  millsim::dem::Material steel;
  const auto law = millsim::dem::make_pair_law(
      millsim::dem::NormalLaw::linear, millsim::dem::RollingLaw::none, steel, steel,
      millsim::dem::PairProperties{1.0, 0.3, 0.0, 0.0}, 1e7, /*tangential_damping=*/false);
  const double pi = std::acos(-1.0);
  const double nu = steel.poisson_ratio;
  const double tangential = 2.0 / (pi * std::sqrt(3.5 * 2.0 * (1 - nu) / (2 - nu)));
  EXPECT_NEAR(millsim::sim::stable_dt_fraction(law), tangential, 1e-12);
  EXPECT_LT(tangential, 2.0 / pi);
  // Lower restitution, lower limit; never above the schema's cap of 5 steps per contact.
  const double cap = millsim::config::scenario_schema().find("contact.dt_fraction")->max;
  EXPECT_DOUBLE_EQ(cap, 0.2);
  double previous = cap;
  for (const char* e : {"0.9", "0.5", "0.1", "0.02"}) {
    const double f = millsim::sim::max_dt_fraction(scenario(
        {std::string("contact.ball_ball.restitution=") + e,
         std::string("contact.ball_liner.restitution=") + e, "contact.dt_fraction=0.001"}));
    EXPECT_LE(f, previous) << e;
    previous = f;
  }
  EXPECT_LT(previous, 0.05);
}

TEST(Limits, DtFractionBeyondTheStabilityLimitIsRefused) {
  // The default restitution 0.5 allows 0.153; 0.2 is within the schema range but unstable.
  expect_scenario_refused({"contact.dt_fraction=0.2"}, "contact.dt_fraction",
                          {"0.2", "at most 0.153", "unstable"});
  // Strongly damped contacts: even the default 20 steps per contact are too few.
  expect_scenario_refused({"contact.ball_ball.restitution=0.02"}, "contact.dt_fraction",
                          {"0.05", "restitutions 0.02"});
  EXPECT_NO_THROW(scenario({"contact.dt_fraction=0.15"}));
}

TEST(Limits, ExplicitStepGivingTooManyStepsOrLongerThanASampleIsRefused) {
  expect_scenario_refused({"contact.dt_s=1e-300"}, "contact.dt_s",
                          {"1e-300", "run.max_steps = 10000000000", "5e+300 steps"});
  expect_scenario_refused({"contact.dt_s=1e-6", "run.max_steps=1000"}, "contact.dt_s",
                          {"run.max_steps = 1000", "5e+06 steps"});
  expect_scenario_refused({"contact.dt_s=0.5"}, "contact.dt_s", {"sampling interval", "0.01 s"});
}

TEST(Limits, ExplicitStepBeyondTheStabilityLimitIsRefused) {
  // Default case: t_c = 48 µs, limit 0.153 t_c = 7.4 µs.
  expect_simulation_refused({"contact.dt_s=3e-5"}, "contact.dt_s",
                            {"3e-05", "contact time 4.8", "at most 7.3", "steps per contact"});
  const millsim::sim::Simulation ok(scenario({"contact.dt_s=7e-6"}));
  EXPECT_NO_THROW(
      millsim::sim::check_time_step(ok.scenario(), ok.info().contact_time_s, ok.info().dt_s));
}

TEST(Limits, AutomaticStepGivingTooManyStepsIsRefused) {
  // 10^6 s at 2.4 µs: 4·10¹¹ steps.
  expect_simulation_refused({"run.end_time_s=1e6"}, "run.end_time_s",
                            {"1e+06", "4.16e+11 steps", "contact.dt_fraction 0.05"});
}

TEST(Limits, ContactTooSoftForTheSamplingIntervalIsRefused) {
  // A linear spring of 10⁻³ N/m: a contact time of hours, a step of minutes.
  expect_simulation_refused({"contact.normal_law=\"linear\"", "contact.linear_stiffness_N_m=1e-3"},
                            "contact.dt_fraction", {"sampling interval", "0.01 s"});
}

TEST(Limits, NonFiniteContactTimeIsRefused) {
  const Scenario s = scenario({});
  expect_refusal([&] { millsim::sim::check_time_step(s, 0.0, 0.0); }, "contact.dt_fraction",
                 {"finite time step"});
  expect_refusal(
      [&] { millsim::sim::check_time_step(s, std::numeric_limits<double>::infinity(), 1.0); },
      "contact.dt_fraction", {"finite time step"});
}

// The hold level of the pulp's density is at most the level at which the run stops: a particle
// held above the stop level would stop the run at once (docs/theory.md §14).
TEST(Limits, PulpDensityHoldAboveTheStopLevelIsRefused) {
  expect_scenario_refused({"pulp.enabled=true", "pulp.density_hold_variation=0.2"},
                          "pulp.density_hold_variation",
                          {"0.2", "at most pulp.max_density_variation (0.1)"});
  const Scenario s = scenario(
      {"pulp.enabled=true", "pulp.max_density_variation=0.25", "pulp.density_hold_variation=0.2"});
  EXPECT_DOUBLE_EQ(s.pulp.settings.max_density_variation, 0.25);
  EXPECT_DOUBLE_EQ(s.pulp.settings.density_hold_variation, 0.2);
}
