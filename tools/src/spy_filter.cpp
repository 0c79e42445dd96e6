#include "spy_filter.hpp"

#include "navint/common/error.hpp"

#include <cctype>
#include <cstdlib>

namespace navint::tools {

SpyPath SpyPath::parse(const std::string& text) {
    SpyPath p;
    if (text.empty()) return p;
    std::size_t start = 0;
    while (true) {
        const auto dot = text.find('.', start);
        const std::string part = text.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (part.empty()) throw ConfigError("path '" + text + "': empty part (two dots, or a dot at an end)");
        if (part == "*") p.wildcard_ = true;
        p.parts_.push_back(part);
        if (dot == std::string::npos) break;
        start = dot + 1;
    }
    return p;
}

namespace {

void walk(const nlohmann::json& node, const std::vector<std::string>& parts, std::size_t i,
          std::vector<const nlohmann::json*>& out) {
    if (i == parts.size()) {
        out.push_back(&node);
        return;
    }
    const std::string& part = parts[i];
    if (node.is_array()) {
        if (part == "*") {
            for (const auto& x : node) walk(x, parts, i + 1, out);
            return;
        }
        char* end = nullptr;
        const unsigned long k = std::strtoul(part.c_str(), &end, 10);
        if (end != nullptr && *end == '\0' && k < node.size()) walk(node[k], parts, i + 1, out);
        return;
    }
    if (node.is_object()) {
        if (part == "*") {
            for (const auto& [key, x] : node.items()) walk(x, parts, i + 1, out);
            return;
        }
        const auto it = node.find(part);
        if (it != node.end()) walk(*it, parts, i + 1, out);
    }
}

}  // namespace

std::vector<const nlohmann::json*> SpyPath::values(const nlohmann::json& sample) const {
    std::vector<const nlohmann::json*> out;
    walk(sample, parts_, 0, out);
    return out;
}

nlohmann::json SpyPath::select(const nlohmann::json& sample) const {
    const auto v = values(sample);
    if (wildcard_) {
        nlohmann::json a = nlohmann::json::array();
        for (const auto* x : v) a.push_back(*x);
        return a;
    }
    return v.empty() ? nlohmann::json(nullptr) : *v.front();
}

SpyFilter SpyFilter::parse(const std::string& text) {
    SpyFilter f;
    if (text.empty()) return f;
    static const char* ops[] = {"==", "!=", "<=", ">=", "<", ">"};
    std::size_t at = std::string::npos;
    std::string op;
    for (const char* o : ops) {
        const auto k = text.find(o);
        if (k != std::string::npos &&
            (at == std::string::npos || k < at || (k == at && std::string(o).size() > op.size()))) {
            at = k;
            op = o;
        }
    }
    if (at == std::string::npos)
        throw ConfigError("--filter '" + text + "': expected PATH OP VALUE with OP one of == != < <= > >=");
    auto trim = [](std::string s) {
        while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.erase(s.begin());
        while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
        return s;
    };
    const std::string path = trim(text.substr(0, at));
    std::string value = trim(text.substr(at + op.size()));
    if (path.empty()) throw ConfigError("--filter '" + text + "': no path before " + op);
    if (value.empty()) throw ConfigError("--filter '" + text + "': no value after " + op);
    f.path_ = SpyPath::parse(path);
    f.op_ = op;
    f.any_ = false;
    if (value.size() >= 2 && (value.front() == '"' || value.front() == '\'') && value.back() == value.front()) {
        f.value_ = value.substr(1, value.size() - 2);
    } else if (value == "true" || value == "false") {
        f.value_ = value == "true";
    } else {
        char* end = nullptr;
        const double number = std::strtod(value.c_str(), &end);
        f.value_ = (end != nullptr && *end == '\0') ? nlohmann::json(number) : nlohmann::json(value);
    }
    if (f.value_.is_string() && op != "==" && op != "!=")
        throw ConfigError("--filter '" + text + "': " + op + " compares numbers; '" + value + "' is not one");
    return f;
}

bool SpyFilter::accepts(const nlohmann::json& sample) const {
    if (any_) return true;
    for (const nlohmann::json* v : path_.values(sample)) {
        bool ok = false;
        if (v->is_number() && value_.is_number()) {
            const double a = v->get<double>(), b = value_.get<double>();
            ok = op_ == "=="   ? a == b
                 : op_ == "!=" ? a != b
                 : op_ == "<"  ? a < b
                 : op_ == "<=" ? a <= b
                 : op_ == ">"  ? a > b
                               : a >= b;
        } else if (op_ == "==" || op_ == "!=") {
            const bool equal = *v == value_;
            ok = op_ == "==" ? equal : !equal;
        }
        if (ok) return true;
    }
    return false;
}

}  // namespace navint::tools
