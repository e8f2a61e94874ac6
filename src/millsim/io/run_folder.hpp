// The folder a run writes into: created and checked writable before anything runs, and its
// growing CSV files opened new or continued where a checkpoint left them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "millsim/io/csv.hpp"

namespace millsim::io {

// Where a growing CSV file stood at a checkpoint.
struct FileMark {
  std::uint64_t bytes = 0;
  std::uint64_t rows = 0;
};

template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, FileMark>
void members(A& a, S& m) {
  a.field("bytes", m.bytes);
  a.field("rows", m.rows);
}

class RunFolder {
 public:
  // Creates dir/vtk and checks that dir is writable (throws millsim::Error naming it). With
  // continue_files the CSV files continue from their marks (a resumed run).
  RunFolder(std::filesystem::path dir, bool continue_files);
  const std::filesystem::path& path() const { return dir_; }
  bool continues() const { return continue_files_; }
  std::filesystem::path operator/(const std::string& name) const { return dir_ / name; }
  std::unique_ptr<CsvWriter> open_csv(const std::string& name,
                                      const std::vector<std::string>& columns,
                                      const FileMark& mark) const;

 private:
  std::filesystem::path dir_;
  bool continue_files_;
};

// The mark of a CSV file now (its rows forced onto the disk).
FileMark mark_of(CsvWriter& csv);

}  // namespace millsim::io
