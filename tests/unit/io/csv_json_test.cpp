// CSV, torque-file and JSON writers: files are read back and must hold exactly what was written.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "millsim/analysis/torque_meter.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/io/csv.hpp"
#include "millsim/io/files.hpp"
#include "millsim/io/json_file.hpp"
#include "millsim/io/torque_csv.hpp"
#include "test_folder.hpp"

namespace {

using millsim::io::read_file;

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  return cells;
}

// Parses with strtod, which reads "nan" and "inf" too.
Table read_csv(const std::filesystem::path& path) {
  std::stringstream in(read_file(path));
  Table t;
  std::string line;
  std::getline(in, line);
  t.header = split(line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (const auto& cell : split(line)) row.push_back(std::strtod(cell.c_str(), nullptr));
    t.rows.push_back(row);
  }
  return t;
}

bool same_double(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || (a == b && std::signbit(a) == std::signbit(b));
}

class CsvTest : public millsim::io::testing::TestFolder {};

TEST_F(CsvTest, NumbersRoundTripExactly) {
  const std::vector<double> values = {0.1,
                                      1.0 / 3.0,
                                      -2.5e-300,
                                      6.02214076e23,
                                      -0.0,
                                      12.0,
                                      std::numeric_limits<double>::quiet_NaN(),
                                      1e300,
                                      std::numeric_limits<double>::infinity()};
  for (const double v : values) {
    EXPECT_TRUE(same_double(std::strtod(millsim::io::csv_number(v).c_str(), nullptr), v))
        << millsim::io::csv_number(v);
  }
  EXPECT_EQ(millsim::io::csv_number(0.1), "0.1");
  EXPECT_EQ(millsim::io::csv_number(12.0), "12");
}

TEST_F(CsvTest, WriterStreamsRowsAndFlushMakesThemVisible) {
  const auto path = file("energy.csv");
  millsim::io::CsvWriter csv(path, {"time_s", "kinetic_J", "work_J"});
  csv.write_row({0.0, 1.0 / 3.0, -0.1});
  csv.flush();
  EXPECT_EQ(read_file(path), "time_s,kinetic_J,work_J\n0,0.3333333333333333,-0.1\n");
  const std::vector<double> row = {1e-5, 2.0, std::nan("")};
  csv.write_row(row);
  csv.flush();
  const Table t = read_csv(path);
  EXPECT_EQ(t.header, (std::vector<std::string>{"time_s", "kinetic_J", "work_J"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1][0], 1e-5);
  EXPECT_TRUE(std::isnan(t.rows[1][2]));
  EXPECT_EQ(csv.rows_written(), 2u);
  EXPECT_THROW(csv.write_row({1.0, 2.0}), millsim::Error);
}

TEST_F(CsvTest, BadColumnsAndFoldersAreRejected) {
  EXPECT_THROW(millsim::io::CsvWriter(file("a.csv"), {"time_s", "a,b"}), millsim::Error);
  EXPECT_THROW(millsim::io::CsvWriter(file("a.csv"), {}), millsim::Error);
  EXPECT_THROW(millsim::io::CsvWriter(file("missing/a.csv"), {"x"}), millsim::Error);
  EXPECT_THROW(millsim::io::write_csv_atomic(file("b.csv"), {"x", "y"}, {{1.0}}), millsim::Error);
  EXPECT_TRUE(listing().empty());
}

TEST_F(CsvTest, TorqueByAngleHasOneRowPerBinAtItsCentre) {
  millsim::analysis::TorqueResult r;
  r.bin_width_deg = 2.0;
  r.bin_torque_Nm.assign(180, 0.0);
  r.bin_samples.assign(180, 0);
  for (std::size_t b = 0; b < 180; ++b) {
    r.bin_torque_Nm[b] = 40.0 + 0.1 * static_cast<double>(b);
    r.bin_samples[b] = b;
  }
  r.bin_torque_Nm[7] = std::numeric_limits<double>::quiet_NaN();
  millsim::io::write_torque_by_angle(file("torque_by_angle.csv"), r);
  const Table t = read_csv(file("torque_by_angle.csv"));
  EXPECT_EQ(t.header, (std::vector<std::string>{"angle_deg", "torque_Nm", "samples"}));
  ASSERT_EQ(t.rows.size(), 180u);
  for (std::size_t b = 0; b < 180; ++b) {
    EXPECT_EQ(t.rows[b][0], 2.0 * static_cast<double>(b) + 1.0);
    EXPECT_TRUE(same_double(t.rows[b][1], r.bin_torque_Nm[b]));
    EXPECT_EQ(t.rows[b][2], static_cast<double>(b));
  }
  EXPECT_EQ(listing(), std::vector<std::string>{"torque_by_angle.csv"});
}

TEST_F(CsvTest, TorqueSamplesHaveWrappedAngles) {
  const double pi = millsim::kPi;
  const std::vector<millsim::analysis::TorqueSample> samples = {
      {0.01, 0.5, 6.0, 41.5, 249.0},
      {0.02, 2.0 * pi + 0.25, 6.0, 42.0, 252.0},
      {0.03, 4.0 * pi + 1.0, 6.0, 43.0, 258.0},
      {0.04, -0.5, -6.0, 44.0, -264.0}};
  millsim::io::write_torque_samples(file("torque.csv"), samples);
  const Table t = read_csv(file("torque.csv"));
  EXPECT_EQ(t.header, (std::vector<std::string>{"time_s", "angle_deg", "torque_Nm"}));
  ASSERT_EQ(t.rows.size(), 4u);
  const std::vector<double> expected_deg = {0.5, 0.25, 1.0, 2.0 * pi - 0.5};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(t.rows[i][0], samples[i].time_s);
    EXPECT_NEAR(t.rows[i][1], expected_deg[i] * 180.0 / pi, 1e-12);
    EXPECT_GE(t.rows[i][1], 0.0);
    EXPECT_LT(t.rows[i][1], 360.0);
    EXPECT_EQ(t.rows[i][2], samples[i].torque_Nm);
  }
}

