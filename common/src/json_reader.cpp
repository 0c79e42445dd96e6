#include "navint/common/json_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace navint {

namespace {

// nlohmann reports a byte offset; people want a line and a column.
std::string line_and_column(std::string_view text, std::size_t byte) {
    std::size_t line = 1;
    std::size_t column = 1;
    for (std::size_t i = 0; i < text.size() && i + 1 < byte; ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

std::string short_parse_message(const std::string& what) {
    // "[json.exception.parse_error.101] parse error at line 3, column 5: syntax error while parsing
    // value - invalid literal; last read: 'N'" -> keep what comes after the location.
    const auto colon = what.find(": ");
    return colon == std::string::npos ? what : what.substr(colon + 2);
}

}  // namespace

nlohmann::json read_json_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FileError(path.string(), "", "cannot open file");
    std::stringstream buffer;
    buffer << in.rdbuf();
    return parse_json_text(buffer.str(), path.string());
}

nlohmann::json parse_json_text(std::string_view text, const std::string& source) {
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw FileError(source, line_and_column(text, e.byte), short_parse_message(e.what()));
    } catch (const nlohmann::json::out_of_range& e) {
        // Number overflow ("1e999") carries no position; find the literal it quotes.
        const std::string what = e.what();
        const auto open = what.find('\'');
        const auto close = what.rfind('\'');
        std::string where = "unknown position";
        if (open != std::string::npos && close > open) {
            const auto at = text.find(what.substr(open + 1, close - open - 1));
            if (at != std::string::npos) where = line_and_column(text, at + 1);
        }
        throw FileError(source, where, short_parse_message(what) + " (not a finite number)");
    }
}

std::string json_type_name(const nlohmann::json& value) {
    switch (value.type()) {
        case nlohmann::json::value_t::null:
            return "null";
        case nlohmann::json::value_t::object:
            return "an object";
        case nlohmann::json::value_t::array:
            return "an array";
        case nlohmann::json::value_t::string:
            return "a string";
        case nlohmann::json::value_t::boolean:
            return "a boolean";
        case nlohmann::json::value_t::number_integer:
        case nlohmann::json::value_t::number_unsigned:
        case nlohmann::json::value_t::number_float:
            return "a number";
        case nlohmann::json::value_t::binary:
            return "binary data";
        case nlohmann::json::value_t::discarded:
            return "nothing";
    }
    return "an unknown value";
}

std::string json_pointer_escape(std::string_view key) {
    std::string out;
    for (char c : key) {
        if (c == '~') {
            out += "~0";
        } else if (c == '/') {
            out += "~1";
        } else {
            out += c;
        }
    }
    return out;
}

double json_number(const nlohmann::json& value, const std::string& pointer, const std::string& file) {
    if (!value.is_number()) throw FileError(file, pointer, "expected a number, got " + json_type_name(value));
    const double number = value.get<double>();
    if (!std::isfinite(number)) throw FileError(file, pointer, "number is not finite");
    return number;
}

Vec2 json_point(const nlohmann::json& value, const std::string& pointer, const std::string& file) {
    if (!value.is_array() || value.size() != 2) {
        throw FileError(file, pointer,
                        "expected a point [x_m, y_m], got " +
                            (value.is_array() ? "an array of " + std::to_string(value.size()) : json_type_name(value)));
    }
    return {json_number(value[0], pointer + "/0", file), json_number(value[1], pointer + "/1", file)};
}

JsonObject::JsonObject(const nlohmann::json& value, std::string pointer, std::string file)
    : value_(value), pointer_(std::move(pointer)), file_(std::move(file)) {
    if (!value_.is_object()) {
        throw FileError(file_, pointer_.empty() ? "/" : pointer_, "expected an object, got " + json_type_name(value_));
    }
}

std::string JsonObject::pointer(std::string_view key) const { return pointer_ + "/" + json_pointer_escape(key); }

void JsonObject::fail(std::string_view key, const std::string& problem) const {
    throw FileError(file_, key.empty() ? pointer_ : pointer(key), problem);
}

bool JsonObject::has(std::string_view key) const { return value_.contains(key); }

const nlohmann::json* JsonObject::find(std::string_view key) {
    const auto it = value_.find(key);
    if (it == value_.end()) return nullptr;
    read_.emplace(key);
    return &*it;
}

const nlohmann::json& JsonObject::at(std::string_view key) {
    const nlohmann::json* value = find(key);
    if (value == nullptr) fail(key, "missing required field");
    return *value;
}

double JsonObject::number(std::string_view key) { return json_number(at(key), pointer(key), file_); }

double JsonObject::number_or(std::string_view key, double fallback) { return optional_number(key).value_or(fallback); }

std::optional<double> JsonObject::optional_number(std::string_view key) {
    const nlohmann::json* value = find(key);
    if (value == nullptr) return std::nullopt;
    return json_number(*value, pointer(key), file_);
}

std::uint64_t JsonObject::unsigned_integer(std::string_view key, std::uint64_t max) {
    const nlohmann::json& value = at(key);
    if (!value.is_number_unsigned() && !(value.is_number_integer() && value.get<std::int64_t>() >= 0)) {
        fail(key, "expected a non-negative integer, got " +
                      (value.is_number() ? std::string("the number ") + value.dump() : json_type_name(value)));
    }
    const auto number = value.get<std::uint64_t>();
    if (number > max) fail(key, "must be at most " + std::to_string(max) + ", got " + std::to_string(number));
    return number;
}

std::uint64_t JsonObject::unsigned_integer_or(std::string_view key, std::uint64_t fallback, std::uint64_t max) {
    return has(key) ? unsigned_integer(key, max) : fallback;
}

std::string JsonObject::string(std::string_view key) {
    const nlohmann::json& value = at(key);
    if (!value.is_string()) fail(key, "expected a string, got " + json_type_name(value));
    return value.get<std::string>();
}

std::string JsonObject::string_or(std::string_view key, std::string fallback) {
    return has(key) ? string(key) : std::move(fallback);
}

bool JsonObject::boolean_or(std::string_view key, bool fallback) {
    const nlohmann::json* value = find(key);
    if (value == nullptr) return fallback;
    if (!value->is_boolean()) fail(key, "expected true or false, got " + json_type_name(*value));
    return value->get<bool>();
}

JsonObject JsonObject::object(std::string_view key) { return JsonObject(at(key), pointer(key), file_); }

const nlohmann::json& JsonObject::array(std::string_view key) {
    const nlohmann::json& value = at(key);
    if (!value.is_array()) fail(key, "expected an array, got " + json_type_name(value));
    return value;
}

Vec2 JsonObject::point(std::string_view key) { return json_point(at(key), pointer(key), file_); }

void JsonObject::finish() const {
    for (const auto& [key, unused] : value_.items()) {
        if (!read_.contains(key)) fail(key, "unknown field");
    }
}

}  // namespace navint
