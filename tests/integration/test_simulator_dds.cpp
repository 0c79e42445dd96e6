// The simulator service over a private DDS domain, in one process: unique domain id and topic
// prefix per test, loopback only. Tests wait for matching and data, never sleep and hope.

#include "dds_test.hpp"
#include "navint/common/error.hpp"
#include "navint/common/model.hpp"
#include "navint/common/scenario.hpp"
#include "navint/controller/controller_service.hpp"
#include "navint/dds/participant.hpp"
#include "navint/dds/sample_json.hpp"
#include "navint/dds/spy.hpp"
#include "navint/planner/planner_service.hpp"
#include "navint/recognizer/recognizer_service.hpp"
#include "navint/simulator/runner.hpp"
#include "navint/simulator/simulator_service.hpp"
#include "navint/visibility/visibility.hpp"
#include "navint/visibility/visibility_service.hpp"
#include "test_ships.hpp"
#include "worldPubSubTypes.h"

#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <thread>

using namespace std::chrono_literals;

namespace navint {
namespace {

Scenario harbour() { return load_scenario(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "harbour.json"); }

class SimulatorDds : public ::testing::Test {
protected:
    void SetUp() override {
        static int counter = 0;
        options_.domain_id = test::private_domain();
        options_.loopback_only = true;
        options_.topic_prefix = "test" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "/";
    }

    dds::ParticipantOptions participant_options(const std::string& name) const {
        auto o = options_;
        o.name = name;
        return o;
    }

    template <class Pred>
    static bool eventually(Pred pred, std::chrono::milliseconds timeout = 20s) {
        return test::eventually(pred, timeout);
    }

    dds::ParticipantOptions options_;
};

}  // namespace

TEST_F(SimulatorDds, ReaderReceivesEveryFrameInOrderInFastMode) {
    dds::Participant sim_participant(participant_options("simulator"));
    dds::Participant watcher(participant_options("watcher"));
    std::mutex mutex;
    std::vector<std::uint64_t> frames;
    dds::EndpointTweaks deep;
    deep.depth = 1000;
    auto reader = watcher.reader(
        dds::topics::world_state,
        [&](const msg::WorldState& s) {
            std::lock_guard lock(mutex);
            frames.push_back(s.frame());
        },
        deep);

    sim::SimulatorOptions o;
    o.mode = sim::PacingMode::fast;
    o.max_frames = 300;
    o.wait_for_state_readers = 1;  // matched from the writer's side as well
    sim::SimulatorService simulator(sim_participant, harbour(), o);
    // Match first: a VOLATILE reader only sees what is written after it matched.
    ASSERT_TRUE(reader.wait_for_matched(1, 20s)) << "the reader never matched the writer";
    simulator.start();
    ASSERT_TRUE(eventually([&] { return simulator.finished(); }));
    ASSERT_TRUE(eventually([&] {
        std::lock_guard lock(mutex);
        return !frames.empty() && frames.back() == 300;
    })) << "the last frame never arrived";
    std::lock_guard lock(mutex);
    // Every frame from the first one the reader matched in time for, in order, none missing.
    ASSERT_FALSE(frames.empty());
    for (std::size_t i = 1; i < frames.size(); ++i)
        ASSERT_EQ(frames[i], frames[i - 1] + 1) << "gap after frame " << frames[i - 1];
    EXPECT_EQ(frames.front(), 0U) << "frames before matching were lost (frame 0 holds the start states)";
}

TEST_F(SimulatorDds, LateJoinerStillReceivesMapAndAgentInfo) {
    dds::Participant sim_participant(participant_options("simulator"));
    sim::SimulatorOptions o;
    o.mode = sim::PacingMode::fast;
    o.max_frames = 100;
    const Scenario scenario = harbour();
    sim::SimulatorService simulator(sim_participant, scenario, o);
    simulator.start();
    ASSERT_TRUE(eventually([&] { return simulator.finished(); }));
    ASSERT_EQ(simulator.stats().frames, 100U);

    // Joins after frame 100.
    dds::Participant late(participant_options("late joiner"));
    auto map_reader = late.reader(dds::topics::world_map);
    auto agents_reader = late.reader(dds::topics::world_agents);
    msg::WorldMap map;
    msg::AgentInfoList agents;
    ASSERT_TRUE(eventually([&] { return map_reader.take_latest(map); })) << "no map for the late joiner";
    ASSERT_TRUE(eventually([&] { return agents_reader.take_latest(agents); })) << "no agent info for the late joiner";
    EXPECT_EQ(map.scenario(), "harbour");
    EXPECT_EQ(map.land().size(), scenario.land.size());
    ASSERT_EQ(agents.agents().size(), scenario.agents.size());
    EXPECT_EQ(agents.agents()[0].name(), scenario.agents[0].name);
    EXPECT_EQ(agents.agents()[0].agent_class(), msg::AGENT_NAVY);
}

TEST_F(SimulatorDds, SleepingReaderNeverSlowsTheSimulator) {
    dds::Participant sim_participant(participant_options("simulator"));
    dds::Participant slow(participant_options("slow reader"));
    auto reader = slow.reader(dds::topics::world_state);

    sim::SimulatorOptions o;
    o.mode = sim::PacingMode::fast;
    o.max_frames = 3000;
    o.wait_for_state_readers = 1;
    sim::SimulatorService simulator(sim_participant, harbour(), o);
    ASSERT_TRUE(reader.wait_for_matched(1, 20s)) << "the reader never matched the writer";

    std::atomic<bool> stop{false};
    std::atomic<std::uint64_t> taken{0};
    std::atomic<std::uint64_t> last_frame{0};
    std::thread consumer([&] {
        msg::WorldState s;
        while (!stop) {
            if (reader.take_latest(s)) {
                ++taken;
                last_frame = s.frame();
            }
            std::this_thread::sleep_for(50ms);  // a consumer far slower than the simulator
        }
    });
    simulator.start();
    // Paced by this reader, 3000 frames would take 150 s and trip the watchdog.
    const bool finished = eventually([&] { return simulator.finished(); }, 60s);
    ASSERT_TRUE(eventually([&] { return last_frame.load() == 3000; })) << "the slow reader never got the newest frame";
    stop = true;
    consumer.join();
    ASSERT_TRUE(finished);
    EXPECT_EQ(simulator.stats().frames, 3000U);
    EXPECT_LT(taken.load(), 300U) << "the reader saw most frames: it was not skipping to the newest";
}

TEST_F(SimulatorDds, CommandsAreAppliedAndBadOnesCounted) {
    dds::Participant sim_participant(participant_options("simulator"));
    dds::Participant controller(participant_options("controller"));
    auto writer = controller.writer(dds::topics::control_commands);
    auto state_reader = controller.reader(dds::topics::world_state);

    sim::SimulatorOptions o;
    o.mode = sim::PacingMode::realtime;
    o.time_scale = 10.0;
    sim::SimulatorService simulator(sim_participant, harbour(), o);
    simulator.start();
    ASSERT_TRUE(writer.wait_for_matched(1, 20s));

    msg::Command stop_ship;
    stop_ship.agent(1);  // NV Resolute, on patrol at 5 m/s
    stop_ship.source("test");
    stop_ship.has_speed(true);
    stop_ship.speed_mps(0.0);
    ASSERT_TRUE(writer.write(stop_ship));
    msg::Command unknown = stop_ship;
    unknown.agent(4242);
    ASSERT_TRUE(writer.write(unknown));
    msg::Command nan_heading = stop_ship;
    nan_heading.agent(2);
    nan_heading.has_heading(true);
    nan_heading.heading_rad(std::nan(""));
    ASSERT_TRUE(writer.write(nan_heading));

    ASSERT_TRUE(eventually([&] {
        return simulator.stats().commands_applied == 1 && simulator.stats().commands_rejected == 2;
    })) << "applied "
        << simulator.stats().commands_applied << ", rejected " << simulator.stats().commands_rejected;
    // The commanded ship slows down to a stop (0.15 m/s² from 5 m/s: ~34 s simulated, ~3.4 s here).
    msg::WorldState s;
    ASSERT_TRUE(eventually([&] {
        if (!state_reader.take_latest(s)) return false;
        for (const auto& a : s.agents()) {
            if (a.id() == 1) return a.speed_mps() == 0.0;
        }
        return false;
    }));
    simulator.stop();
}

}  // namespace navint

