// JSON files (summary.json and friends): crash-safe pretty writes and reads with clear errors.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

namespace millsim::io {

// Pretty-printed (indent spaces), temp file + rename. NaN and infinities, which JSON cannot hold,
// are written as null (nlohmann::json's rule). Throws millsim::Error naming the file on failure.
void write_json_atomic(const std::filesystem::path& path, const nlohmann::json& value,
                       int indent = 2);

// Parses a JSON file. Throws millsim::Error naming the file and the parse error's position.
nlohmann::json read_json(const std::filesystem::path& path);

}  // namespace millsim::io
