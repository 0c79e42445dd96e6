#pragma once
// The small expression language of `navint spy echo --field/--filter`: a dotted path into a JSON
// sample ("agents.3.speed_mps", "*" for every element of an array: "agents.*.speed_mps") and a
// comparison of what it selects with a value ("agents.*.speed_mps>5", "kind==hiding"): a sample
// passes when any selected value compares true. Bad expressions are ConfigErrors naming the problem.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace navint::tools {

class SpyPath {
public:
    static SpyPath parse(const std::string& text);
    bool empty() const { return parts_.empty(); }
    /// Every value the path reaches (none when it leads nowhere).
    std::vector<const nlohmann::json*> values(const nlohmann::json& sample) const;
    /// The one value, or an array of them where "*" was used; null when it leads nowhere.
    nlohmann::json select(const nlohmann::json& sample) const;

private:
    std::vector<std::string> parts_;
    bool wildcard_ = false;
};

class SpyFilter {
public:
    /// Empty text: accepts everything.
    static SpyFilter parse(const std::string& text);
    bool accepts(const nlohmann::json& sample) const;

private:
    SpyPath path_;
    std::string op_;
    nlohmann::json value_;
    bool any_ = true;
};

}  // namespace navint::tools