namespace navint {

TEST(QosOverride, XmlProfileReplacesTheInCodeProfile) {
    dds::ParticipantOptions o;
    o.domain_id = test::private_domain();
    o.loopback_only = true;
    o.topic_prefix = "qos" + std::to_string(::getpid()) + "/";
    o.profiles_file = NAVINT_DEPLOY_DIR "/profiles/qos_overrides.xml";
    dds::Participant participant(o);
    auto state = participant.writer(dds::topics::world_state);
    auto alerts = participant.writer(dds::topics::alerts);
    EXPECT_EQ(state.raw()->get_qos().history().depth, 30);                            // from the XML
    EXPECT_EQ(alerts.raw()->get_qos().history().depth, dds::profiles::alerts.depth);  // not in the XML: in-code
    EXPECT_EQ(alerts.raw()->get_qos().durability().kind, eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS);
}

TEST(QosOverride, MissingProfilesFileFailsLoudly) {
    dds::ParticipantOptions o;
    o.profiles_file = "/nonexistent/profiles.xml";
    try {
        dds::Participant participant(o);
        ADD_FAILURE() << "accepted a missing profiles file";
    } catch (const dds::DdsError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/profiles.xml"), std::string::npos) << e.what();
    }
}

}  // namespace navint

namespace navint {

namespace {

Scenario behaviour_scenario() {
    Scenario s;
    s.name = "intercept and follow";
    s.bounds_min = {-20000, -20000};
    s.bounds_max = {20000, 20000};
    const test_support::Hull hull{50.0, 8.0, 12.0, 0.3, 5.0};
    auto ship = [&hull](std::uint32_t id, AgentClass cls, Vec2 at, double heading_deg, double speed) {
        return test_support::test_ship(id, cls, hull, at, heading_deg, speed);
    };
    s.agents = {ship(1, AgentClass::navy, {0, 0}, 0.0, 5.0), ship(2, AgentClass::small_boat, {3000, 2000}, 270.0, 6.0),
                ship(3, AgentClass::fishing, {-500, -1500}, 0.0, 4.0)};
    Order intercept;
    intercept.behaviour = BehaviourSpec{};
    intercept.behaviour->kind = Intention::intercept;
    intercept.behaviour->target = 1;
    Order follow;
    follow.at_s = 5.0;
    follow.behaviour = BehaviourSpec{};
    follow.behaviour->kind = Intention::follow;
    follow.behaviour->target = 1;
    follow.behaviour->distance_m = 300.0;
    s.plans = {{2, {intercept}}, {3, {follow}}};
    return s;
}

}  // namespace

TEST_F(SimulatorDds, ControllerOverDdsSteersExactlyAsTheInProcessRun) {
    constexpr std::uint64_t kFrames = 30 * 400;
    sim::Runner reference(behaviour_scenario());
    for (std::uint64_t i = 0; i < kFrames; ++i) reference.step();

    dds::Participant sim_participant(participant_options("simulator"));
    dds::Participant control_participant(participant_options("controller"));
    controller::ControllerService controller(control_participant, behaviour_scenario());
    controller.start();
    sim::SimulatorOptions o;
    o.mode = sim::PacingMode::fast;
    o.max_frames = kFrames;
    o.wait_for_state_readers = 1;
    o.wait_for_command_writers = 1;
    sim::SimulatorService simulator(sim_participant, behaviour_scenario(), o);
    // Both directions matched, from the writers' side too: a reader can learn of a writer before the
    // writer learns of it, and a command written then would be lost.
    ASSERT_TRUE(controller.wait_for_simulator(20s));
    simulator.start();
    ASSERT_TRUE(eventually([&] { return simulator.finished(); }, 60s));
    // In one process Fast DDS delivers intraprocess and synchronously, so commands computed from
    // frame k reach the simulator before step k+1, exactly as in the Runner: bit for bit.
    EXPECT_EQ(simulator.state_hash(), reference.world().state_hash());
    EXPECT_EQ(controller.stats().frames_seen, kFrames + 1);  // frame 0 and every step
    EXPECT_GT(simulator.stats().commands_applied, 10U);

    // The ground truth is there for a late joiner, with the intercept closed and the follow open.
    dds::Participant late(participant_options("late"));
    auto truth_reader = late.reader(dds::topics::truth_labels);
    msg::GroundTruth truth;
    ASSERT_TRUE(eventually([&] { return truth_reader.take_latest(truth) && truth.labels().size() == 2; }));
    EXPECT_EQ(truth.labels()[0].intention(), "intercept");
    EXPECT_EQ(truth.labels()[0].actor(), 2U);
    EXPECT_FALSE(truth.labels()[0].open()) << "the intercept never reached its target";
    EXPECT_EQ(truth.labels()[1].intention(), "follow");
    EXPECT_TRUE(truth.labels()[1].open());
    const auto& labels = reference.director().labels();
    ASSERT_EQ(labels.size(), 2U);
    EXPECT_DOUBLE_EQ(truth.labels()[0].end_sim_time_s(), *labels[0].end_s);
}

}  // namespace navint

