#include "millsim/io/run_folder.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <system_error>

#include "millsim/core/error.hpp"

namespace millsim::io {

RunFolder::RunFolder(std::filesystem::path dir, bool continue_files)
    : dir_(std::move(dir)), continue_files_(continue_files) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir_ / "vtk", ec);
  if (ec)
    throw Error(fmt::format("cannot create the output folder {}: {}", dir_.string(), ec.message()));
  std::FILE* probe = std::fopen((dir_ / ".write_test").string().c_str(), "w");
  if (!probe || std::fputs("ok", probe) < 0 || std::fclose(probe) != 0)
    throw Error("the output folder " + dir_.string() + " is not writable");
  fs::remove(dir_ / ".write_test", ec);
}

std::unique_ptr<CsvWriter> RunFolder::open_csv(const std::string& name,
                                               const std::vector<std::string>& columns,
                                               const FileMark& mark) const {
  if (continue_files_)
    return std::make_unique<CsvWriter>(dir_ / name, columns,
                                       CsvWriter::Continue{mark.bytes, mark.rows});
  return std::make_unique<CsvWriter>(dir_ / name, columns);
}

FileMark mark_of(CsvWriter& csv) {
  const std::uint64_t bytes = csv.sync();
  return {bytes, csv.rows_written()};
}

}  // namespace millsim::io
