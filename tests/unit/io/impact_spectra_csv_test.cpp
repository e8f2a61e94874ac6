// impact_energy.csv and spectra.csv: written, read back, and holding exactly what went in.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "millsim/analysis/impact_histogram.hpp"
#include "millsim/core/error.hpp"
#include "millsim/io/csv.hpp"
#include "millsim/io/impact_csv.hpp"
#include "millsim/io/spectra_csv.hpp"
#include "test_folder.hpp"

namespace {

using millsim::analysis::ImpactHistogram;
using millsim::io::read_csv;

class ImpactCsv : public millsim::io::testing::TestFolder {};
class SpectraCsv : public millsim::io::testing::TestFolder {};

TEST_F(ImpactCsv, RoundTripHoldsCountsEnergiesAndFractions) {
  ImpactHistogram h({"ball_ball", "ball_liner"}, {1e-4, 1.0, 2});  // 8 bins
  for (double e : {2e-4, 3e-4, 0.05, 5e-5, 2.0}) h.add(0, e);
  h.add(0, -1.0);  // rejected: not in the file
  // ball_liner stays empty: fractions 0, not nan.
  const auto path = file("impact_energy.csv");
  millsim::io::write_impact_csv(path, h);

  const auto t = read_csv(path);
  ASSERT_EQ(t.columns.size(), 3u + 3u * 2u);
  EXPECT_EQ(t.columns[0], "energy_low_J");
  EXPECT_EQ(t.columns[3], "ball_ball_count");
  EXPECT_EQ(t.columns[8], "ball_liner_fraction");
  ASSERT_EQ(t.rows.size(), h.bin_count() + 2);

  const std::size_t count = t.column("ball_ball_count");
  const std::size_t energy = t.column("ball_ball_energy_J");
  const std::size_t fraction = t.column("ball_ball_fraction");
  const double total = static_cast<double>(h.total(0));
  ASSERT_EQ(total, 5.0);

  // Below row: [0, min), mid = min.
  const auto& below = t.rows.front();
  EXPECT_EQ(below[0], 0.0);
  EXPECT_EQ(below[1], 1e-4);
  EXPECT_EQ(below[2], 1e-4);
  EXPECT_EQ(below[count], 1.0);
  EXPECT_EQ(below[energy], 5e-5);
  EXPECT_EQ(below[fraction], 0.2);
  // Above row: [max, 1e300), mid = max.
  const auto& above = t.rows.back();
  EXPECT_EQ(above[0], 1.0);
  EXPECT_EQ(above[1], millsim::io::kImpactAboveUpperEdge_J);
  EXPECT_EQ(above[2], 1.0);
  EXPECT_EQ(above[count], 1.0);
  EXPECT_EQ(above[energy], 2.0);

  double fractions = below[fraction] + above[fraction];
  for (std::size_t b = 0; b < h.bin_count(); ++b) {
    const auto& row = t.rows[b + 1];
    EXPECT_EQ(row[0], h.lower_edge_J(b));
    EXPECT_EQ(row[1], h.upper_edge_J(b));
    EXPECT_EQ(row[2], std::sqrt(h.lower_edge_J(b) * h.upper_edge_J(b)));
    EXPECT_EQ(row[count], static_cast<double>(h.count(0, b)));
    EXPECT_EQ(row[energy], h.energy_sum_J(0, b));
    EXPECT_EQ(row[fraction], static_cast<double>(h.count(0, b)) / total);
    EXPECT_EQ(row[t.column("ball_liner_count")], 0.0);
    EXPECT_EQ(row[t.column("ball_liner_fraction")], 0.0);
    fractions += row[fraction];
  }
  EXPECT_NEAR(fractions, 1.0, 1e-15);
  // 2e-4 and 3e-4 share the first bin, [1e-4, 10^-3.5); 0.05 is in [10^-1.5, 0.1).
  EXPECT_EQ(t.rows[1][count], 2.0);
  EXPECT_EQ(t.rows[1][energy], 2e-4 + 3e-4);
  EXPECT_EQ(t.rows[6][count], 1.0);
  EXPECT_EQ(listing(), std::vector<std::string>{"impact_energy.csv"});
}

TEST_F(SpectraCsv, RoundTrip) {
  const std::vector<double> f_Hz = {0.0, 0.5, 1.0, 1.5};
  const std::vector<std::string> names = {"shell_accel_m_s2", "lifter_stress_Pa"};
  const std::vector<std::vector<double>> a = {{0.0, 1e-3, 0.25, 3.0}, {0.0, 1.5e6, 2.0e5, 7.0}};
  const auto path = file("spectra.csv");
  millsim::io::write_spectra_csv(path, f_Hz, names, a);

  const auto t = read_csv(path);
  EXPECT_EQ(t.columns,
            (std::vector<std::string>{"frequency_Hz", "shell_accel_m_s2", "lifter_stress_Pa"}));
  ASSERT_EQ(t.rows.size(), f_Hz.size());
  for (std::size_t r = 0; r < f_Hz.size(); ++r) {
    EXPECT_EQ(t.rows[r], (std::vector<double>{f_Hz[r], a[0][r], a[1][r]}));
  }
}

TEST_F(SpectraCsv, MismatchedInputThrowsAndWritesNothing) {
  const std::vector<double> f_Hz = {0.0, 1.0};
  const auto path = file("spectra.csv");
  using millsim::io::write_spectra_csv;
  EXPECT_THROW(write_spectra_csv(path, f_Hz, {"a", "b"}, {{1.0, 2.0}}), millsim::Error);
  EXPECT_THROW(write_spectra_csv(path, f_Hz, {"a"}, {{1.0}}), millsim::Error);
  EXPECT_THROW(write_spectra_csv(path, f_Hz, {"a", "a"}, {{1.0, 2.0}, {3.0, 4.0}}), millsim::Error);
  EXPECT_THROW(write_spectra_csv(path, f_Hz, {"frequency_Hz"}, {{1.0, 2.0}}), millsim::Error);
  EXPECT_TRUE(listing().empty());
}

}  // namespace
