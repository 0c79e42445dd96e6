// `navint run --report`: the recorder turns the samples heard on the wire into the steps the
// evaluation judges, and the report's figures (map, per-pair timeline) draw what they are given.

#include "report.hpp"
#include "run_report.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace navint;
using namespace navint::tools;

namespace {

// A naval vessel (1) and two boats (2, 3); the truth says 2 follows 3 over [10, 40] s.
Scenario small_scenario(double duration_s = 100.0) {
    Scenario s;
    s.name = "small";
    s.duration_s = duration_s;
    s.bounds_min = {0.0, 0.0};
    s.bounds_max = {1000.0, 1000.0};
    s.land.push_back({"rock", {{100, 100}, {200, 100}, {150, 200}}});
    for (std::uint32_t id : {1U, 2U, 3U}) {
        AgentSpec a;
        a.id = id;
        a.name = "ship " + std::to_string(id);
        a.agent_class = id == 1 ? AgentClass::navy : AgentClass::small_boat;
        s.agents.push_back(a);
    }
    TruthLabel l;
    l.actor = 2;
    l.target = 3;
    l.intention = Intention::follow;
    l.start_s = 10.0;
    l.end_s = 40.0;
    s.truth.push_back(l);
    return s;
}

msg::PairIntent pair(std::uint32_t actor, std::uint32_t target, msg::Intention i) {
    msg::PairIntent p;
    p.actor(actor);
    p.target(target);
    p.intention(i);
    return p;
}

msg::LowLevelIntents intents(std::uint64_t frame, double t, std::vector<msg::PairIntent> pairs) {
    msg::LowLevelIntents m;
    m.frame(frame);
    m.sim_time_s(t);
    m.pairs(std::move(pairs));
    return m;
}

msg::HighLevelIntents high(std::uint64_t frame, double t, float threat, bool plan) {
    msg::HighLevelIntents h;
    h.frame(frame);
    h.sim_time_s(t);
    msg::ThreatLevel level;
    level.vessel(1);
    level.level(threat);
    h.threats().push_back(level);
    if (plan) {
        msg::DetectedPlan p;
        p.plan("blockade");
        p.target(1);
        p.members({2, 3});
        h.plans().push_back(p);
    }
    return h;
}

msg::WorldState state(std::uint64_t frame, double t) {
    msg::WorldState s;
    s.frame(frame);
    s.sim_time_s(t);
    for (std::uint32_t id : {1U, 2U, 3U}) {
        msg::AgentState a;
        a.id(id);
        a.x_m(100.0 * id);
        a.y_m(500.0);
        s.agents().push_back(a);
    }
    return s;
}

msg::Alert hiding(double t, bool active) {
    msg::Alert a;
    a.kind(msg::ALERT_HIDING);
    a.sim_time_s(t);
    a.active(active);
    a.subject(2);  // the ship
    a.other(1);    // the vessel
    return a;
}

std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

}  // namespace

TEST(RunRecorder, KeepsLabelledPairsAndPairsTowardNavalVesselsWithTheLatestPlannerOutput) {
    RunRecorder r(small_scenario(), {});
    r.on_intents(intents(30, 1.0,
                         {pair(2, 1, msg::INTENT_APPROACH), pair(2, 3, msg::INTENT_FOLLOW),
                          pair(3, 2, msg::INTENT_PASS), pair(3, 1, msg::INTENT_NONE)}));
    r.on_high(high(30, 1.0, 2.5F, false));
    r.on_alert(hiding(1.5, true));
    r.on_intents(intents(60, 2.0, {pair(2, 1, msg::INTENT_INTERCEPT)}));
    r.on_alert(hiding(2.5, false));
    r.on_intents(intents(90, 3.0, {}));
    r.on_high(high(90, 3.0, 4.0F, true));

    const auto steps = r.steps();
    ASSERT_EQ(steps.size(), 3U);
    // 3 → 2 is neither labelled nor toward a naval vessel; INTENT_NONE is no intention.
    ASSERT_EQ(steps[0].recognized.size(), 2U);
    EXPECT_EQ(steps[0].recognized[0].intention, Intention::approach);
    EXPECT_EQ(steps[0].recognized[1].intention, Intention::follow);
    // Frame 60 had no planner sample: frame 30's holds.
    ASSERT_EQ(steps[1].planner.threats.size(), 1U);
    EXPECT_FLOAT_EQ(static_cast<float>(steps[1].planner.threats[0].level), 2.5F);
    EXPECT_TRUE(steps[1].planner.plans.empty());
    EXPECT_EQ(steps[2].planner.plans.size(), 1U);
    // Hiding in force from 1.5 s to 2.5 s: at the step of 2 s only.
    EXPECT_TRUE(steps[0].hiding.empty());
    EXPECT_EQ(steps[1].hiding.count({1U, 2U}), 1U);
    EXPECT_TRUE(steps[2].hiding.empty());
}

