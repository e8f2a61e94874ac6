// JSON files: pretty atomic writes and reads that name the file in every error.
#include "millsim/io/json_file.hpp"

#include <fmt/format.h>

#include <string>

#include "millsim/core/error.hpp"
#include "millsim/io/files.hpp"

namespace millsim::io {

void write_json_atomic(const std::filesystem::path& path, const nlohmann::json& value, int indent) {
  std::string text;
  try {
    // Invalid UTF-8 in a string becomes U+FFFD rather than aborting the write of a summary.
    text = value.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("cannot write {}: {}", path.string(), e.what()));
  }
  text += '\n';
  write_file_atomic(path, text);
}

nlohmann::json read_json(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(fmt::format("{} is not valid JSON: {}", path.string(), e.what()));
  }
}

}  // namespace millsim::io
