#pragma once
// Strict reading of JSON files: every value is checked for type and finiteness, every object for
// unknown keys, and every error names the file, the JSON pointer of the field and the problem.
// Used by the scenario loader and by every later file format (models, networks, policies).

#include "navint/common/error.hpp"
#include "navint/common/geometry.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>

namespace navint {

/// Parses a JSON file; syntax errors become FileError with "line L, column C".
nlohmann::json read_json_file(const std::filesystem::path& path);
/// The same for text already in memory; `source` names it in errors.
nlohmann::json parse_json_text(std::string_view text, const std::string& source);

/// A JSON object being read field by field.
class JsonObject {
public:
    JsonObject(const nlohmann::json& value, std::string pointer, std::string file);

    bool has(std::string_view key) const;
    /// The raw value of a required key (marks it read).
    const nlohmann::json& at(std::string_view key);
    /// The raw value of an optional key, or nullptr (marks it read).
    const nlohmann::json* find(std::string_view key);

    double number(std::string_view key);
    double number_or(std::string_view key, double fallback);
    std::optional<double> optional_number(std::string_view key);
    std::uint64_t unsigned_integer(std::string_view key, std::uint64_t max = UINT64_MAX);
    std::uint64_t unsigned_integer_or(std::string_view key, std::uint64_t fallback, std::uint64_t max = UINT64_MAX);
    std::string string(std::string_view key);
    std::string string_or(std::string_view key, std::string fallback);
    bool boolean_or(std::string_view key, bool fallback);
    JsonObject object(std::string_view key);
    /// A required array; the caller walks it with `element_pointer`.
    const nlohmann::json& array(std::string_view key);
    Vec2 point(std::string_view key);

    /// Throws for the first key that was never read: unknown fields are errors, not ignored.
    void finish() const;

    std::string pointer(std::string_view key) const;
    const std::string& pointer() const { return pointer_; }
    const std::string& file() const { return file_; }
    [[noreturn]] void fail(std::string_view key, const std::string& problem) const;

private:
    const nlohmann::json& value_;
    std::string pointer_;
    std::string file_;
    std::set<std::string, std::less<>> read_;
};

/// Checks a value is a finite number.
double json_number(const nlohmann::json& value, const std::string& pointer, const std::string& file);
/// Checks a value is a point [x, y] of finite numbers.
Vec2 json_point(const nlohmann::json& value, const std::string& pointer, const std::string& file);
/// Describes a JSON value's type for messages ("a string", "an array"...).
std::string json_type_name(const nlohmann::json& value);
/// Escapes a key for use in a JSON pointer (RFC 6901).
std::string json_pointer_escape(std::string_view key);

}  // namespace navint
