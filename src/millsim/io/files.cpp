// Whole-file reads and crash-safe whole-file writes (temp file + rename).
#include "millsim/io/files.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <system_error>

#include "millsim/core/error.hpp"

namespace millsim::io {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

std::string errno_text() {
  return std::strerror(errno);
}

}  // namespace

std::filesystem::path temp_path_for(const std::filesystem::path& path) {
  std::filesystem::path temp = path;
  temp += ".tmp";
  return temp;
}

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path temp = temp_path_for(path);
  const auto fail = [&](const std::string& what) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    throw Error(fmt::format("cannot write {}: {}", path.string(), what));
  };
  {
    FilePtr file(std::fopen(temp.c_str(), "wb"));
    if (!file) fail(fmt::format("cannot create {}: {}", temp.string(), errno_text()));
    if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), file.get()) != bytes.size()) {
      fail(errno_text());
    }
    if (std::fflush(file.get()) != 0) fail(errno_text());
    if (std::fclose(file.release()) != 0) fail(errno_text());
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) fail(fmt::format("cannot rename {} to it: {}", temp.string(), ec.message()));
}

std::string read_file(const std::filesystem::path& path) {
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) throw Error(fmt::format("cannot read {}: {}", path.string(), errno_text()));
  std::string bytes;
  char buffer[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, file.get())) > 0) bytes.append(buffer, n);
  if (std::ferror(file.get())) {
    throw Error(fmt::format("cannot read {}: {}", path.string(), errno_text()));
  }
  return bytes;
}

}  // namespace millsim::io
