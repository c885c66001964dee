#pragma once
// Reading JSON files with one-line errors (InputError naming what was read), and the JSON
// Lines that an append-and-flush writer (a checkpoint) may have been killed in.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace droptort {

// Throws InputError("<what>", "cannot read '<path>': <reason>").
std::string read_text_file(const std::string& path, const std::string& what);
// Parses a JSON file; malformed JSON is an InputError naming the file and position.
nlohmann::json read_json_file(const std::string& path, const std::string& what);

// The whole lines of a JSON Lines file that an append-and-flush writer may have been killed
// in: reading stops at the first torn or malformed line and the file is cut back to the
// lines before it. A missing file gives no lines.
std::vector<nlohmann::json> read_json_lines_truncating(const std::filesystem::path& file);

}  // namespace droptort
