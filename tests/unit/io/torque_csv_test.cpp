// torque.csv and torque_full.csv: one row format for both, the mill angle in [0, 360) degrees for
// either sense of rotation.
#include "millsim/io/torque_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "millsim/core/constants.hpp"
#include "millsim/io/csv.hpp"
#include "test_folder.hpp"

namespace {

using millsim::kRadPerDeg;
using millsim::io::torque_csv_row;

TEST(TorqueCsv, AnglesWrapIntoOneTurnForEitherSense) {
  EXPECT_DOUBLE_EQ(torque_csv_row(0.0, 30.0 * kRadPerDeg, 1.0)[1], 30.0);
  EXPECT_DOUBLE_EQ(torque_csv_row(0.0, -30.0 * kRadPerDeg, 1.0)[1], 330.0);
  EXPECT_NEAR(torque_csv_row(0.0, 725.0 * kRadPerDeg, 1.0)[1], 5.0, 1e-9);
  EXPECT_NEAR(torque_csv_row(0.0, -725.0 * kRadPerDeg, 1.0)[1], 355.0, 1e-9);
  EXPECT_EQ(torque_csv_row(0.0, -2.0 * millsim::kPi, 1.0)[1], 0.0);
  // Just below zero: 360 − ε rounds to 360, which is the next turn's 0.
  EXPECT_EQ(torque_csv_row(0.0, -1e-300, 1.0)[1], 0.0);
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double deg = torque_csv_row(0.0, a, 0.0)[1];
    EXPECT_GE(deg, 0.0) << a;
    EXPECT_LT(deg, 360.0) << a;
  }
}

TEST(TorqueCsv, TimeAndTorquePassUnchanged) {
  const auto row = torque_csv_row(1.25, 0.5, -3.5);
  EXPECT_EQ(row[0], 1.25);
  EXPECT_EQ(row[2], -3.5);
}

using TorqueSamplesFile = millsim::io::testing::TestFolder;

TEST_F(TorqueSamplesFile, UsesTheSameRows) {
  std::vector<millsim::analysis::TorqueSample> samples(2);
  samples[0].time_s = 0.01;
  samples[0].angle_rad = -0.5;
  samples[0].torque_Nm = 2.0;
  samples[1].time_s = 0.02;
  samples[1].angle_rad = 7.0;
  samples[1].torque_Nm = 3.0;
  millsim::io::write_torque_samples(file("torque.csv"), samples);
  const millsim::io::CsvTable t = millsim::io::read_csv(file("torque.csv"));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.columns, millsim::io::torque_csv_columns());
  for (std::size_t k = 0; k < 2; ++k) {
    const auto want = torque_csv_row(samples[k].time_s, samples[k].angle_rad, samples[k].torque_Nm);
    EXPECT_NEAR(t.rows[k][1], want[1], 1e-12);
  }
  EXPECT_NEAR(t.rows[0][1], 360.0 - 0.5 / kRadPerDeg, 1e-9);
}

}  // namespace
