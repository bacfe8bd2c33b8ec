// JSON summaries (nlohmann-json) with an atomic write, so a reader never sees half a file.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

namespace panto {

using Json = nlohmann::ordered_json;

/// Writes `value` pretty-printed to `path` through a temporary file and a rename.
void write_json_atomic(const std::filesystem::path& path, const Json& value);
Json read_json(const std::filesystem::path& path);
/// Writes any text file atomically (temporary + rename).
void write_text_atomic(const std::filesystem::path& path, const std::string& text);

}  // namespace panto