namespace navint {

TEST_F(SimulatorDds, NavalVesselTurnsAwayWhenTheRecognizerReportsAnIntercept) {
    Scenario s;
    s.name = "react";
    s.bounds_min = {-20000, -20000};
    s.bounds_max = {20000, 20000};
    AgentSpec navy = test_support::test_ship(1, AgentClass::navy, {100.0, 15.0, 12.0, 0.5, 6.0}, {0, 0}, 0.0, 5.0);
    navy.name = "NV Test";
    // Due east of the naval vessel, heading west toward it.
    AgentSpec boat =
        test_support::test_ship(2, AgentClass::small_boat, {10.0, 15.0, 12.0, 0.5, 6.0}, {2000, 0}, 270.0, 5.0);
    boat.name = "intruder";
    s.agents = {navy, boat};

    controller::ControllerOptions options;
    options.policy = controller::load_policy(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "policies" / "evade.json");
    dds::Participant sim_participant(participant_options("simulator"));
    dds::Participant control_participant(participant_options("controller"));
    dds::Participant recognizer(participant_options("recognizer"));
    controller::ControllerService controller(control_participant, s, options);
    controller.start();
    sim::SimulatorOptions o;
    o.mode = sim::PacingMode::realtime;
    o.time_scale = 10.0;
    sim::SimulatorService simulator(sim_participant, s, o);
    ASSERT_TRUE(controller.wait_for_simulator(20s));
    auto intents = recognizer.writer(dds::topics::intent_low);
    ASSERT_TRUE(intents.wait_for_matched(1, 20s));
    auto states = recognizer.reader(dds::topics::world_state);
    simulator.start();

    msg::LowLevelIntents report;
    report.shard(0);
    report.shard_count(1);
    msg::PairIntent intercept;
    intercept.actor(2);
    intercept.target(1);
    intercept.intention(msg::INTENT_INTERCEPT);
    intercept.confidence(0.9F);
    msg::PairIntent unknown = intercept;
    unknown.actor(77);  // no such agent: dropped and counted
    msg::PairIntent unsure = intercept;
    unsure.confidence(0.3F);  // below the rule's 0.6: ignored
    report.pairs() = {intercept, unknown, unsure};
    ASSERT_TRUE(intents.write(report));

    // Away from the intruder (due east) is due west, at the vessel's max speed.
    msg::WorldState w;
    ASSERT_TRUE(eventually(
        [&] {
            if (!states.take_latest(w)) return false;
            const auto& a = w.agents()[0];
            return std::abs(rad_to_deg(wrap_pi(a.heading_rad() - deg_to_rad(270.0)))) < 5.0 && a.speed_mps() > 11.0;
        },
        30s))
        << "the naval vessel did not turn away and speed up";
    EXPECT_EQ(controller.stats().reactions, 1U);
    EXPECT_EQ(controller.stats().bad_reports, 1U);
    simulator.stop();
}

}  // namespace navint

