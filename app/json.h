#pragma once
// JSON in Roche: nlohmann::ordered_json (Debian's nlohmann-json3-dev) for every file Roche
// writes or reads. Keys keep insertion order so files read top to bottom like the printed
// tables; to_text() lays them out as Roche always has (numbers to 10 significant digits, short
// scalar arrays on one line), so summaries stay comparable across versions.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <utility>

namespace roche::app {

using Json = nlohmann::ordered_json;

/// Serialise for a file: 2-space indent, numbers as printf("%.10g"), non-finite numbers as
/// null (JSON has no NaN), arrays of at most 8 scalars on one line; ends with a newline.
std::string to_text(const Json &value);

/// Write text to `path` atomically (temporary file + rename), so a killed run never leaves a
/// half-written file.
void write_file_atomically(const std::filesystem::path &path, const std::string &text);
/// to_text(value) written atomically to `path`.
void write_json_file(const std::filesystem::path &path, const Json &value);

/// The JSON document in `path`; null when the file does not exist or is empty (a result not
/// produced yet). Throws InputError naming the file when it is not valid JSON.
Json read_json_file(const std::filesystem::path &path);

/// The first number stored under `key` anywhere in `document` (depth first, in file order);
/// nullopt when there is none (missing, null, or not a number).
std::optional<double> find_number(const Json &document, const std::string &key);
/// A bracket [a, b] stored under `key` (first occurrence, depth first) whose second entry is a
/// number and whose first is a number or null; nullopt otherwise.
std::optional<std::pair<std::optional<double>, double>> find_bracket(const Json &document,
                                                                     const std::string &key);

} // namespace roche::app
