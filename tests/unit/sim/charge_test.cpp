// The charge: ball counts from the filling fraction, size distributions, placement without overlap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "millsim/config/config.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/sim/charge.hpp"
#include "millsim/sim/scenario.hpp"

using millsim::kPi;

namespace {

millsim::sim::Scenario scenario(const std::vector<std::string>& sets) {
  return millsim::sim::build_scenario(millsim::config::parse_config("", "case.toml", sets));
}

// No two balls overlap and every ball lies inside the free radius and between the end walls.
void expect_valid_placement(const millsim::sim::Scenario& s, const millsim::dem::Balls& b) {
  const double r_free = s.mill_radius_m() - s.drum.lifters.height_m;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const auto& p = b.position_m[i];
    EXPECT_LE(std::hypot(p.x(), p.y()) + b.radius_m[i], r_free);
    EXPECT_GE(p.z() - b.radius_m[i], 0.0);
    EXPECT_LE(p.z() + b.radius_m[i], s.drum.length_m);
    for (std::size_t j = i + 1; j < b.size(); ++j)
      ASSERT_GE((p - b.position_m[j]).norm(), b.radius_m[i] + b.radius_m[j]) << i << " " << j;
  }
}

}  // namespace

TEST(Charge, DefaultSalaChargeIs1367Balls) {
  // N = J (1 − φ) π R² L / (π d³ / 6) = 0.3 · 0.6 · π · 0.15² · 0.45 / (π · 0.02³ / 6) = 1366.9.
  const auto s = scenario({});
  EXPECT_EQ(millsim::sim::ball_count_for_filling(s), 1367);
  const auto d = millsim::sim::ball_diameters(s);
  const auto balls = millsim::sim::place_charge(s, d);
  ASSERT_EQ(balls.size(), 1367u);
  // Mass: 1367 steel balls of 20 mm, 7800 kg/m³.
  double mass = 0;
  for (double m : balls.mass_kg) mass += m;
  EXPECT_NEAR(mass, 1367 * 7800.0 * kPi / 6.0 * 0.02 * 0.02 * 0.02, 1e-9);
  expect_valid_placement(s, balls);
}

TEST(Charge, ListDistributionGivesExactCounts) {
  const auto s = scenario(
      {"charge.size_distribution=list", "charge.sizes_m=[0.03, 0.015]", "charge.counts=[40, 120]"});
  const auto d = millsim::sim::ball_diameters(s);
  ASSERT_EQ(d.size(), 160u);
  EXPECT_EQ(std::count(d.begin(), d.end(), 0.03), 40);
  EXPECT_EQ(std::count(d.begin(), d.end(), 0.015), 120);
  expect_valid_placement(s, millsim::sim::place_charge(s, d));
}

TEST(Charge, UniformDistributionFillsTheBedVolume) {
  const auto s = scenario({"charge.size_distribution=uniform", "charge.diameter_min_m=0.015",
                           "charge.diameter_max_m=0.025", "charge.filling_fraction=0.2"});
  const auto d = millsim::sim::ball_diameters(s);
  // N from E[d³] = (b⁴ − a⁴) / (4 (b − a)) of the uniform distribution.
  const double a = 0.015, b = 0.025;
  const double mean_d3 = (std::pow(b, 4) - std::pow(a, 4)) / (4 * (b - a));
  const double n = 0.2 * 0.6 * kPi * 0.15 * 0.15 * 0.45 / (kPi / 6.0 * mean_d3);
  EXPECT_EQ(static_cast<double>(d.size()), std::round(n));
  double sum = 0;
  for (double x : d) {
    EXPECT_GE(x, a);
    EXPECT_LE(x, b);
    sum += x;
  }
  // The sample mean of N uniform draws lies within 4 standard errors of (a + b)/2.
  const double se = (b - a) / std::sqrt(12.0 * static_cast<double>(d.size()));
  EXPECT_NEAR(sum / static_cast<double>(d.size()), 0.5 * (a + b), 4 * se);
  expect_valid_placement(s, millsim::sim::place_charge(s, d));
}