namespace navint {

// The recognizer service over a private DDS domain: simulator, controller and recognizer as
// separate participants, a generated approach scenario, the labelled pair reported as approach.
TEST_F(SimulatorDds, RecognizerServiceRecognizesAnApproach) {
    const Scenario s =
        load_scenario(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "generated" / "test" / "approach_100001.json");
    const ModelSet models = load_model_set(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "models" / "default.json");
    dds::Participant sim_participant(participant_options("simulator"));
    dds::Participant control_participant(participant_options("controller"));
    dds::Participant recognizer_participant(participant_options("recognizer"));
    dds::Participant watcher(participant_options("watcher"));
    std::mutex mutex;
    std::vector<std::pair<double, msg::Intention>> seen;  // the labelled pair's intention per publication
    std::uint64_t publications = 0;
    auto intents = watcher.reader(dds::topics::intent_low, [&](const msg::LowLevelIntents& i) {
        std::lock_guard lock(mutex);
        ++publications;
        for (const auto& p : i.pairs()) {
            if (p.actor() == 2 && p.target() == 1) seen.emplace_back(i.sim_time_s(), p.intention());
        }
    });
    controller::ControllerService controller(control_participant, s);
    controller.start();
    recognizer::RecognizerOptions ro;
    ro.backend = "cpu";
    recognizer::RecognizerService recognizer(recognizer_participant, models, ro);
    recognizer.start();
    sim::SimulatorOptions o;
    o.mode = sim::PacingMode::realtime;
    o.time_scale = 25.0;
    o.wait_for_state_readers = 2;
    sim::SimulatorService simulator(sim_participant, s, o);
    ASSERT_TRUE(controller.wait_for_simulator(20s));
    ASSERT_TRUE(intents.wait_for_matched(1, 20s));
    simulator.start();
    ASSERT_TRUE(eventually([&] { return simulator.finished(); }, 90s));
    ASSERT_TRUE(eventually([&] {
        std::lock_guard lock(mutex);
        return !seen.empty() && seen.back().first >= s.duration_s - 2.0 * models.symbol_period_s;
    }));
    std::lock_guard lock(mutex);
    EXPECT_EQ(seen.back().second, msg::INTENT_APPROACH) << "final recognition of the approach";
    const auto right =
        std::count_if(seen.begin(), seen.end(), [](const auto& x) { return x.second == msg::INTENT_APPROACH; });
    EXPECT_GT(right * 2, static_cast<long>(seen.size())) << "approach recognized less than half the time";
    const auto stats = recognizer.stats();
    EXPECT_EQ(stats.bad_samples, 0U);
    EXPECT_GT(stats.symbol_steps, 10U);
    EXPECT_EQ(stats.publications, stats.symbol_steps);
}

TEST_F(SimulatorDds, VisibilityServicePublishesTheViewsComputedInProcess) {
    const Scenario scenario = load_scenario(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "hide.json");
    dds::Participant participant(participant_options("visibility test"));
    visibility::VisibilityService service(participant);
    service.start();
    std::mutex mutex;
    std::map<std::uint64_t, msg::WorldState> states;
    std::vector<msg::Views> views;
    dds::EndpointTweaks deep;
    deep.depth = 2000;
    auto state_reader = participant.reader(
        dds::topics::world_state,
        [&](const msg::WorldState& s) {
            std::lock_guard lock(mutex);
            states[s.frame()] = s;
        },
        deep);
    auto views_reader = participant.reader(
        dds::topics::visibility_views,
        [&](const msg::Views& v) {
            std::lock_guard lock(mutex);
            views.push_back(v);
        },
        deep);
    sim::SimulatorOptions o;
    o.mode = sim::PacingMode::fast;
    o.max_frames = 900;
    o.wait_for_state_readers = 2;  // the service and this test
    sim::SimulatorService simulator(participant, scenario, o);
    simulator.start();
    ASSERT_TRUE(eventually([&] { return simulator.finished(); }));
    ASSERT_TRUE(eventually([&] {
        std::lock_guard lock(mutex);
        return !views.empty() && views.back().frame() >= 899;
    })) << "the service never caught up with the last frame";
    service.stop();

    // Each published frame's visible contacts are what the engine computes from that frame's state.
    visibility::Visibility reference(scenario.land, scenario.agents);
    std::lock_guard lock(mutex);
    std::size_t compared = 0, contacts = 0;
    for (const msg::Views& v : views) {
        const auto it = states.find(v.frame());
        ASSERT_NE(it, states.end()) << "views of frame " << v.frame() << " but no such state";
        std::vector<visibility::ShipState> ships;
        for (const auto& a : it->second.agents())
            ships.push_back({a.id(), {a.x_m(), a.y_m()}, a.heading_rad(), a.speed_mps()});
        reference.update(it->second.sim_time_s(), ships);
        ASSERT_EQ(v.views().size(), reference.views().size());
        for (std::size_t i = 0; i < v.views().size(); ++i) {
            const auto& got = v.views()[i];
            const auto& want = reference.views()[i];
            ASSERT_EQ(got.observer(), want.observer);
            ASSERT_EQ(got.visible().size(), want.visible.size())
                << "observer " << want.observer << ", frame " << v.frame();
            for (std::size_t k = 0; k < want.visible.size(); ++k) {
                EXPECT_EQ(got.visible()[k].id(), want.visible[k].id);
                // Range and bearing in single precision: within centimetres and microradians.
                EXPECT_NEAR(got.visible()[k].range_m(), want.visible[k].range_m, 0.01);
                const Vec2 observer{ships[i].position};
                EXPECT_NEAR(got.visible()[k].bearing_rad(), bearing_rad(observer, want.visible[k].position), 1e-6);
            }
            contacts += want.visible.size();
        }
        ++compared;
    }
    EXPECT_GT(compared, 10U);
    EXPECT_GT(contacts, 0U);
    EXPECT_EQ(service.stats().bad_samples, 0U);
}

// A reader that missed the TRANSIENT_LOCAL history (eProsima/Fast-DDS#3822: now and then a late
// joiner does) gets the map and the ships' list again while the simulator steps, the same each time.
TEST_F(SimulatorDds, MapAndAgentInfoAreWrittenAgainWhileStepping) {
    dds::Participant sim_participant(participant_options("simulator"));
    dds::Participant watcher(participant_options("watcher"));
    std::mutex mutex;
    std::vector<msg::AgentInfoList> lists;
    std::size_t maps = 0;
    dds::EndpointTweaks deep;
    deep.depth = 50;
    auto agents_reader = watcher.reader(
        dds::topics::world_agents,
        [&](const msg::AgentInfoList& a) {
            std::lock_guard lock(mutex);
            lists.push_back(a);
        },
        deep);
    auto map_reader = watcher.reader(
        dds::topics::world_map,
        [&](const msg::WorldMap&) {
            std::lock_guard lock(mutex);
            ++maps;
        },
        deep);
    sim::SimulatorOptions o;
    o.mode = sim::PacingMode::realtime;
    o.time_scale = 10.0;
    o.max_frames = 600;  // 2 s of wall clock at 30 Hz
    o.republish_world_s = 0.25;
    o.wait_for_state_readers = 0;
    sim::SimulatorService simulator(sim_participant, harbour(), o);
    simulator.start();
    ASSERT_TRUE(eventually([&] { return simulator.finished(); }));
    EXPECT_GE(simulator.stats().world_republished, 4U);
    ASSERT_TRUE(eventually([&] {
        std::lock_guard lock(mutex);
        return lists.size() >= 5 && maps >= 5;
    })) << "the map and the ships' list were not written again";
    std::lock_guard lock(mutex);
    for (const auto& l : lists) EXPECT_EQ(l, lists.front());
}

// The planner over a private DDS domain, fed by the whole pipeline (simulator, controller,
// visibility, and the recognizer as two shards, each its own participant): the planner merges the
// shards of each frame, and the blockade scenario's three intercepting boats — recognized by
// different shards — make a blockade of NV Endeavour, with them as members, announced on
// navint/alerts; nonsense intent samples are dropped and counted.
TEST_F(SimulatorDds, PlannerDetectsTheBlockadeOverDds) {
    const Scenario s = load_scenario(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "blockade.json");
    const ModelSet models = load_model_set(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "models" / "default.json");
    dds::Participant sim_participant(participant_options("simulator"));
    dds::Participant control_participant(participant_options("controller"));
    dds::Participant sight_participant(participant_options("visibility"));
    dds::Participant shard0_participant(participant_options("recognizer shard 0"));
    dds::Participant shard1_participant(participant_options("recognizer shard 1"));
    dds::Participant planner_participant(participant_options("planner"));
    dds::Participant watcher(participant_options("watcher"));
    std::mutex mutex;
    std::optional<msg::DetectedPlan> blockade;
    double peak_threat = 0.0;
    std::uint64_t high_samples = 0;
    std::vector<msg::Alert> plan_alerts;
    auto high = watcher.reader(dds::topics::intent_high, [&](const msg::HighLevelIntents& h) {
        std::lock_guard lock(mutex);
        ++high_samples;
        for (const auto& t : h.threats()) peak_threat = std::max(peak_threat, static_cast<double>(t.level()));
        for (const auto& p : h.plans()) {
            if (p.plan() == "blockade" && !blockade) blockade = p;
        }
    });
    dds::EndpointTweaks deep;
    deep.depth = 200;
    auto alerts = watcher.reader(
        dds::topics::alerts,
        [&](const msg::Alert& a) {
            std::lock_guard lock(mutex);
            if (a.kind() == msg::ALERT_PLAN_DETECTED) plan_alerts.push_back(a);
        },
        deep);
    controller::ControllerService controller(control_participant, s);
    controller.start();
    visibility::VisibilityService sight(sight_participant);
    sight.start();
    std::map<std::uint32_t, std::set<std::uint32_t>> actors_by_shard;
    auto low = watcher.reader(
        dds::topics::intent_low,
        [&](const msg::LowLevelIntents& l) {
            std::lock_guard lock(mutex);
            if (l.shard_count() != 2) return;
            for (const auto& p : l.pairs()) actors_by_shard[l.shard()].insert(p.actor());
        },
        deep);
    recognizer::RecognizerOptions ro;
    ro.backend = "cpu";
    ro.shard_count = 2;
    ro.shard_index = 0;
    recognizer::RecognizerService shard0(shard0_participant, models, ro);
    ro.shard_index = 1;
    recognizer::RecognizerService shard1(shard1_participant, models, ro);
    shard0.start();
    shard1.start();
    planner::PlannerService planner(planner_participant,
                                    planner::load_networks(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "networks"));
    planner.start();
    sim::SimulatorOptions o;
    o.mode = sim::PacingMode::realtime;
    o.time_scale = 50.0;
    o.max_frames = static_cast<std::uint64_t>(420.0 * s.physics_hz);  // past the blockade's detection (~308 s)
    o.wait_for_state_readers = 5;                                     // controller, visibility, 2 shards, planner
    o.republish_world_s = 0.5;  // copies of the map and the ships' list, ignored: the blockade is still seen
    sim::SimulatorService simulator(sim_participant, s, o);
    ASSERT_TRUE(controller.wait_for_simulator(20s));
    ASSERT_TRUE(high.wait_for_matched(1, 20s));
    ASSERT_TRUE(low.wait_for_matched(2, 20s));
    ASSERT_TRUE(alerts.wait_for_matched(2, 20s));  // the simulator's and the planner's writers
    simulator.start();
    ASSERT_TRUE(eventually([&] { return simulator.finished(); }, 90s));
    ASSERT_TRUE(eventually([&] {
        std::lock_guard lock(mutex);
        return blockade.has_value();
    })) << "no blockade on navint/intent/high";

    // Nonsense arriving at the running service: dropped and counted, nothing else happens.
    auto bad_writer = watcher.writer(dds::topics::intent_low);
    ASSERT_TRUE(bad_writer.wait_for_matched(1, 20s));
    const auto before = planner.stats();
    msg::LowLevelIntents bad;
    bad.shard(3);
    bad.shard_count(2);  // shard out of its count
    bad.frame(before.frames_processed + 1000000);
    bad.sim_time_s(1.0);
    bad_writer.write(bad);
    bad.shard(0);
    bad.sim_time_s(std::numeric_limits<double>::quiet_NaN());
    bad_writer.write(bad);
    EXPECT_TRUE(eventually([&] { return planner.stats().bad_samples >= before.bad_samples + 2; }));
    planner.stop();

    std::lock_guard lock(mutex);
    // Each shard recognized its own actors only, and both recognized some.
    ASSERT_EQ(actors_by_shard.size(), 2U);
    for (const auto& [shard, actors] : actors_by_shard) {
        EXPECT_FALSE(actors.empty());
        for (const std::uint32_t a : actors) EXPECT_EQ(a % 2, shard) << "actor " << a << " in shard " << shard;
    }
    EXPECT_EQ(blockade->target(), 1U);
    std::vector<std::uint32_t> members(blockade->members().begin(), blockade->members().end());
    for (std::uint32_t boat : {10U, 11U, 12U}) {
        EXPECT_NE(std::find(members.begin(), members.end(), boat), members.end()) << "boat " << boat << " not a member";
    }
    EXPECT_GT(peak_threat, 1.0);
    ASSERT_FALSE(plan_alerts.empty()) << "no plan-detected alert";
    EXPECT_TRUE(plan_alerts.front().active());
    EXPECT_EQ(plan_alerts.front().other(), 1U);
    const auto stats = planner.stats();
    EXPECT_EQ(stats.bad_samples, before.bad_samples + 2);
    EXPECT_EQ(stats.unknown_ships, 0U);
    EXPECT_GT(stats.frames_processed, 150U);
    EXPECT_LT(stats.frames_incomplete * 10, stats.frames_processed) << "the shards of a frame rarely came together";
    EXPECT_EQ(stats.frames_before_agents, 0U);
    EXPECT_GT(stats.agent_lists_repeated, 0U) << "the ships' list written again was not recognized as a copy";
    EXPECT_GT(sight.stats().world_repeated, 0U) << "the map and ships' list written again were not seen as copies";
}

// navint spy's machinery against a running system: it lists the simulator's topics with their type
// and QoS, measures the frame rate within 10%, and its raw samples decode to the JSON echo prints.
TEST_F(SimulatorDds, SpySeesTheSimulatorsTopicsAndMeasuresTheFrameRate) {
    dds::Participant participant(participant_options("simulator"));
    sim::SimulatorOptions o;
    o.mode = sim::PacingMode::realtime;
    o.max_frames = 30 * 8;
    sim::SimulatorService simulator(participant, harbour(), o);
    dds::Spy spy(participant_options("spy"));
    const std::string state_topic = options_.topic_prefix + "navint/world/state";
    ASSERT_TRUE(eventually([&] {
        for (const auto& e : spy.endpoints()) {
            if (e.writer && e.topic == state_topic) return true;
        }
        return false;
    })) << "the spy never discovered the state writer";
    for (const auto& e : spy.endpoints()) {
        if (e.topic != state_topic) continue;
        EXPECT_EQ(e.type, "navint::msg::WorldState");
        EXPECT_TRUE(e.qos.reliable);
        EXPECT_EQ(e.qos.durability, "volatile");
    }
    std::mutex mutex;
    std::vector<std::chrono::steady_clock::time_point> arrivals;
    std::optional<nlohmann::json> first;
    ASSERT_TRUE(spy.subscribe(state_topic, [&](std::span<const std::uint8_t> cdr, const dds::Spy::SampleMeta&) {
        std::lock_guard lock(mutex);
        arrivals.push_back(std::chrono::steady_clock::now());
        if (!first) first = dds::decode_json("navint::msg::WorldState", cdr);
    }));
    simulator.start();
    ASSERT_TRUE(eventually([&] { return simulator.finished(); }, 30s));
    std::lock_guard lock(mutex);
    ASSERT_GT(arrivals.size(), 100U);
    // The rate over the steady middle of the run (the start waits for matching).
    const std::size_t a = arrivals.size() / 4, b = arrivals.size() - 1;
    const double rate = static_cast<double>(b - a) / std::chrono::duration<double>(arrivals[b] - arrivals[a]).count();
    EXPECT_NEAR(rate, 30.0, 3.0);
    ASSERT_TRUE(first.has_value()) << "a WorldState sample did not decode";
    EXPECT_EQ((*first)["agents"].size(), harbour().agents.size());
    EXPECT_TRUE((*first)["agents"][0].contains("speed_mps"));
}

namespace {
/// A type of someone else's program: 8 bytes of payload, unkeyed.
struct Ping {
    std::uint32_t sequence = 0;
    float value = 0.0F;
};
class PingType : public eprosima::fastdds::dds::TopicDataType {
public:
    PingType() {
        setName("acme::Ping");
        m_typeSize = 4 + sizeof(Ping);
        m_isGetKeyDefined = false;
    }
    bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* p) override {
        const std::uint8_t header[4] = {0, 1, 0, 0};  // CDR little endian
        std::memcpy(p->data, header, 4);
        std::memcpy(p->data + 4, data, sizeof(Ping));
        p->length = 4 + sizeof(Ping);
        return true;
    }
    bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* p, void* data) override {
        std::memcpy(data, p->data + 4, sizeof(Ping));
        return true;
    }
    std::function<std::uint32_t()> getSerializedSizeProvider(void*) override {
        return [] { return static_cast<std::uint32_t>(4 + sizeof(Ping)); };
    }
    void* createData() override { return new Ping(); }
    void deleteData(void* data) override { delete static_cast<Ping*>(data); }
    bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};
}  // namespace

