// The whole planner step (planner.hpp) on hand-made frames: hiding from views, groups, law
// violations, plan detection with members and edge-triggered alerts, the ordered hammer and anvil,
// the threat level; and the shipped networks directory.

#include "navint/common/error.hpp"
#include "navint/planner/planner.hpp"
#include "test_ships.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>

#include <unistd.h>

using namespace navint;
using namespace navint::planner;

namespace {

const std::filesystem::path kNetworks = std::filesystem::path(NAVINT_SCENARIOS_DIR) / "networks";

using test_support::test_ship;

/// Vessel 1 (navy) at the origin heading north; ships 2..13 (small boats) 2 km ahead of it.
struct Harness {
    Harness() : planner_(load_networks(kNetworks)) {
        std::vector<AgentSpec> agents{test_ship(1, AgentClass::navy)};
        for (std::uint32_t id = 2; id <= 13; ++id) agents.push_back(test_ship(id, AgentClass::small_boat));
        planner_.set_agents(agents);
    }

    PlannerFrame frame(std::vector<Recognized> recognized = {}) {
        PlannerFrame f;
        f.frame = ++frame_;
        f.sim_time_s = 2.0 * static_cast<double>(frame_);
        f.poses[1] = {{0.0, 0.0}, 0.0};
        for (std::uint32_t id = 2; id <= 13; ++id) f.poses[id] = {{100.0 * id, 2000.0}, 0.0};  // ahead
        f.recognized = std::move(recognized);
        return f;
    }

    static double threat(const PlannerOutput& out, std::uint32_t vessel = 1) {
        for (const auto& t : out.threats) {
            if (t.vessel == vessel) return t.level;
        }
        return -1.0;
    }
    static const PlanDetection* plan(const PlannerOutput& out, const std::string& name) {
        const auto it =
            std::find_if(out.plans.begin(), out.plans.end(), [&](const PlanDetection& p) { return p.plan == name; });
        return it == out.plans.end() ? nullptr : &*it;
    }
    static std::size_t alerts(const PlannerOutput& out, PlannerAlert::Kind kind, bool active) {
        return static_cast<std::size_t>(std::count_if(
            out.alerts.begin(), out.alerts.end(), [&](const auto& a) { return a.kind == kind && a.active == active; }));
    }

    Planner planner_;
    std::uint64_t frame_ = 0;
};

class PlannerTest : public ::testing::Test, public Harness {};

std::vector<Recognized> intercepts(std::initializer_list<std::uint32_t> actors, std::uint32_t target = 1) {
    std::vector<Recognized> out;
    for (std::uint32_t a : actors) out.push_back({a, target, Intention::intercept});
    return out;
}

}  // namespace

TEST(PlannerNetworks, TheShippedDirectoryHasThePlansAndOneThreatNetwork) {
    const NetworkSet set = load_networks(kNetworks);
    ASSERT_TRUE(set.threat.has_value());
    std::vector<std::string> names;
    for (const auto& p : set.plans) names.push_back(p.name);
    EXPECT_EQ(names, (std::vector<std::string>{"blockade", "hammer_and_anvil"}));
}

