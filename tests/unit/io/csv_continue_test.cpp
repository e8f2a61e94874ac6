// CsvWriter for restarts: a continued file keeps exactly the bytes the checkpoint recorded and goes
// on from there; a full disk is a clear error, not a silently short file.
#include <gtest/gtest.h>

#include <filesystem>

#include "millsim/core/error.hpp"
#include "millsim/io/csv.hpp"
#include "millsim/io/files.hpp"
#include "test_folder.hpp"

namespace {

using millsim::Error;
using millsim::io::CsvWriter;
using CsvContinue = millsim::io::testing::TestFolder;

TEST_F(CsvContinue, DropsWhatFollowedTheCheckpointAndAppends) {
  std::uintmax_t mark = 0;
  {
    CsvWriter w(file("e.csv"), {"time_s", "x"});
    w.write_row({0.0, 1.0});
    w.write_row({0.5, 2.0});
    mark = w.sync();
    w.write_row({1.0, 3.0});  // written after the checkpoint: a killed run leaves it behind
    w.flush();
  }
  EXPECT_EQ(mark, std::string("time_s,x\n0,1\n0.5,2\n").size());
  {
    CsvWriter w(file("e.csv"), {"time_s", "x"}, CsvWriter::Continue{mark, 2});
    EXPECT_EQ(w.rows_written(), 2u);
    w.write_row({1.0, 4.0});
    EXPECT_EQ(w.sync(), mark + std::string("1,4\n").size());
  }
  EXPECT_EQ(millsim::io::read_file(file("e.csv")), "time_s,x\n0,1\n0.5,2\n1,4\n");
}

TEST_F(CsvContinue, RefusesAFileThatDoesNotMatchTheCheckpoint) {
  {
    CsvWriter w(file("e.csv"), {"time_s", "x"});
    w.write_row({0.0, 1.0});
  }
  const auto size = std::filesystem::file_size(file("e.csv"));
  // Shorter than recorded (it was cut after the checkpoint was written).
  EXPECT_THROW(CsvWriter(file("e.csv"), {"time_s", "x"}, CsvWriter::Continue{size + 1, 1}), Error);
  // Another table.
  EXPECT_THROW(CsvWriter(file("e.csv"), {"time_s", "y"}, CsvWriter::Continue{size, 1}), Error);
  // Missing.
  EXPECT_THROW(CsvWriter(file("none.csv"), {"time_s", "x"}, CsvWriter::Continue{0, 0}), Error);
}

TEST(CsvFullDisk, AFullDiskIsAnErrorNamingTheFileAndTheReason) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  try {
    CsvWriter w("/dev/full", {"time_s", "x"});
    for (int i = 0; i < 100000; ++i) w.write_row({1.0 * i, 2.0});
    w.flush();
    FAIL() << "writing to a full device did not fail";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("/dev/full"), std::string::npos) << msg;
    EXPECT_NE(msg.find("No space left"), std::string::npos) << msg;
  }
}

}  // namespace
