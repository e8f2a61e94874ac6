// CSV output with shortest round-trip numbers.
#include "millsim/io/csv.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "millsim/core/error.hpp"
#include "millsim/io/files.hpp"

namespace millsim::io {

namespace {

void check_columns(const std::filesystem::path& path, const std::vector<std::string>& columns) {
  if (columns.empty())
    throw Error(fmt::format("{}: a CSV file needs at least one column", path.string()));
  for (const auto& name : columns) {
    if (name.empty() || name.find_first_of(",\"\r\n") != std::string::npos) {
      throw Error(
          fmt::format("{}: column name \"{}\" is empty or holds a comma, quote or line break",
                      path.string(), name));
    }
  }
}

std::string header_line(const std::vector<std::string>& columns) {
  return fmt::format("{}\n", fmt::join(columns, ","));
}

void append_row(std::string& out, std::span<const double> values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ',';
    out += csv_number(values[i]);
  }
  out += '\n';
}

void check_row(const std::filesystem::path& path, std::size_t columns, std::size_t values,
               std::size_t row) {
  if (values != columns) {
    throw Error(fmt::format("{}: row {} has {} values for {} columns", path.string(), row, values,
                            columns));
  }
}

}  // namespace

std::string csv_number(double value) {
  return fmt::format("{}", value);
}

std::string csv_text(const std::vector<std::string>& columns,
                     const std::vector<std::vector<double>>& rows) {
  std::string out = header_line(columns);
  for (const auto& row : rows) append_row(out, row);
  return out;
}

void write_csv_atomic(const std::filesystem::path& path, const std::vector<std::string>& columns,
                      const std::vector<std::vector<double>>& rows) {
  check_columns(path, columns);
  for (std::size_t r = 0; r < rows.size(); ++r) check_row(path, columns.size(), rows[r].size(), r);
  write_file_atomic(path, csv_text(columns, rows));
}

CsvWriter::CsvWriter(const std::filesystem::path& path, std::vector<std::string> columns)
    : path_(path), columns_(std::move(columns)) {
  check_columns(path_, columns_);
  file_.reset(std::fopen(path_.c_str(), "wb"));
  if (!file_)
    throw Error(fmt::format("cannot create {}: {}", path_.string(), std::strerror(errno)));
  const std::string header = header_line(columns_);
  if (std::fputs(header.c_str(), file_.get()) < 0) {
    throw Error(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  }
}

void CsvWriter::write_row(std::span<const double> values) {
  check_row(path_, columns_.size(), values.size(), rows_);
  std::string line;
  append_row(line, values);
  if (std::fwrite(line.data(), 1, line.size(), file_.get()) != line.size()) {
    throw Error(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  }
  ++rows_;
}

void CsvWriter::flush() {
  if (std::fflush(file_.get()) != 0) {
    throw Error(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  }
}

}  // namespace millsim::io
