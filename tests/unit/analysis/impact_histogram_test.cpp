// ImpactHistogram: geometric bin edges, half-open bins, the below/above/rejected tallies, energy
// sums, state round trip and settings errors, against values worked out by hand.
#include "millsim/analysis/impact_histogram.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "millsim/core/error.hpp"

namespace {

using millsim::analysis::ImpactHistogram;
using millsim::analysis::ImpactHistogramSettings;

constexpr double kTight = 1e-12;  // relative: edges are one pow() from exact

const std::vector<std::string> kKinds = {"ball_ball", "ball_liner"};

TEST(ImpactHistogram, DefaultEdgesAreGeometricFromMinToMax) {
  const ImpactHistogram h(kKinds);
  ASSERT_EQ(h.bin_count(), 45u);  // 9 decades × 5, no sliver bin from log10 round-off
  EXPECT_EQ(h.lower_edge_J(0), 1e-8);
  EXPECT_EQ(h.upper_edge_J(h.bin_count() - 1), 10.0);
  const double ratio = std::pow(10.0, 1.0 / 5.0);
  for (std::size_t b = 0; b < h.bin_count(); ++b) {
    EXPECT_NEAR(h.upper_edge_J(b) / h.lower_edge_J(b), ratio, kTight * ratio) << "bin " << b;
    if (b > 0) {
      EXPECT_EQ(h.lower_edge_J(b), h.upper_edge_J(b - 1));
    }
  }
  EXPECT_NEAR(h.lower_edge_J(5), 1e-7, kTight * 1e-7);  // one decade up
}

TEST(ImpactHistogram, PartialLastBinIsClippedToMax) {
  // 1e-3 to 0.5 J is log10(500) = 2.699 decades: at 2 per decade ⌈5.40⌉ = 6 bins, the last one
  // [10^-0.5, 0.5) narrower than the rest.
  const ImpactHistogram h({"ball_ball"}, {1e-3, 0.5, 2});
  ASSERT_EQ(h.bin_count(), 6u);
  EXPECT_NEAR(h.lower_edge_J(5), std::pow(10.0, -0.5), kTight);
  EXPECT_EQ(h.upper_edge_J(5), 0.5);
}

TEST(ImpactHistogram, EnergiesOnEdgesGoToTheUpperBin) {
  ImpactHistogram h(kKinds);
  for (std::size_t b = 0; b < h.bin_count(); ++b) h.add(0, h.lower_edge_J(b));
  for (std::size_t b = 0; b < h.bin_count(); ++b) {
    EXPECT_EQ(h.count(0, b), 1u) << "bin " << b;
    EXPECT_EQ(h.energy_sum_J(0, b), h.lower_edge_J(b));
  }
  // Just below an edge: the bin under it.
  h.add(1, std::nextafter(h.lower_edge_J(10), 0.0));
  EXPECT_EQ(h.count(1, 9), 1u);
  EXPECT_EQ(h.count(1, 10), 0u);
  // Max itself is outside [min, max): above.
  h.add(1, 10.0);
  EXPECT_EQ(h.above(1), 1u);
  EXPECT_EQ(h.count(1, h.bin_count() - 1), 0u);
}

TEST(ImpactHistogram, BelowAboveAndRejectedAreCountedApart) {
  ImpactHistogram h(kKinds);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double e : {0.0, 1e-9, 5e-9}) h.add(1, e);  // below (a zero-energy touch included)
  for (double e : {10.0, 25.0}) h.add(1, e);       // above
  for (double e : {-1e-3, nan, inf, -inf}) h.add(1, e);
  h.add(1, 0.2);
  EXPECT_EQ(h.below(1), 3u);
  EXPECT_EQ(h.above(1), 2u);
  EXPECT_EQ(h.rejected(1), 4u);
  EXPECT_EQ(h.total(1), 6u);  // rejected ones are not collisions with an energy
  EXPECT_NEAR(h.below_energy_J(1), 6e-9, kTight * 6e-9);
  EXPECT_EQ(h.above_energy_J(1), 35.0);
  // The other kind is untouched.
  EXPECT_EQ(h.total(0), 0u);
  EXPECT_EQ(h.rejected(0), 0u);
}

