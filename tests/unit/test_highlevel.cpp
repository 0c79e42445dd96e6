// The in-process pipeline (simulator → visibility → recognizer → planner) on the shipped complex
// scenarios: the key intentions and plans the thesis's Tables 4.2 and 5.1 judge, and a benign
// transit whose threat stays low. `navint eval complex|highlevel` print the same figures.

#include "highlevel.hpp"

#include <gtest/gtest.h>

using namespace navint;
using namespace navint::tools;

namespace {

const std::filesystem::path kScenarios(NAVINT_SCENARIOS_DIR);

struct Inputs {
    ModelSet models = load_model_set(kScenarios / "models" / "default.json");
    planner::NetworkSet networks = planner::load_networks(kScenarios / "networks");
};
const Inputs& inputs() {
    static const Inputs in;
    return in;
}

std::vector<PipelineStep> run(const std::string& name) {
    return run_pipeline(load_scenario(kScenarios / (name + ".json")), inputs().models, inputs().networks);
}

}  // namespace

class KeyIntentions : public ::testing::TestWithParam<std::string> {};

// Every key intention right at the end of its interval, recognized early.
TEST_P(KeyIntentions, AreRightAtTheEndAndRecognizedEarly) {
    const Scenario s = load_scenario(kScenarios / (GetParam() + ".json"));
    const ComplexResult r = evaluate_complex(s, run(GetParam()));
    ASSERT_FALSE(r.keys.empty());
    for (const KeyIntention& k : r.keys) {
        EXPECT_TRUE(k.judged.final_right)
            << s.name << ": " << k.label.actor << " " << to_string(k.label.intention) << " " << k.label.target;
        EXPECT_LT(k.judged.early_detection, 25.0)
            << s.name << ": " << k.label.actor << " " << to_string(k.label.intention) << " " << k.label.target;
    }
}

INSTANTIATE_TEST_SUITE_P(Thesis, KeyIntentions,
                         ::testing::Values("hormuz", "san_diego", "hide", "blockade", "hammer_and_anvil"));

TEST(Plans, BlockadeAndHammerAndAnvilAreDetectedInTheirScenarios) {
    const auto blockade = run("blockade");
    const auto hammer = run("hammer_and_anvil");
    const Scenario bs = load_scenario(kScenarios / "blockade.json");
    const Scenario hs = load_scenario(kScenarios / "hammer_and_anvil.json");
    struct Case {
        const Scenario& s;
        const std::vector<PipelineStep>& steps;
        std::string plan;
    };
    for (const Case& c : {Case{bs, blockade, "blockade"}, Case{hs, hammer, "hammer_and_anvil/blockade"},
                          Case{hs, hammer, "hammer_and_anvil"}}) {
        const auto truth = plan_truth(c.s, c.plan, 1);
        ASSERT_TRUE(truth) << c.plan;
        const PlanResult r = evaluate_plan(*truth, c.steps);
        EXPECT_TRUE(r.judged.final_right) << c.plan;
        EXPECT_LT(r.judged.early_detection, 10.0) << c.plan;
        ASSERT_TRUE(r.first_detected_s) << c.plan;
        // Not before it began: before its ships were ordered to it (the labels start a little later).
        const auto ordered_truth = plan_truth(c.s, c.plan, 1, true);
        ASSERT_TRUE(ordered_truth) << c.plan;
        EXPECT_LE(ordered_truth->start_s, truth->start_s) << c.plan;
        EXPECT_GE(*r.first_detected_s, ordered_truth->start_s) << c.plan << " detected before it began";
    }
    // The blockade scenario holds no hammer and anvil.
    for (const PipelineStep& s : blockade) {
        for (const auto& p : s.planner.plans) EXPECT_NE(p.plan, "hammer_and_anvil") << "at " << s.time_s << " s";
    }
}

TEST(Plans, ThreatStaysLowInABenignTransitAndRisesInABlockade) {
    const double transit = peak_threat(run("transit"));
    const double blockade = peak_threat(run("blockade"));
    EXPECT_LT(transit, 1.0);
    EXPECT_GT(blockade, 10.0 * std::max(transit, 1.0));
}

TEST(Plans, HidingIsRaisedInTheHideScenario) {
    const auto steps = run("hide");
    bool hiding = false;
    for (const PipelineStep& s : steps) hiding = hiding || s.hiding.count({1, 4}) != 0;
    EXPECT_TRUE(hiding) << "the go-fast boat never hid from NV Sentinel";
}

TEST(FalseAlarms, UnbackedHostileCallsAndPlansAreCountedAndBackedOnesAreNot) {
    Scenario s = load_scenario(kScenarios / "blockade.json");  // vessel 1; boats 10..13 intercept it
    std::vector<PipelineStep> steps;
    for (int k = 0; k < 200; ++k) {
        PipelineStep step;
        step.time_s = 2.0 * k;
        if (k >= 10 && k < 20) step.recognized.push_back({30, 1, Intention::intercept});    // 20 s, no label
        if (k >= 30 && k < 33) step.recognized.push_back({31, 1, Intention::approach});     // too short
        if (k >= 100 && k < 110) step.recognized.push_back({11, 1, Intention::intercept});  // before its order
        // Ordered to intercept at 250 s, labelled [260, 575]: called from 252 s, backed throughout.
        if (k >= 126 && k < 160) step.recognized.push_back({10, 1, Intention::intercept});
        if (k >= 40 && k < 45) step.planner.plans.push_back({"blockade", 1, {}, 3.0});  // before [300, 632]
        steps.push_back(std::move(step));
    }
    const auto alarms = false_alarms(s, steps);
    ASSERT_EQ(alarms.size(), 3U);
    EXPECT_EQ(alarms[0].what, "intercept");
    EXPECT_EQ(alarms[0].actor, 30U);
    EXPECT_DOUBLE_EQ(alarms[0].start_s, 20.0);
    EXPECT_DOUBLE_EQ(alarms[0].end_s, 38.0);
    EXPECT_EQ(alarms[1].what, "blockade");
    EXPECT_EQ(alarms[1].actor, 0U);
    EXPECT_EQ(alarms[2].what, "intercept");
    EXPECT_EQ(alarms[2].actor, 11U);
    EXPECT_DOUBLE_EQ(alarms[2].start_s, 200.0);
}

TEST(FalseAlarms, AnOrderBacksACallFromTheOrderOn) {
    const Scenario s = load_scenario(kScenarios / "hammer_and_anvil.json");  // 20 ordered to approach 1 at 450 s
    EXPECT_FALSE(ordered(s, 20, 1, Intention::approach, 449.0));
    EXPECT_TRUE(ordered(s, 20, 1, Intention::approach, 450.0));
    EXPECT_TRUE(ordered(s, 20, 1, Intention::approach, 1000.0));  // its last order: in force to the end
    EXPECT_FALSE(ordered(s, 20, 1, Intention::intercept, 500.0));
    EXPECT_FALSE(ordered(s, 20, 2, Intention::approach, 500.0));
    EXPECT_FALSE(ordered(s, 99, 1, Intention::approach, 500.0));  // no such agent
}

TEST(FalseAlarms, NoneInTheBenignTransitAndNoFalsePlanInTheBlockade) {
    EXPECT_TRUE(false_alarms(load_scenario(kScenarios / "transit.json"), run("transit")).empty());
    for (const FalseAlarm& a : false_alarms(load_scenario(kScenarios / "blockade.json"), run("blockade")))
        EXPECT_NE(a.actor, 0U) << "false plan " << a.what << " at " << a.start_s << " s";
}
