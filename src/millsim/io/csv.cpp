// CSV output with shortest round-trip numbers.
#include "millsim/io/csv.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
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

CsvWriter::CsvWriter(const std::filesystem::path& path, std::vector<std::string> columns,
                     Continue at)
    : path_(path), columns_(std::move(columns)), rows_(at.rows) {
  check_columns(path_, columns_);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path_, ec);
  if (ec) throw Error(fmt::format("cannot continue {}: {}", path_.string(), ec.message()));
  if (size < at.bytes)
    throw Error(
        fmt::format("cannot continue {}: it holds {} bytes, the checkpoint recorded {} "
                    "(the file was truncated after the checkpoint)",
                    path_.string(), size, at.bytes));
  const std::string header = header_line(columns_);
  {
    std::ifstream in(path_, std::ios::binary);
    std::string first(header.size(), '\0');
    in.read(first.data(), static_cast<std::streamsize>(first.size()));
    if (!in || first != header)
      throw Error(fmt::format("cannot continue {}: its header is not '{}'", path_.string(),
                              header.substr(0, header.size() - 1)));
  }
  std::filesystem::resize_file(path_, at.bytes, ec);
  if (ec) throw Error(fmt::format("cannot continue {}: {}", path_.string(), ec.message()));
  file_.reset(std::fopen(path_.c_str(), "ab"));
  if (!file_) throw Error(fmt::format("cannot open {}: {}", path_.string(), std::strerror(errno)));
}

std::uintmax_t CsvWriter::sync() {
  flush();
  if (::fsync(fileno(file_.get())) != 0)
    throw Error(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  struct stat st {};
  if (::fstat(fileno(file_.get()), &st) != 0)
    throw Error(
        fmt::format("cannot tell the length of {}: {}", path_.string(), std::strerror(errno)));
  return static_cast<std::uintmax_t>(st.st_size);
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

namespace millsim::io {

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  throw Error("CSV table has no column '" + name + "'");
}

CsvTable read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read " + path.string());
  CsvTable table;
  std::string line;
  std::size_t line_no = 0;
  auto split = [](const std::string& text) {
    std::vector<std::string> fields;
    std::size_t start = 0;
    for (std::size_t comma = text.find(',');; comma = text.find(',', start)) {
      fields.push_back(
          text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    return fields;
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (table.columns.empty()) {
      table.columns = split(line);
      continue;
    }
    const auto fields = split(line);
    if (fields.size() != table.columns.size())
      throw Error(fmt::format("{}:{}: {} fields, expected {}", path.string(), line_no,
                              fields.size(), table.columns.size()));
    std::vector<double> row(fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) {
      char* end = nullptr;
      row[i] = std::strtod(fields[i].c_str(), &end);
      if (fields[i].empty() || end != fields[i].c_str() + fields[i].size())
        throw Error(fmt::format("{}:{}: '{}' is not a number", path.string(), line_no, fields[i]));
    }
    table.rows.push_back(std::move(row));
  }
  if (table.columns.empty()) throw Error(path.string() + " is empty");
  return table;
}

}  // namespace millsim::io