TEST(ImpactHistogram, EnergySumsAndCountsPerBin) {
  ImpactHistogram h(kKinds);
  // 0.2 J and 0.24 J share bin 36, [10^-0.8, 10^-0.6) = [0.158, 0.251); 1.5 J is in bin 40,
  // [1, 10^0.2) = [1, 1.585).
  h.add(0, 0.2);
  h.add(0, 0.24);
  h.add(0, 1.5);
  h.add(1, 0.24);
  EXPECT_EQ(h.count(0, 36), 2u);
  EXPECT_NEAR(h.energy_sum_J(0, 36), 0.44, kTight);
  EXPECT_EQ(h.count(0, 40), 1u);
  EXPECT_EQ(h.energy_sum_J(0, 40), 1.5);
  EXPECT_EQ(h.count(1, 36), 1u);
  EXPECT_EQ(h.total(0), 3u);
  EXPECT_EQ(h.total(1), 1u);
  EXPECT_EQ(h.kind_index("ball_liner"), 1u);
  EXPECT_THROW((void)h.kind_index("ball_lifter"), millsim::Error);
  EXPECT_THROW(h.add(2, 0.1), millsim::Error);
  EXPECT_THROW((void)h.count(0, h.bin_count()), millsim::Error);
  EXPECT_THROW((void)h.lower_edge_J(h.bin_count()), millsim::Error);
}

TEST(ImpactHistogram, StateRoundTrip) {
  ImpactHistogram h(kKinds);
  for (int i = 0; i < 100; ++i) h.add(static_cast<std::size_t>(i % 2), 1e-9 * std::pow(1.5, i));
  h.add(0, -1.0);

  ImpactHistogram restored(kKinds);
  restored.restore(h.state());
  for (std::size_t k = 0; k < kKinds.size(); ++k) {
    EXPECT_EQ(restored.total(k), h.total(k));
    EXPECT_EQ(restored.below(k), h.below(k));
    EXPECT_EQ(restored.above(k), h.above(k));
    EXPECT_EQ(restored.rejected(k), h.rejected(k));
    EXPECT_EQ(restored.below_energy_J(k), h.below_energy_J(k));
    EXPECT_EQ(restored.above_energy_J(k), h.above_energy_J(k));
    for (std::size_t b = 0; b < h.bin_count(); ++b) {
      EXPECT_EQ(restored.count(k, b), h.count(k, b));
      EXPECT_EQ(restored.energy_sum_J(k, b), h.energy_sum_J(k, b));
    }
  }
  // Continuing after the restore is the same as never stopping.
  h.add(1, 0.05);
  restored.add(1, 0.05);
  EXPECT_EQ(restored.state().counts, h.state().counts);

  ImpactHistogram other_layout(kKinds, {1e-6, 10.0, 5});
  EXPECT_THROW(other_layout.restore(h.state()), millsim::Error);
  ImpactHistogram::State short_state = h.state();
  short_state.rejected.pop_back();
  EXPECT_THROW(restored.restore(short_state), millsim::Error);
}

TEST(ImpactHistogram, BadSettingsThrow) {
  const auto make = [](ImpactHistogramSettings s) { ImpactHistogram h({"ball_ball"}, s); };
  EXPECT_THROW(make({0.0, 10.0, 5}), millsim::Error);
  EXPECT_THROW(make({-1e-8, 10.0, 5}), millsim::Error);
  EXPECT_THROW(make({1.0, 1.0, 5}), millsim::Error);
  EXPECT_THROW(make({1.0, 0.5, 5}), millsim::Error);
  EXPECT_THROW(make({1e-8, std::numeric_limits<double>::infinity(), 5}), millsim::Error);
  EXPECT_THROW(make({std::numeric_limits<double>::quiet_NaN(), 10.0, 5}), millsim::Error);
  EXPECT_THROW(make({1e-8, 10.0, 0}), millsim::Error);
  EXPECT_THROW(make({1e-300, 1e300, 1000}), millsim::Error);  // 600 000 bins
  EXPECT_THROW(ImpactHistogram({}), millsim::Error);
  EXPECT_THROW(ImpactHistogram({"ball_ball", ""}), millsim::Error);
  EXPECT_THROW(ImpactHistogram({"ball_ball", "ball_ball"}), millsim::Error);
  EXPECT_NO_THROW(make({1.0, 1.5, 1}));  // less than one decade: one clipped bin
}

}  // namespace