// A topic of a plain Fast DDS program, of a type navint does not know: listed with its type name, its
// rate measured, its samples' size seen (they do not decode: no JSON for them).
TEST_F(SimulatorDds, SpySeesATopicOfAProgramThatIsNotNavint) {
    namespace fdds = eprosima::fastdds::dds;
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    const auto options = participant_options("acme");
    auto* other =
        factory->create_participant(options.domain_id.value(), dds::participant_qos(options, *options.domain_id));
    ASSERT_NE(other, nullptr);
    fdds::TypeSupport type(new PingType());
    ASSERT_EQ(type.register_type(other), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    const std::string name = options_.topic_prefix + "acme/ping";
    auto* topic = other->create_topic(name, "acme::Ping", fdds::TOPIC_QOS_DEFAULT);
    auto* publisher = other->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
    wq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    auto* writer = publisher->create_datawriter(topic, wq);
    ASSERT_NE(writer, nullptr);
    std::atomic<bool> stop{false};
    std::thread pinger([&] {
        Ping p;
        auto next = std::chrono::steady_clock::now();
        while (!stop) {
            ++p.sequence;
            writer->write(&p);
            next += 50ms;  // 20 Hz
            std::this_thread::sleep_until(next);
        }
    });

    dds::Spy spy(participant_options("spy"));
    std::optional<dds::DiscoveredEndpoint> seen;
    EXPECT_TRUE(eventually([&] {
        for (const auto& e : spy.endpoints()) {
            if (e.writer && e.topic == name) seen = e;
        }
        return seen.has_value();
    }));
    std::mutex mutex;
    std::vector<std::chrono::steady_clock::time_point> arrivals;
    std::vector<std::size_t> sizes;
    bool decoded = false;
    if (seen) {
        EXPECT_EQ(seen->type, "acme::Ping");
        EXPECT_FALSE(seen->qos.reliable);
        EXPECT_TRUE(spy.subscribe(name, [&](std::span<const std::uint8_t> cdr, const dds::Spy::SampleMeta&) {
            std::lock_guard lock(mutex);
            arrivals.push_back(std::chrono::steady_clock::now());
            sizes.push_back(cdr.size());
            decoded = decoded || dds::decode_json("acme::Ping", cdr).has_value();
        }));
        EXPECT_TRUE(eventually([&] {
            std::lock_guard lock(mutex);
            return arrivals.size() >= 41;
        }));
    }
    stop = true;
    pinger.join();
    other->delete_contained_entities();
    factory->delete_participant(other);
    std::lock_guard lock(mutex);
    ASSERT_GE(arrivals.size(), 41U);
    const double rate = 40.0 / std::chrono::duration<double>(arrivals[40] - arrivals[0]).count();
    EXPECT_NEAR(rate, 20.0, 2.0);
    EXPECT_EQ(sizes.front(), 4 + sizeof(Ping));
    EXPECT_FALSE(decoded);
}

TEST(RecognizerBackend, NamesResolveAndCudaFallsBackWithoutADevice) {
    EXPECT_EQ(recognizer::resolve_backend("cpu"), kernels::CoreKind::cpu);
    EXPECT_EQ(recognizer::resolve_backend("serial"), kernels::CoreKind::serial);
    EXPECT_EQ(recognizer::resolve_backend("cuda"), kernels::CoreKind::cuda);
    EXPECT_EQ(recognizer::resolve_backend("auto"),
              kernels::cuda_available() ? kernels::CoreKind::cuda : kernels::CoreKind::cpu);
    EXPECT_THROW(recognizer::resolve_backend("gpu"), ConfigError);
    // Asked for CUDA where no device answers, the core is the CPU one.
    const auto core =
        kernels::make_core(kernels::CoreKind::cuda,
                           load_model_set(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "models" / "default.json"));
    EXPECT_EQ(core->name(), kernels::cuda_available() ? "cuda" : "cpu");
}

}  // namespace navint

