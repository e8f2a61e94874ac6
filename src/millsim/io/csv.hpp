// CSV output: one header row of column names, then rows of numbers printed in the shortest form
// that reads back to the same double (so a CSV carries full precision).
#pragma once

#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace millsim::io {

// A number as written to CSV: shortest round-trip form ("0.1", "1e-05", "nan", "inf").
std::string csv_number(double value);

// The CSV text of a whole table.
std::string csv_text(const std::vector<std::string>& columns,
                     const std::vector<std::vector<double>>& rows);

// A whole table written at once, atomically (temp file + rename).
void write_csv_atomic(const std::filesystem::path& path, const std::vector<std::string>& columns,
                      const std::vector<std::vector<double>>& rows);

// A table written row by row while a run goes on (energy.csv, full-rate torque). Rows are buffered;
// flush() makes every row written so far visible to readers. A crash can leave the last row cut.
class CsvWriter {
 public:
  // Creates or truncates path and writes the header. Column names must not hold ',', '"' or
  // line breaks.
  CsvWriter(const std::filesystem::path& path, std::vector<std::string> columns);

  // Continues a file an earlier, interrupted run wrote (restart): keeps its first `bytes` bytes,
  // which must start with the same header, drops what follows and appends from there. Throws
  // millsim::Error when the file is missing, shorter than `bytes` or has another header.
  struct Continue {
    std::uintmax_t bytes = 0;
    std::size_t rows = 0;  // rows in those bytes
  };
  CsvWriter(const std::filesystem::path& path, std::vector<std::string> columns, Continue at);

  void write_row(std::span<const double> values);
  void write_row(std::initializer_list<double> values) {
    write_row(std::span<const double>(values.begin(), values.size()));
  }
  void flush();
  // Flushes, forces the rows onto the disk (fsync) and returns the file's length in bytes: the
  // point a checkpoint records to continue from.
  std::uintmax_t sync();

  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows_written() const { return rows_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::filesystem::path path_;
  std::vector<std::string> columns_;
  std::unique_ptr<std::FILE, Closer> file_;
  std::size_t rows_ = 0;
};

}  // namespace millsim::io

namespace millsim::io {

// A numeric CSV table read back (header names, rows of numbers). Throws millsim::Error naming the
// file and line for a missing file, a row of the wrong width or a field that is not a number.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::size_t column(const std::string& name) const;  // index, or throws naming the column
};
CsvTable read_csv(const std::filesystem::path& path);

}  // namespace millsim::io