TEST(RunRecorder, MergesTheShardsOfAFrame) {
    RunRecorder r(small_scenario(), {});
    auto a = intents(30, 1.0, {pair(2, 1, msg::INTENT_APPROACH)});
    a.shard(0);
    auto b = intents(30, 1.0, {pair(3, 1, msg::INTENT_INTERCEPT)});
    b.shard(1);
    r.on_intents(a);
    r.on_intents(b);
    const auto steps = r.steps();
    ASSERT_EQ(steps.size(), 1U);
    EXPECT_EQ(steps[0].recognized.size(), 2U);
}

TEST(RunRecorder, DrawsTheChosenMomentsThePlansFirstDetectionAndTheEnd) {
    RunRecorder r(small_scenario(100.0), {20.0, 60.0});
    for (int k = 0; k <= 90; ++k) {
        const double t = k;
        r.on_state(state(static_cast<std::uint64_t>(k), t));
        if (k % 2 == 0) {
            r.on_intents(intents(static_cast<std::uint64_t>(k), t,
                                 {pair(2, 3, k >= 12 && k <= 40 ? msg::INTENT_FOLLOW : msg::INTENT_PASS)}));
            r.on_high(high(static_cast<std::uint64_t>(k), t, 1.0F, k >= 70));
        }
    }
    const auto path = std::filesystem::temp_directory_path() / "navint_test_run_report.html";
    r.write(path.string(), planner::NetworkSet{});
    const std::string html = slurp(path);
    std::filesystem::remove(path);
    EXPECT_NE(html.find("t = 20 s: chosen moment"), std::string::npos);
    EXPECT_NE(html.find("t = 60 s: chosen moment"), std::string::npos);
    EXPECT_NE(html.find("t = 71 s: a plan first detected"), std::string::npos);
    EXPECT_NE(html.find("t = 90 s: end of the run"), std::string::npos);
    // The follow label was right at its end; the plan has no truth behind it.
    EXPECT_NE(html.find("<td>ship 2 (2)</td><td>follow</td><td>ship 3 (3)</td><td>10 – 40</td><td>right</td>"),
              std::string::npos);
    EXPECT_NE(html.find("<td>not in the truth</td><td>70</td><td>false alarm</td>"), std::string::npos);
    EXPECT_EQ(html.find("src="), std::string::npos);  // nothing fetched
}

TEST(PairTimelines, MergesARunOfTheSameIntentionIntoOneSpan) {
    const Scenario s = small_scenario();
    std::vector<PipelineStep> steps(6);
    for (std::size_t k = 0; k < steps.size(); ++k) {
        steps[k].time_s = 10.0 * static_cast<double>(k);
        const Intention i = k < 3 ? Intention::pass : Intention::follow;
        steps[k].recognized.push_back({2, 3, i});
    }
    const auto rows = pair_timelines(s, steps, {{3, 1}, {2, 3}});
    ASSERT_EQ(rows.size(), 2U);  // the labelled pair once, and 3 → 1
    ASSERT_EQ(rows[0].recognized.size(), 2U);
    EXPECT_EQ(rows[0].recognized[0].intention, Intention::pass);
    EXPECT_DOUBLE_EQ(rows[0].recognized[0].start_s, 0.0);
    EXPECT_DOUBLE_EQ(rows[0].recognized[0].end_s, 30.0);
    EXPECT_EQ(rows[0].recognized[1].intention, Intention::follow);
    EXPECT_DOUBLE_EQ(rows[0].recognized[1].end_s, 50.0);
    ASSERT_EQ(rows[0].truth.size(), 1U);
    EXPECT_TRUE(rows[1].recognized.empty());
}

TEST(MapSvg, DrawsLandShipsArrowsAndPlans) {
    const Scenario s = small_scenario();
    MapMoment m;
    m.time_s = 42.0;
    for (std::uint32_t id : {1U, 2U, 3U}) m.ships.push_back({id, 300.0 * id, 500.0, 0.0});
    m.intentions.push_back({2, 1, Intention::intercept});
    m.intentions.push_back({4, 1, Intention::approach});  // ship 4 is not in the scene: not drawn
    m.plans.push_back({"blockade", 1, {2, 3}, 3.0});
    m.threats.push_back({1, 7.25});
    const std::string svg = map_svg(s, m);
    auto count = [&](const std::string& what) {
        std::size_t n = 0;
        for (auto at = svg.find(what); at != std::string::npos; at = svg.find(what, at + 1)) ++n;
        return n;
    };
    EXPECT_EQ(count("<polygon"), 4U);  // the rock and three ships
    EXPECT_EQ(count("<line"), 1U);
    EXPECT_NE(svg.find("blockade against 1 (2, 3)"), std::string::npos);
    EXPECT_NE(svg.find("threat 7.2"), std::string::npos);
    EXPECT_NE(svg.find("t = 42 s"), std::string::npos);
}
