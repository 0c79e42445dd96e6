#pragma once
// Randomized two-ship scenarios with ground truth, for training and testing the recognizers.
// The seed ranges of the training and test sets are fixed here, and nowhere else.

#include "navint/common/intention.hpp"
#include "navint/common/scenario.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace navint::tools {

struct SeedRange {
    std::uint64_t first = 0;
    std::uint64_t count = 0;
    constexpr bool contains(std::uint64_t seed) const { return seed >= first && seed < first + count; }
};

/// 100 scenarios per intention to train on (the thesis used 20: too few to see every geometry of
/// 864 symbols, e.g. head-on approaches), 40 to test on (the thesis's size), disjoint.
inline constexpr SeedRange kTrainingSeeds{1, 100};
inline constexpr SeedRange kTestSeeds{100001, 40};
/// Background pairs for the "none" model (generated in-process by `navint train`): 100, since 20 left
/// crossing traffic in the harbour called an intercept twice as often.
inline constexpr SeedRange kBackgroundSeeds{200001, 400};

/// The five intentions the generators know (the low-level ones).
std::vector<Intention> generated_intentions();

/// A two-ship scenario: a target (id 1) steaming straight at constant speed and an actor (id 2)
/// acting out `intention` toward it, with randomized distance, bearing, speeds and offsets (ranges in
/// scenarios/README.md). Runs it once in-process to set the duration and record the ground-truth
/// label in `truth`. The same intention and seed always give the same scenario, bit for bit.
Scenario generate_scenario(Intention intention, std::uint64_t seed);

/// Two ships within 1.5–5 km of each other going about their own business (straight courses at
/// their own speeds, a random turn or two): no intention toward each other. The ground truth is a
/// `transit` label for ship 2 (no target) over the whole scenario.
Scenario generate_background(std::uint64_t seed);

/// File name of a generated scenario: "<intention>_<seed, 6 digits>.json".
std::string generated_file_name(Intention intention, std::uint64_t seed);

}  // namespace navint::tools