TEST(Charge, TooManyBallsIsRefusedBeforeAllocating) {
  // build_scenario refuses it (src/millsim/sim/limits.cpp) ...
  EXPECT_THROW(
      scenario({"mill.inner_diameter_m=20", "mill.length_m=50", "charge.diameter_m=0.001"}),
      millsim::InputError);
  // ... and so does ball_diameters for a Scenario made by hand, even for a count beyond long long.
  auto s = scenario({});
  s.drum.inner_diameter_m = 20.0;
  s.drum.length_m = 50.0;
  for (const double d : {0.001, 1e-9}) {
    s.charge.diameter_m = d;
    try {
      millsim::sim::ball_diameters(s);
      ADD_FAILURE() << "no error for d = " << d;
    } catch (const millsim::InputError& e) {
      EXPECT_EQ(e.key(), "charge.filling_fraction");
      EXPECT_NE(std::string(e.what()).find("charge.max_balls"), std::string::npos) << e.what();
    }
  }
}

TEST(Charge, LatticeOfAHugeMillIsNotBuiltBeyondTheBallsPlaced) {
  // A 20 m × 50 m mill with 20 mm balls holds ~2·10⁹ lattice sites; 100 balls need 100 of them.
  auto s = scenario({});
  s.drum.inner_diameter_m = 20.0;
  s.drum.length_m = 50.0;
  EXPECT_GT(millsim::sim::lattice_site_count(s, s.charge.diameter_m), 1e9);
  const std::vector<double> d(100, s.charge.diameter_m);
  const auto balls = millsim::sim::place_charge(s, d);
  ASSERT_EQ(balls.size(), 100u);
  // Lowest sites first: every ball sits in the bottom row of the lattice.
  for (const auto& p : balls.position_m) EXPECT_LT(p.y(), -9.9);
}

TEST(Charge, LatticeSiteCountMatchesThePlacement) {
  // The count place_charge checks against is the number of sites it would fill.
  const auto s = scenario({"charge.filling_fraction=0.05", "charge.placement=lattice"});
  const double sites = millsim::sim::lattice_site_count(s, s.charge.diameter_m);
  const std::vector<double> all(static_cast<std::size_t>(sites), s.charge.diameter_m);
  EXPECT_EQ(millsim::sim::place_charge(s, all).size(), all.size());
  std::vector<double> one_more = all;
  one_more.push_back(s.charge.diameter_m);
  EXPECT_THROW(millsim::sim::place_charge(s, one_more), millsim::InputError);
}

