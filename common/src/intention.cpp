#include "navint/common/intention.hpp"

#include <array>
#include <utility>

namespace navint {

namespace {
constexpr std::array<std::pair<Intention, std::string_view>, 9> kNames{{
    {Intention::approach, "approach"},
    {Intention::pass, "pass"},
    {Intention::overtake, "overtake"},
    {Intention::follow, "follow"},
    {Intention::intercept, "intercept"},
    {Intention::hide, "hide"},
    {Intention::group_join, "group_join"},
    {Intention::loiter, "loiter"},
    {Intention::transit, "transit"},
}};
}  // namespace

std::string_view to_string(Intention intention) {
    for (const auto& [i, name] : kNames) {
        if (i == intention) return name;
    }
    return "unknown";
}

std::optional<Intention> intention_from_string(std::string_view name) {
    for (const auto& [i, n] : kNames) {
        if (n == name) return i;
    }
    return std::nullopt;
}

std::string intention_names() {
    std::string names;
    for (const auto& [i, name] : kNames) {
        if (!names.empty()) names += ", ";
        names += name;
    }
    return names;
}

}  // namespace navint