TEST(PlannerNetworks, ADirectoryWithoutNetworksOrWithTwoThreatNetworksIsRefused) {
    const auto dir = std::filesystem::temp_directory_path() / ("navint_networks_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    EXPECT_THROW(load_networks(dir), FileError);
    EXPECT_THROW(load_networks(dir / "missing"), FileError);
    for (const char* name : {"a.json", "b.json"}) {
        std::ofstream(dir / name) << R"({"navint_network": 1, "name": "t", "hostile": [{"evidence": "intercept"}]})";
    }
    try {
        load_networks(dir);
        ADD_FAILURE() << "two threat networks accepted";
    } catch (const FileError& e) {
        EXPECT_NE(std::string(e.what()).find("b.json"), std::string::npos) << e.what();
    }
    std::filesystem::remove_all(dir);
}

TEST_F(PlannerTest, OnlyNavalVesselsGetNetworkInstances) {
    EXPECT_EQ(planner_.vessels(), (std::vector<std::uint32_t>{1}));
    const auto& out = planner_.step(frame());
    EXPECT_EQ(out.threats.size(), 1U);
    EXPECT_DOUBLE_EQ(threat(out), 0.0);
    EXPECT_TRUE(out.plans.empty());
    EXPECT_FALSE(out.nodes.empty());
    for (const auto& n : out.nodes) EXPECT_EQ(n.target, 1U);
}

TEST_F(PlannerTest, NodeLevelsNameTheVesselsOfTheLatestAgents) {
    const std::vector<NodeLevel> first = planner_.step(frame()).nodes;
    // As many vessels, another one: the levels keep their places and take the new vessel's name.
    std::vector<AgentSpec> agents{test_ship(1, AgentClass::small_boat), test_ship(2, AgentClass::navy)};
    planner_.set_agents(agents);
    const auto& out = planner_.step(frame());
    ASSERT_EQ(out.nodes.size(), first.size());
    for (std::size_t i = 0; i < out.nodes.size(); ++i) {
        EXPECT_EQ(out.nodes[i].target, 2U);
        EXPECT_EQ(out.nodes[i].node, first[i].node);
    }
    EXPECT_EQ(out.threats.at(0).vessel, 2U);
}

TEST_F(PlannerTest, ThreeInterceptsMakeABlockadeWithItsMembersAndOneAlertEachWay) {
    std::size_t detected_at = 0, started = 0, ended = 0;
    for (int k = 0; k < 10; ++k) {
        const auto& out = planner_.step(frame(intercepts({10, 11, 12})));
        started += alerts(out, PlannerAlert::Kind::plan_detected, true);
        if (plan(out, "blockade") != nullptr && detected_at == 0) {
            detected_at = static_cast<std::size_t>(k) + 1;
            EXPECT_EQ(plan(out, "blockade")->members, (std::vector<std::uint32_t>{10, 11, 12}));
            EXPECT_EQ(plan(out, "blockade")->target, 1U);
        }
    }
    ASSERT_GT(detected_at, 0U) << "no blockade after 10 frames of three intercepts";
    // The shipped network counts an intercept from its fourth frame in a row (min_steps 4).
    EXPECT_GE(detected_at, 4U) << "the blockade counted intercepts younger than four frames";
    EXPECT_LE(detected_at, 5U) << "the blockade network takes too long";
    // Two detections: "blockade" and the first step of hammer and anvil; no hammer without the hammer.
    EXPECT_EQ(started, 2U);
    for (int k = 0; k < 120; ++k) ended += alerts(planner_.step(frame()), PlannerAlert::Kind::plan_detected, false);
    EXPECT_EQ(ended, 2U) << "the plans never ended once the intercepts stopped";
    EXPECT_TRUE(planner_.latest().plans.empty());
}

TEST_F(PlannerTest, AShipStaysAPlanMemberForTheMemberMemoryAfterItsLastEvidence) {
    // Ships 10-12 hold the blockade throughout; ship 13 intercepts with them for the first four
    // frames only (2 s apart; the shipped network counts an intercept from its fourth frame in a
    // row). It stays a member while its last evidence is at most 60 s old
    // (PlannerOptions::member_memory_s), and no longer after; ship 12 feeds again only now and then.
    std::vector<std::vector<std::uint32_t>> members;  // per frame, while detected
    for (int k = 1; k <= 40; ++k) {
        const bool twelve = k % 10 >= 1 && k % 10 <= 4;
        std::vector<Recognized> r = intercepts({10, 11});
        if (twelve) r.push_back({12, 1, Intention::intercept});
        if (k <= 4) r.push_back({13, 1, Intention::intercept});
        // Ship 12's gaps leave two intercepts: the blockade's node holds by its decay meanwhile.
        if (!twelve) r.push_back({9, 1, Intention::intercept});
        const auto& out = planner_.step(frame(std::move(r)));
        const PlanDetection* p = plan(out, "blockade");
        members.push_back(p != nullptr ? p->members : std::vector<std::uint32_t>{});
    }
    // Frame k is at 2k s; ship 13's last evidence at frame 4 (8 s): a member up to 68 s (frame 34).
    EXPECT_EQ(members[33], (std::vector<std::uint32_t>{9, 10, 11, 12, 13}));
    EXPECT_EQ(members[34], (std::vector<std::uint32_t>{9, 10, 11, 12}));
    EXPECT_EQ(members[39], (std::vector<std::uint32_t>{9, 10, 11, 12}));
}

TEST_F(PlannerTest, TwoInterceptsAreNoBlockade) {
    for (int k = 0; k < 30; ++k) EXPECT_TRUE(planner_.step(frame(intercepts({10, 11}))).plans.empty());
}

TEST_F(PlannerTest, HammerAndAnvilNeedsTheBlockadeBeforeTheApproachFromAstern) {
    auto with_approach = [this](std::vector<Recognized> r, bool astern) {
        PlannerFrame f = frame(std::move(r));
        f.poses[13] = {{0.0, astern ? -1500.0 : 1500.0}, 0.0};
        f.recognized.push_back({13, 1, Intention::approach});
        return f;
    };
    // The approach from astern alone, for long: no hammer and anvil.
    for (int k = 0; k < 20; ++k) EXPECT_EQ(plan(planner_.step(with_approach({}, true)), "hammer_and_anvil"), nullptr);
    // Then the blockade forms while the approach goes on: still none until the approach fires after it.
    bool found = false;
    for (int k = 0; k < 20 && !found; ++k) {
        found = plan(planner_.step(with_approach(intercepts({10, 11, 12}), true)), "hammer_and_anvil") != nullptr;
    }
    EXPECT_TRUE(found) << "blockade then approach from astern is hammer and anvil";
}

TEST_F(PlannerTest, AnApproachFromAheadIsNoHammer) {
    for (int k = 0; k < 30; ++k) {
        PlannerFrame f = frame(intercepts({10, 11, 12}));
        f.recognized.push_back({13, 1, Intention::approach});  // ship 13 is ahead (y = 2000)
        EXPECT_EQ(plan(planner_.step(f), "hammer_and_anvil"), nullptr);
    }
}

TEST_F(PlannerTest, HidingStartsWhenTheProjectionIsInViewAndEndsWhenSeenAgain) {
    PlannerFrame seen = frame();
    seen.views = std::vector<VesselView>{{1, {2}, {}}};
    EXPECT_TRUE(planner_.step(seen).alerts.empty());
    const double calm = threat(planner_.latest());

    PlannerFrame hidden = frame();
    hidden.views = std::vector<VesselView>{{1, {}, {{2, {200.0, 2000.0}, true}}}};
    const auto& out = planner_.step(hidden);
    ASSERT_EQ(alerts(out, PlannerAlert::Kind::hiding, true), 1U);
    EXPECT_EQ(out.alerts.front().subject, 2U);
    EXPECT_EQ(out.alerts.front().other, 1U);
    EXPECT_GT(threat(out), calm + 1.0) << "hiding must make the threat level jump";

    // Lost from the views altogether (the visibility service forgot it): still hiding.
    PlannerFrame forgotten = frame();
    forgotten.views = std::vector<VesselView>{{1, {}, {}}};
    EXPECT_EQ(alerts(planner_.step(forgotten), PlannerAlert::Kind::hiding, false), 0U);

    PlannerFrame again = frame();
    again.views = std::vector<VesselView>{{1, {2}, {}}};
    EXPECT_EQ(alerts(planner_.step(again), PlannerAlert::Kind::hiding, false), 1U);
}

TEST_F(PlannerTest, HidingFromAShipThatIsNotNavalIsNoConcern) {
    PlannerFrame f = frame();
    f.views = std::vector<VesselView>{{5, {}, {{2, {200.0, 2000.0}, true}}}};  // ship 5 is a small boat
    EXPECT_TRUE(planner_.step(f).alerts.empty());
}

TEST_F(PlannerTest, AGroupFormsAndBreaksUpFromFollows) {
    const std::vector<Recognized> follows{{3, 2, Intention::follow}, {4, 3, Intention::follow}};
    const auto& formed = planner_.step(frame(follows));
    ASSERT_EQ(alerts(formed, PlannerAlert::Kind::group_formed, true), 1U);
    EXPECT_EQ(formed.alerts.front().members, (std::vector<std::uint32_t>{2, 3, 4}));
    EXPECT_TRUE(planner_.step(frame(follows)).alerts.empty()) << "the same group is no news";
    const auto& broken = planner_.step(frame({{3, 2, Intention::follow}}));
    EXPECT_EQ(alerts(broken, PlannerAlert::Kind::group_broken, false), 1U);
}

TEST_F(PlannerTest, AGroupAlertNamesTwelveShipsInItsTextAndKeepsEveryMember) {
    std::vector<Recognized> follows;
    for (std::uint32_t id = 2; id <= 13; ++id) follows.push_back({id, id - 1, Intention::follow});  // 1 ← 2 ← … ← 13
    const auto& formed = planner_.step(frame(follows));
    ASSERT_EQ(alerts(formed, PlannerAlert::Kind::group_formed, true), 1U);
    const PlannerAlert& a = formed.alerts.front();
    EXPECT_EQ(a.members.size(), 13U);
    EXPECT_EQ(a.text,
              "group formed: 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12 and 1 more "
              "(joined: 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12 and 1 more)");
}

TEST_F(PlannerTest, ThreatRisesWithHostileIntentionsAndLawViolations) {
    Harness one, three, violation;
    double t1 = 0, t3 = 0, tv = 0;
    for (int k = 0; k < 10; ++k) {
        t1 = threat(one.planner_.step(one.frame(intercepts({10}))));
        t3 = threat(three.planner_.step(three.frame(intercepts({10, 11, 12}))));
        PlannerFrame f = violation.frame();
        f.violations.push_back({"restricted_zone", 5, 1});
        tv = threat(violation.planner_.step(f));
    }
    EXPECT_GT(t1, 0.0);
    EXPECT_GT(t3, t1) << "three intercepting ships are more threat than one";
    EXPECT_GT(tv, 0.0) << "a ship in the restricted zone is a threat";
    // And it decays once the evidence stops.
    for (int k = 0; k < 60; ++k) t3 = threat(three.planner_.step(three.frame()));
    EXPECT_LT(t3, 0.01);
}

TEST_F(PlannerTest, IntentionsTowardOtherShipsDoNotFeedTheVessel) {
    for (int k = 0; k < 10; ++k) planner_.step(frame(intercepts({10, 11, 12}, 5)));
    EXPECT_DOUBLE_EQ(threat(planner_.latest()), 0.0);
    EXPECT_TRUE(planner_.latest().plans.empty());
}

TEST(PlannerEvidence, AnInputMaySayHowLongAnIntentionMustHold) {
    NetworkSpec spec = network_from_json(nlohmann::json::parse(R"({"navint_network": 1, "name": "held", "nodes": [
            {"id": "i", "input": {"evidence": "intercept", "min_steps": 3}, "fire": 0.5}], "links": []})"),
                                         "inline");
    NetworkSet set;
    set.plans.push_back(std::move(spec));
    Planner planner(std::move(set));
    planner.set_agents(std::vector<AgentSpec>{test_ship(1, AgentClass::navy), test_ship(2, AgentClass::small_boat)});
    std::vector<double> activation;
    for (int k = 0; k < 4; ++k) {
        PlannerFrame f;
        f.frame = static_cast<std::uint64_t>(k);
        f.recognized = {{2, 1, Intention::intercept}};
        activation.push_back(planner.step(f).nodes.at(0).activation);
    }
    EXPECT_EQ(activation[0], 0.0);
    EXPECT_EQ(activation[1], 0.0);
    EXPECT_GT(activation[2], 0.0) << "held three frames: counts";
    // A break restarts the count.
    PlannerFrame gap;
    planner.step(gap);
    PlannerFrame again;
    again.recognized = {{2, 1, Intention::intercept}};
    const double before = planner.latest().nodes.at(0).activation;
    EXPECT_LT(planner.step(again).nodes.at(0).activation, before) << "one frame after a break does not count";
}

