// The run's progress line (app/progress.hpp): its text, on a terminal and in a log, and when it is
// written; checked through a temporary file, without a terminal.
#include "app/progress.hpp"

#include <gtest/gtest.h>
#include <chrono>
#include <cstdio>
#include <limits>
#include <string>

namespace {

using millsim::app::duration_text;
using millsim::app::progress_line;
using millsim::app::ProgressReporter;
using namespace std::chrono_literals;

// Everything written to f so far.
std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string text;
  for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) text += static_cast<char>(c);
  return text;
}

TEST(Progress, DurationText) {
  EXPECT_EQ(duration_text(0.0), "0s");
  EXPECT_EQ(duration_text(44.6), "45s");
  EXPECT_EQ(duration_text(59.4), "59s");
  EXPECT_EQ(duration_text(60.0), "1m00s");
  EXPECT_EQ(duration_text(187.0), "3m07s");
  EXPECT_EQ(duration_text(3599.0), "59m59s");
  EXPECT_EQ(duration_text(3600.0), "1h00m");
  EXPECT_EQ(duration_text(7500.0), "2h05m");
  EXPECT_EQ(duration_text(-1.0), "?");
  EXPECT_EQ(duration_text(std::numeric_limits<double>::infinity()), "?");
}

TEST(Progress, LineInALog) {
  // 300 of 1000 steps in 1 s from step 0: 300 steps/s, 700 left, ETA 2s (2.33 rounded).
  EXPECT_EQ(progress_line(300, 0, 1000, 0.3, 1.0, 1.0, false),
            "[#########.....................] t = 0.300 / 1.000 s   30.0%  300 steps/s  ETA 2s\n");
  // A resumed run counts its rate from the step it started at.
  EXPECT_EQ(progress_line(1000, 500, 1000, 2.5, 2.5, 250.0, false),
            "[##############################] t = 2.500 / 2.500 s  100.0%  2 steps/s  ETA 0s\n");
}

TEST(Progress, LineOnATerminal) {
  EXPECT_EQ(progress_line(0, 0, 4, 0.0, 0.4, 0.0, true),
            "\r[..............................] t = 0.000 / 0.400 s    0.0%  0 steps/s  ETA ?   ");
  EXPECT_EQ(progress_line(123456, 0, 1000000, 1.0, 8.1, 10.0, true),
            "\r[###...........................] t = 1.000 / 8.100 s   12.3%  1.23e+04 steps/s  "
            "ETA 1m11s   ");
}

TEST(Progress, ReportsEveryIntervalAndAtTheLastStep) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  const auto start = ProgressReporter::Clock::time_point{};
  ProgressReporter progress(0, 4, 0.4, 1.0, start, f, false);
  progress.update(1, 0.1, start + 500ms);   // too early
  progress.update(2, 0.2, start + 1500ms);  // 1.5 s after the start: reported
  progress.update(3, 0.3, start + 2000ms);  // 0.5 s after that report: not
  progress.update(4, 0.4, start + 2100ms);  // the last step: always
  progress.finish();                        // nothing to end in a log
  EXPECT_EQ(contents(f),
            "[###############...............] t = 0.200 / 0.400 s   50.0%  1.33 steps/s  ETA 2s\n"
            "[##############################] t = 0.400 / 0.400 s  100.0%  1.9 steps/s  ETA 0s\n");
  std::fclose(f);
}

TEST(Progress, TerminalLineIsEndedAtTheFinish) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  const auto start = ProgressReporter::Clock::time_point{};
  ProgressReporter progress(0, 2, 0.2, 1.0, start, f, true);
  progress.update(2, 0.2, start + 2s);
  progress.finish();
  EXPECT_EQ(
      contents(f),
      "\r[##############################] t = 0.200 / 0.200 s  100.0%  1 steps/s  ETA 0s   \n");
  std::fclose(f);
}

TEST(Progress, TmpfileIsNotATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ProgressReporter progress(0, 1, 0.1, 1.0, ProgressReporter::Clock::time_point{}, f);
  progress.update(1, 0.1, ProgressReporter::Clock::time_point{} + 1s);
  progress.finish();
  const std::string text = contents(f);
  EXPECT_EQ(text.front(), '[');
  EXPECT_EQ(text.back(), '\n');
  std::fclose(f);
}

}  // namespace
