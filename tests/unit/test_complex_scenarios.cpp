// The five complex scenarios of the reference thesis: each loads, runs to its end with no ship on
// land, and the behaviours' labels cover the key-intention intervals its story states.

#include "navint/simulator/runner.hpp"

#include <gtest/gtest.h>

#include <set>
#include <sstream>

using namespace navint;

namespace {

class ComplexScenario : public ::testing::TestWithParam<std::string> {};

std::string describe(const std::vector<TruthLabel>& labels) {
    std::ostringstream out;
    for (const TruthLabel& l : labels) {
        out << "  " << l.actor << " " << to_string(l.intention) << " " << l.target << " [" << l.start_s << ", "
            << (l.end_s ? std::to_string(*l.end_s) : std::string("open")) << "]\n";
    }
    return out.str();
}

}  // namespace

TEST_P(ComplexScenario, PlaysItsStory) {
    const Scenario scenario = load_scenario(std::filesystem::path(NAVINT_SCENARIOS_DIR) / (GetParam() + ".json"));
    EXPECT_GE(scenario.agents.size(), 20U) << "fewer than 20 ships";
    ASSERT_FALSE(scenario.truth.empty()) << "no key intentions labelled";
    ASSERT_GT(scenario.duration_s, 0.0);
    sim::Runner runner(scenario);
    std::set<std::uint32_t> aground;
    const auto frames = static_cast<std::uint64_t>(scenario.duration_s * scenario.physics_hz);
    for (std::uint64_t i = 0; i < frames; ++i) {
        runner.step();
        for (const auto& e : runner.world().events()) {
            if (e.kind == sim::EventKind::aground) aground.insert(e.subject);
        }
    }
    for (std::uint32_t id : aground)
        ADD_FAILURE() << "ship " << id << " (" << scenario.find_agent(id)->name << ") ran aground";

    const auto& labels = runner.director().labels();
    for (const TruthLabel& key : scenario.truth) {
        const bool covered = std::any_of(labels.begin(), labels.end(), [&](const TruthLabel& l) {
            const double end = l.end_s.value_or(scenario.duration_s);
            return l.actor == key.actor && l.target == key.target && l.intention == key.intention &&
                   l.start_s <= key.start_s && end >= key.end_s.value_or(scenario.duration_s);
        });
        EXPECT_TRUE(covered) << "key intention " << key.actor << " " << to_string(key.intention) << " " << key.target
                             << " over [" << key.start_s << ", " << key.end_s.value_or(-1) << "] not covered by:\n"
                             << describe(labels);
    }
}

INSTANTIATE_TEST_SUITE_P(Thesis, ComplexScenario,
                         ::testing::Values("hormuz", "san_diego", "hide", "blockade", "hammer_and_anvil"));
