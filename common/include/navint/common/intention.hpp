#pragma once
// The intentions navint recognizes and the ground-truth labels that behaviours emit while they run.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace navint {

/// Low-level intentions of an actor toward a target (the thesis's five), and the behaviours whose
/// labels the plan recognizer uses (hide, group join) or that carry no intention toward anyone.
enum class Intention : std::uint8_t { approach, pass, overtake, follow, intercept, hide, group_join, loiter, transit };

inline constexpr int kLowLevelIntentionCount = 5;  // approach .. intercept: one HMM each

std::string_view to_string(Intention intention);
std::optional<Intention> intention_from_string(std::string_view name);
/// Every accepted name, comma separated (for error messages).
std::string intention_names();
/// Whether this is one of the five intentions the low-level recognizer has a model for.
constexpr bool is_low_level(Intention i) { return static_cast<int>(i) < kLowLevelIntentionCount; }

/// Ground truth: `actor` acts out `intention` toward `target` from `start_s` to `end_s`.
struct TruthLabel {
    std::uint32_t actor = 0;
    std::uint32_t target = 0;  // 0: no target (loiter, transit)
    Intention intention = Intention::transit;
    double start_s = 0.0;
    std::optional<double> end_s;  // open while the behaviour runs

    friend bool operator==(const TruthLabel&, const TruthLabel&) = default;
};

}  // namespace navint
