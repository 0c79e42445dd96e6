#include "generators.hpp"

#include "navint/common/json_reader.hpp"
#include "navint/common/scenario.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>

using namespace navint;
using namespace navint::tools;

TEST(Generators, TrainingAndTestSeedsAreDisjoint) {
    for (std::uint64_t s = kTrainingSeeds.first; s < kTrainingSeeds.first + kTrainingSeeds.count; ++s) {
        EXPECT_FALSE(kTestSeeds.contains(s)) << s;
    }
    EXPECT_EQ(kTrainingSeeds.count, 100U);
    EXPECT_EQ(kTestSeeds.count, 40U);
}

TEST(Generators, SameSeedSameScenarioDifferentSeedDifferent) {
    for (Intention i : generated_intentions()) {
        EXPECT_EQ(generate_scenario(i, 7), generate_scenario(i, 7)) << to_string(i);
        EXPECT_NE(generate_scenario(i, 7).agents[1].start_position, generate_scenario(i, 8).agents[1].start_position);
    }
}

TEST(Generators, EveryScenarioCarriesItsGroundTruthAndCompletes) {
    for (Intention i : generated_intentions()) {
        for (std::uint64_t seed = 1; seed <= 10; ++seed) {
            const Scenario s = generate_scenario(i, seed);
            ASSERT_EQ(s.agents.size(), 2U);
            ASSERT_EQ(s.truth.size(), 1U);
            EXPECT_EQ(s.truth[0].intention, i);
            EXPECT_EQ(s.truth[0].actor, 2U);
            EXPECT_EQ(s.truth[0].target, 1U);
            ASSERT_TRUE(s.truth[0].end_s.has_value());
            if (i != Intention::follow) {
                EXPECT_LT(*s.truth[0].end_s, s.duration_s) << to_string(i) << " seed " << seed << " never completed";
            }
            ASSERT_EQ(s.plans.size(), 1U);
            ASSERT_TRUE(s.plans[0].orders[0].behaviour.has_value());
            EXPECT_EQ(s.plans[0].orders[0].behaviour->kind, i);
        }
    }
}

TEST(Generators, OnlyTheFiveLowLevelIntentions) { EXPECT_THROW(generate_scenario(Intention::hide, 1), ConfigError); }

// The committed sets in scenarios/generated/ are exactly what the generators make now: regenerate
// and compare, so they can never silently go stale.
TEST(Generators, CommittedSetsAreCurrent) {
    const std::filesystem::path root = std::filesystem::path(NAVINT_SCENARIOS_DIR) / "generated";
    const auto tmp = std::filesystem::temp_directory_path() / ("navint_gen_" + std::to_string(::getpid()));
    std::filesystem::create_directories(tmp);
    std::size_t files = 0;
    for (const auto& [set, seeds] : {std::pair{"training", kTrainingSeeds}, std::pair{"test", kTestSeeds}}) {
        for (Intention i : generated_intentions()) {
            for (std::uint64_t seed = seeds.first; seed < seeds.first + seeds.count; ++seed) {
                const auto name = generated_file_name(i, seed);
                const auto committed = root / set / name;
                ASSERT_TRUE(std::filesystem::exists(committed)) << committed << " is missing";
                save_scenario(generate_scenario(i, seed), tmp / name);
                EXPECT_EQ(read_json_file(committed), read_json_file(tmp / name)) << committed << " is stale";
                ++files;
            }
        }
    }
    std::filesystem::remove_all(tmp);
    EXPECT_EQ(files, generated_intentions().size() * (kTrainingSeeds.count + kTestSeeds.count));
}