namespace navint {
namespace {
/// Serialized samples written as they are, under any type name: a foreign (or malicious) writer.
class BytesType : public eprosima::fastdds::dds::TopicDataType {
public:
    explicit BytesType(const std::string& name) {
        setName(name.c_str());
        m_typeSize = 1 << 16;
        m_isGetKeyDefined = false;
    }
    bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* p) override {
        const auto& bytes = *static_cast<std::vector<std::uint8_t>*>(data);
        std::memcpy(p->data, bytes.data(), bytes.size());
        p->length = static_cast<std::uint32_t>(bytes.size());
        return true;
    }
    bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
    std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
        const auto size = static_cast<std::uint32_t>(static_cast<std::vector<std::uint8_t>*>(data)->size());
        return [size] { return size; };
    }
    void* createData() override { return new std::vector<std::uint8_t>(); }
    void deleteData(void* data) override { delete static_cast<std::vector<std::uint8_t>*>(data); }
    bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

std::vector<std::uint8_t> serialized(msg::WorldState s) {
    msg::WorldStatePubSubType support;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(support.getSerializedSizeProvider(&s)());
    EXPECT_TRUE(support.serialize(&s, &payload));
    return {payload.data, payload.data + payload.length};
}
}  // namespace

// A world state whose boolean byte is 2 (fuzz_samples found it): Fast CDR throws inside the
// generated deserialize, which ended any navint process reading the topic. Now the sample is
// refused and the next one arrives.
TEST_F(SimulatorDds, AMalformedSampleIsRefusedAndTheReaderGoesOn) {
    namespace fdds = eprosima::fastdds::dds;
    dds::Participant participant(participant_options("navint-test"));
    std::mutex mutex;
    std::vector<std::uint64_t> frames;
    auto reader = participant.reader(dds::topics::world_state, [&](const msg::WorldState& s) {
        std::lock_guard lock(mutex);
        frames.push_back(s.frame());
    });
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    const auto options = participant_options("foreign");
    auto* other =
        factory->create_participant(options.domain_id.value(), dds::participant_qos(options, *options.domain_id));
    ASSERT_NE(other, nullptr);
    fdds::TypeSupport type(new BytesType("navint::msg::WorldState"));
    ASSERT_EQ(type.register_type(other), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    auto* topic = other->create_topic(options_.topic_prefix + std::string(dds::topics::world_state.name),
                                      "navint::msg::WorldState", fdds::TOPIC_QOS_DEFAULT);
    auto* publisher = other->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
    wq.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    // navint's readers of frames request a deadline: a writer matches them only by offering one.
    wq.deadline().period = dds::deadline_period(dds::profiles::world_state.deadline_ms);
    auto* writer = publisher->create_datawriter(topic, wq);
    ASSERT_NE(writer, nullptr);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    ASSERT_TRUE(eventually([&] {  // and the writer its reader: a volatile reader gets what comes after
        fdds::PublicationMatchedStatus status;
        writer->get_publication_matched_status(status);
        return status.current_count > 0;
    }));

    msg::WorldState s;
    s.frame(7);
    msg::AgentState a;
    a.id(1);
    a.aground(true);
    s.agents().push_back(a);
    std::vector<std::uint8_t> bad = serialized(s);
    const auto flag = std::find(bad.rbegin(), bad.rend(), std::uint8_t{1});  // aground: the last field
    ASSERT_NE(flag, bad.rend());
    *flag = 2;
    s.frame(8);
    std::vector<std::uint8_t> good = serialized(s);
    ASSERT_EQ(writer->write(&bad), true);
    ASSERT_EQ(writer->write(&good), true);
    EXPECT_TRUE(eventually([&] {
        std::lock_guard lock(mutex);
        return !frames.empty();
    }));
    EXPECT_TRUE(writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0)) ==
                eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    other->delete_contained_entities();
    factory->delete_participant(other);
    std::lock_guard lock(mutex);
    EXPECT_EQ(frames, std::vector<std::uint64_t>{8});
}

}  // namespace navint