namespace {

// Mass fraction of the balls smaller than x.
double mass_below(const std::vector<double>& d, double x) {
  double below = 0.0, total = 0.0;
  for (double v : d) {
    total += v * v * v;
    if (v < x) below += v * v * v;
  }
  return below / total;
}

// Largest single ball's share of the charge's mass: the resolution of a mass fraction of N balls.
double largest_share(const std::vector<double>& d) {
  double total = 0.0, largest = 0.0;
  for (double v : d) {
    total += v * v * v;
    largest = std::max(largest, v * v * v);
  }
  return largest / total;
}

void expect_input_error(const std::vector<std::string>& sets, const std::string& key,
                        const std::string& fragment) {
  try {
    const auto s = scenario(sets);
    millsim::sim::place_charge(s, millsim::sim::ball_diameters(s));
    ADD_FAILURE() << "no error";
  } catch (const millsim::InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Charge, GradedChargeOfFiveSizesIsPlacedByDefault) {
  // Five sizes from 15 to 40 mm, equal shares by mass, J = 0.2 in a 0.3 m × 0.3 m mill: the
  // lattice spaced by 40 mm cannot hold the 483 balls, close-packed layers do.
  const auto s =
      scenario({"mill.length_m=0.3", "charge.filling_fraction=0.2", "charge.size_distribution=list",
                "charge.sizes_m=[0.04, 0.035, 0.03, 0.02, 0.015]",
                "charge.mass_fractions=[0.2, 0.2, 0.2, 0.2, 0.2]"});
  const auto d = millsim::sim::ball_diameters(s);
  // Each size: N_i = round(w_i J (1 − φ) π R² L / (π d_i³ / 6)); for 15 mm: 301.7 → 302.
  const double n15 = 0.2 * 0.2 * 0.6 * kPi * 0.15 * 0.15 * 0.3 / (kPi / 6.0 * std::pow(0.015, 3));
  EXPECT_EQ(std::count(d.begin(), d.end(), 0.015), std::llround(n15));
  EXPECT_LT(millsim::sim::lattice_site_count(s, 0.04), static_cast<double>(d.size()));
  EXPECT_EQ(millsim::sim::placement_for(s, d), millsim::sim::Placement::layers);
  expect_valid_placement(s, millsim::sim::place_charge(s, d));
  // The same by counts (the graded charge as a user lists it).
  const auto by_count = scenario({"mill.length_m=0.3", "charge.size_distribution=list",
                                  "charge.sizes_m=[0.037, 0.032, 0.025, 0.019, 0.015]",
                                  "charge.counts=[25, 35, 55, 75, 95]"});
  expect_valid_placement(
      by_count, millsim::sim::place_charge(by_count, millsim::sim::ball_diameters(by_count)));
}

TEST(Charge, SixtyPercentFillingOfTheSalaMillIsPlaced) {
  // J = 0.6 of 20 mm balls at φ = 0.4: 2734 balls, 36 % of the drum's volume as steel; the free
  // cylinder inside the lifters holds at most 0.74 × 85 % of it.
  const auto s = scenario({"charge.filling_fraction=0.6"});
  const auto d = millsim::sim::ball_diameters(s);
  EXPECT_EQ(d.size(), 2734u);
  expect_valid_placement(s, millsim::sim::place_charge(s, d));
}

TEST(Charge, WhatCannotFitIsRefusedWithTheReason) {
  // 48 % of the drum as steel inside 30 mm lifters: 0.7405 × (0.12/0.15)² = 47 % at most.
  expect_input_error({"charge.filling_fraction=0.6", "charge.bed_porosity=0.2",
                      "mill.lifters.height_m=0.03", "mill.lifters.width_m=0.03"},
                     "charge.filling_fraction", "densest packing");
  // Within the densest packing but not with gaps of 30 %: the layers say how many they held.
  expect_input_error(
      {"charge.filling_fraction=0.6", "charge.bed_porosity=0.2", "charge.placement_gap=0.3"},
      "charge.filling_fraction", "close-packed layers");
  // The lattice alone, asked for, refuses what it cannot hold and points to the layers.
  expect_input_error({"charge.filling_fraction=0.6", "charge.placement=lattice"},
                     "charge.filling_fraction", "charge.placement");
}

TEST(Charge, GaudinSchuhmannChargeFollowsItsMassDistribution) {
  // Mass passing d: F(d) = (d^m − a^m) / (b^m − a^m) on [a, b] = [15, 40] mm, m = 3.84 (Bond's
  // equilibrium charge). Quantile sizes follow it to about one ball's share of the mass.
  const auto s = scenario({"mill.inner_diameter_m=1.0", "mill.length_m=0.5",
                           "charge.size_distribution=gaudin_schuhmann",
                           "charge.diameter_min_m=0.015", "charge.diameter_max_m=0.04"});
  const auto d = millsim::sim::ball_diameters(s);
  const double a = 0.015, b = 0.04, m = 3.84;
  const double tol = 2.0 * largest_share(d);
  for (double x : {0.02, 0.025, 0.03, 0.035})
    EXPECT_NEAR(mass_below(d, x),
                (std::pow(x, m) - std::pow(a, m)) / (std::pow(b, m) - std::pow(a, m)), tol)
        << x;
  // The count: the balls' volume is J (1 − φ) V to within one ball.
  double v = 0.0;
  for (double x : d) v += kPi / 6.0 * x * x * x;
  EXPECT_NEAR(v, 0.3 * 0.6 * kPi * 0.25 * 0.5, kPi / 6.0 * b * b * b);
  expect_valid_placement(s, millsim::sim::place_charge(s, d));
}

TEST(Charge, RosinRammlerChargeFollowsItsMassDistribution) {
  // Mass passing d: 1 − exp(−(d/d63)^n), truncated to [a, b]; d63 = 30 mm, n = 3.
  const auto s = scenario({"mill.inner_diameter_m=1.0", "mill.length_m=0.5",
                           "charge.size_distribution=rosin_rammler", "charge.diameter_min_m=0.015",
                           "charge.diameter_max_m=0.05", "charge.rosin_rammler_size_m=0.03",
                           "charge.size_exponent=3"});
  const auto d = millsim::sim::ball_diameters(s);
  const auto F = [](double x) { return 1.0 - std::exp(-std::pow(x / 0.03, 3.0)); };
  const double tol = 2.0 * largest_share(d);
  for (double x : {0.02, 0.03, 0.04})
    EXPECT_NEAR(mass_below(d, x), (F(x) - F(0.015)) / (F(0.05) - F(0.015)), tol) << x;
  expect_input_error({"charge.size_distribution=rosin_rammler", "charge.diameter_min_m=0.015",
                      "charge.diameter_max_m=0.05"},
                     "charge.rosin_rammler_size_m", "needs it");
  expect_input_error({"charge.size_distribution=list", "charge.sizes_m=[0.02, 0.03]",
                      "charge.mass_fractions=[0.5, 0.4]"},
                     "charge.mass_fractions", "summing to 1");
}
