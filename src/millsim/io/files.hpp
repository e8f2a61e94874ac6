// Whole-file reads and crash-safe whole-file writes: a file written here is either absent, the old
// version, or complete, never half-written under its final name.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace millsim::io {

// Writes bytes to `path.tmp` in the same folder, then renames it over `path` (atomic on POSIX
// within one file system). Throws millsim::Error naming the file and the reason; the temp file is
// removed. The data is not fsync'ed: a process crash cannot leave a partial file, a power loss
// might.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

// The temp name write_file_atomic uses for path.
std::filesystem::path temp_path_for(const std::filesystem::path& path);

// The whole file, as bytes. Throws millsim::Error naming the file if it cannot be read.
std::string read_file(const std::filesystem::path& path);

}  // namespace millsim::io