TEST(PlannerGroups, AGroupIsEvidenceForTheVesselsWithinTheRadiusOfAMemberOnly) {
    // A threat network of group formation alone; vessels 1 (origin), 2 (4.9 km east of member 11),
    // 3 (5.1 km north of it) and 4 (40 km off); the group 10 → 11 forms 1 km east of vessel 1.
    const auto dir = std::filesystem::temp_directory_path() / ("navint_group_networks_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "threat.json")
        << R"({"navint_network": 1, "name": "threat", "hostile": [{"evidence": "group_formed"}]})";
    Planner planner(load_networks(dir));
    std::filesystem::remove_all(dir);
    std::vector<AgentSpec> agents;
    for (std::uint32_t id = 1; id <= 4; ++id) agents.push_back(test_ship(id, AgentClass::navy));
    for (std::uint32_t id = 10; id <= 11; ++id) agents.push_back(test_ship(id, AgentClass::small_boat));
    planner.set_agents(agents);
    PlannerFrame f;
    f.frame = 1;
    f.sim_time_s = 2.0;
    f.poses[1] = {{0.0, 0.0}, 0.0};
    f.poses[2] = {{6400.0, 0.0}, 0.0};
    f.poses[3] = {{1500.0, 5100.0}, 0.0};
    f.poses[4] = {{40000.0, 0.0}, 0.0};
    f.poses[10] = {{1000.0, 0.0}, 0.0};
    f.poses[11] = {{1500.0, 0.0}, 0.0};
    f.recognized = {{10, 11, Intention::follow}};
    const auto& out = planner.step(f);
    std::map<std::uint32_t, double> level;
    for (const auto& t : out.threats) level[t.vessel] = t.level;
    EXPECT_GT(level[1], 0.0);
    EXPECT_GT(level[2], 0.0) << "4.9 km from member 11";
    EXPECT_DOUBLE_EQ(level[3], 0.0) << "5.1 km from the nearest member";
    EXPECT_DOUBLE_EQ(level[4], 0.0);
}

TEST(PlannerThreads, ManyVesselsGiveTheSameOutputOnOneThreadAndOnFour) {
    // 80 naval vessels (over kParallelVessels) and 320 boats; each frame the boats intercept,
    // approach from astern and follow one another in a pattern that shifts every few frames, so
    // plans are detected and lost, groups form and break, and members come and go.
    constexpr std::uint32_t kVessels = 80, kBoats = 320;
    static_assert(kVessels >= kParallelVessels);
    std::vector<AgentSpec> agents;
    for (std::uint32_t v = 1; v <= kVessels; ++v) agents.push_back(test_ship(v, AgentClass::navy));
    for (std::uint32_t b = 0; b < kBoats; ++b) agents.push_back(test_ship(1000 + b, AgentClass::small_boat));
    const NetworkSet networks = load_networks(kNetworks);
    PlannerOptions one, four;
    one.threads = 1;
    four.threads = 4;
    Planner serial(networks, one), parallel(networks, four);
    EXPECT_EQ(serial.threads(), 1);
    EXPECT_EQ(parallel.threads(), 4);
    serial.set_agents(agents);
    parallel.set_agents(agents);
    std::size_t plans = 0, plan_alerts = 0, group_alerts = 0;
    for (std::uint64_t k = 1; k <= 90; ++k) {
        PlannerFrame f;
        f.frame = k;
        f.sim_time_s = 2.0 * static_cast<double>(k);
        for (std::uint32_t v = 1; v <= kVessels; ++v) f.poses[v] = {{10000.0 * v, 0.0}, 0.0};
        const std::uint64_t phase = k / 7;
        for (std::uint32_t b = 0; b < kBoats; ++b) {
            const std::uint32_t vessel = 1 + (b + static_cast<std::uint32_t>(phase)) % kVessels;
            const bool astern = b % 4 == 3;
            f.poses[1000 + b] = {{10000.0 * vessel + b % 7, astern ? -1500.0 : 1500.0}, 0.0};
            if ((b + phase) % 5 != 0) {
                f.recognized.push_back({1000 + b, vessel, astern ? Intention::approach : Intention::intercept});
            }
            if ((b + k) % 3 == 0) f.recognized.push_back({1000 + b, 1000 + (b + 1) % kBoats, Intention::follow});
        }
        const PlannerOutput& a = serial.step(f);
        const PlannerOutput& b = parallel.step(f);
        ASSERT_EQ(a.nodes.size(), b.nodes.size());
        for (std::size_t i = 0; i < a.nodes.size(); ++i) {
            ASSERT_EQ(a.nodes[i].node, b.nodes[i].node) << "frame " << k << ", node level " << i;
            ASSERT_EQ(a.nodes[i].target, b.nodes[i].target);
            ASSERT_EQ(a.nodes[i].activation, b.nodes[i].activation);
        }
        ASSERT_EQ(a.threats.size(), b.threats.size());
        for (std::size_t i = 0; i < a.threats.size(); ++i) {
            ASSERT_EQ(a.threats[i].vessel, b.threats[i].vessel);
            ASSERT_EQ(a.threats[i].level, b.threats[i].level);
        }
        ASSERT_EQ(a.plans.size(), b.plans.size()) << "frame " << k;
        for (std::size_t i = 0; i < a.plans.size(); ++i) {
            ASSERT_EQ(a.plans[i].plan, b.plans[i].plan);
            ASSERT_EQ(a.plans[i].target, b.plans[i].target);
            ASSERT_EQ(a.plans[i].members, b.plans[i].members);
            ASSERT_EQ(a.plans[i].activation, b.plans[i].activation);
        }
        ASSERT_EQ(a.alerts.size(), b.alerts.size()) << "frame " << k;
        for (std::size_t i = 0; i < a.alerts.size(); ++i) {
            ASSERT_EQ(a.alerts[i].text, b.alerts[i].text) << "frame " << k << ", alert " << i;
            ASSERT_EQ(a.alerts[i].members, b.alerts[i].members);
            ASSERT_EQ(a.alerts[i].active, b.alerts[i].active);
            plan_alerts += a.alerts[i].kind == PlannerAlert::Kind::plan_detected ? 1 : 0;
            group_alerts += a.alerts[i].kind == PlannerAlert::Kind::group_formed ? 1 : 0;
        }
        plans += a.plans.size();
    }
    // The comparison saw every kind of output.
    EXPECT_GT(plans, 0U);
    EXPECT_GT(plan_alerts, kVessels) << "plans were not detected and lost at many vessels";
    EXPECT_GT(group_alerts, 0U);
}

TEST(PoseBook, AFramesPosesAreItsShipsAtTheirLastEntryWhateverTheFrameBefore) {
    struct Ship {
        std::uint32_t id;
        double x;
    };
    const auto id = [](const Ship& s) { return s.id; };
    const auto pose = [](const Ship& s) { return Pose{{s.x, 0.0}, 0.0, 1.0}; };
    const auto xs = [](const Poses& p) {
        std::map<std::uint32_t, double> out;
        for (const auto& [ship, at] : p) out[ship] = at.position.x_m;
        return out;
    };
    using Xs = std::map<std::uint32_t, double>;
    PoseBook book;
    Poses p = book.write(std::vector<Ship>{{1, 10}, {2, 20}, {3, 30}}, id, pose);
    EXPECT_EQ(xs(p), (Xs{{1, 10}, {2, 20}, {3, 30}}));
    const Pose* first = &p.at(1);
    book.keep(std::move(p));
    p = book.write(std::vector<Ship>{{1, 11}, {2, 21}, {3, 31}}, id, pose);
    EXPECT_EQ(xs(p), (Xs{{1, 11}, {2, 21}, {3, 31}}));
    EXPECT_EQ(&p.at(1), first) << "the same ships in the same order: written over in place";
    book.keep(std::move(p));
    p = book.write(std::vector<Ship>{{1, 12}, {3, 32}}, id, pose);
    EXPECT_EQ(xs(p), (Xs{{1, 12}, {3, 32}})) << "a ship gone is gone";
    book.keep(std::move(p));
    p = book.write(std::vector<Ship>{{3, 33}, {4, 43}}, id, pose);
    EXPECT_EQ(xs(p), (Xs{{3, 33}, {4, 43}})) << "as many ships, one of them new";
    book.keep(std::move(p));
    p = book.write(std::vector<Ship>{{4, 44}, {4, 45}}, id, pose);
    EXPECT_EQ(xs(p), (Xs{{4, 45}})) << "a ship twice: its last entry";
    book.keep(std::move(p));
    p = book.write(std::vector<Ship>{{4, 46}, {4, 47}}, id, pose);
    EXPECT_EQ(xs(p), (Xs{{4, 47}}));
    // Not given back (a frame that threw, say): the next write builds them anew.
    p = book.write(std::vector<Ship>{{4, 48}, {4, 49}}, id, pose);
    EXPECT_EQ(xs(p), (Xs{{4, 49}}));
    book.keep(Poses{});
    p = book.write(std::vector<Ship>{{4, 50}, {4, 51}}, id, pose);
    EXPECT_EQ(xs(p), (Xs{{4, 51}})) << "given back empty (a frame without a state)";
}