class JsonTest : public millsim::io::testing::TestFolder {};

TEST_F(JsonTest, WritesPrettyAndReadsBack) {
  nlohmann::json summary = {{"mean_torque_Nm", 41.25},
                            {"power_W", 1.0 / 3.0},
                            {"charge", {{"toe_deg", -42.0}, {"shoulder_deg", 128.5}}},
                            {"version", "0.1.0"},
                            {"counts", {1370, 0}}};
  millsim::io::write_json_atomic(file("summary.json"), summary);
  EXPECT_EQ(millsim::io::read_json(file("summary.json")), summary);
  const std::string text = read_file(file("summary.json"));
  EXPECT_NE(text.find("\n  \"mean_torque_Nm\": 41.25"), std::string::npos);  // indented
  EXPECT_EQ(listing(), std::vector<std::string>{"summary.json"});

  millsim::io::write_json_atomic(file("summary.json"), {{"power_W", std::nan("")}});
  EXPECT_TRUE(millsim::io::read_json(file("summary.json")).at("power_W").is_null());
}

TEST_F(JsonTest, ReadErrorsNameTheFile) {
  try {
    millsim::io::read_json(file("missing.json"));
    FAIL() << "no error for a missing file";
  } catch (const millsim::Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.json"), std::string::npos);
  }
  millsim::io::write_file_atomic(file("broken.json"), "{\"a\": 1,");
  try {
    millsim::io::read_json(file("broken.json"));
    FAIL() << "no error for broken JSON";
  } catch (const millsim::Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.json"), std::string::npos);
  }
}

TEST_F(JsonTest, AtomicWriteReplacesTheOldFileWhole) {
  millsim::io::write_file_atomic(file("f.txt"), std::string(100000, 'a'));
  millsim::io::write_file_atomic(file("f.txt"), "short");
  EXPECT_EQ(read_file(file("f.txt")), "short");
  // A stale temp file from a crashed run is simply overwritten.
  millsim::io::write_file_atomic(millsim::io::temp_path_for(file("g.txt")), "stale");
  millsim::io::write_file_atomic(file("g.txt"), "fresh");
  EXPECT_EQ(read_file(file("g.txt")), "fresh");
  EXPECT_EQ(listing(), (std::vector<std::string>{"f.txt", "g.txt"}));
}

}  // namespace
