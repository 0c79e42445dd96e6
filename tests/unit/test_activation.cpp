// Spreading-activation networks: the arithmetic by hand, decay equilibrium, firing once per frame,
// ordered plans, the shipped network files and bad ones.

#include "navint/common/error.hpp"
#include "navint/planner/activation.hpp"
#include "navint/planner/evidence.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <functional>

#include <unistd.h>

using namespace navint;
using namespace navint::planner;

namespace {

NetworkSpec parse(const std::string& text) { return network_from_json(nlohmann::json::parse(text), "net.json"); }

const char* kChain = R"({"navint_network": 1, "name": "chain", "decay": 0.9,
  "nodes": [{"id": "a", "input": {"evidence": "intercept"}, "fire": 0.5}, {"id": "b", "fire": 100}],
  "links": [{"from": "a", "to": "b", "weight": 0.5}]})";

void expect_error(const std::function<void(nlohmann::json&)>& mutate, const std::string& field,
                  const std::string& needle) {
    nlohmann::json doc = nlohmann::json::parse(kChain);
    mutate(doc);
    try {
        network_from_json(doc, "net.json");
        ADD_FAILURE() << "accepted a bad network; expected an error at " << field;
    } catch (const FileError& e) {
        EXPECT_EQ(e.field(), field) << e.what();
        EXPECT_NE(e.problem().find(needle), std::string::npos) << e.what();
    }
}

}  // namespace

TEST(Activation, SpreadsAsComputedByHand) {
    const NetworkSpec spec = parse(kChain);
    ActivationNetwork net(spec);
    const std::vector<double> input{1.0, 0.0};
    net.step(input);
    EXPECT_DOUBLE_EQ(net.activation(0), 0.9);  // (0 + 1) · 0.9, fires (> 0.5)
    EXPECT_TRUE(net.fired(0));
    EXPECT_DOUBLE_EQ(net.activation(1), 0.9 * 0.5 * 0.9);  // (0 + 0.9 · 0.5) · 0.9
    net.step(input);
    EXPECT_DOUBLE_EQ(net.activation(0), (0.9 + 1.0) * 0.9);
    EXPECT_DOUBLE_EQ(net.activation(1), (0.405 + 1.71 * 0.5) * 0.9);
    // Without input a decays, stops firing below 0.5, and b then only decays.
    const std::vector<double> none{0.0, 0.0};
    for (int i = 0; i < 20; ++i) net.step(none);
    EXPECT_FALSE(net.fired(0));
    const double b = net.activation(1);
    net.step(none);
    EXPECT_DOUBLE_EQ(net.activation(1), b * 0.9);
}

TEST(Activation, ConstantInputSettlesWhereItBalancesDecay) {
    const NetworkSpec spec = parse(kChain);
    ActivationNetwork net(spec);
    for (int i = 0; i < 400; ++i) net.step(std::vector<double>{1.0, 0.0});
    EXPECT_NEAR(net.activation(0), 1.0 * 0.9 / (1.0 - 0.9), 1e-9);  // A = in·D/(1 − D)
    EXPECT_NEAR(net.activation(1), (9.0 * 0.5) * 0.9 / (1.0 - 0.9), 1e-6);
}

TEST(Activation, EachNodeFiresOncePerFrame) {
    // A diamond: d hears a twice, once through b and once through c, and a's firing reaches each
    // of b and c once.
    const NetworkSpec spec = parse(R"({"navint_network": 1, "name": "diamond", "decay": 1.0,
      "nodes": [{"id": "a", "input": {"evidence": "approach"}, "fire": 0.0}, {"id": "b", "fire": 0.0},
                {"id": "c", "fire": 0.0}, {"id": "d", "fire": 0.0}],
      "links": [{"from": "a", "to": "b", "weight": 1.0}, {"from": "a", "to": "c", "weight": 2.0},
                {"from": "b", "to": "d", "weight": 1.0}, {"from": "c", "to": "d", "weight": 1.0}]})");
    ActivationNetwork net(spec);
    net.step(std::vector<double>{1.0, 0, 0, 0});
    EXPECT_DOUBLE_EQ(net.activation(1), 1.0);
    EXPECT_DOUBLE_EQ(net.activation(2), 2.0);
    EXPECT_DOUBLE_EQ(net.activation(3), 3.0);
}

TEST(Activation, OrderedPlanFiresOnlyInOrder) {
    const NetworkSpec spec = parse(R"({"navint_network": 1, "name": "ordered", "decay": 0.9,
      "nodes": [{"id": "first", "input": {"evidence": "intercept"}, "fire": 0.5},
                {"id": "second", "input": {"evidence": "approach"}, "fire": 0.5},
                {"id": "plan", "ordered": true, "fire": 100, "detect": 1.0}],
      "links": [{"from": "first", "to": "plan"}, {"from": "second", "to": "plan"}]})");
    ActivationNetwork net(spec);
    const std::size_t plan = *spec.node("plan");
    for (int i = 0; i < 10; ++i) net.step(std::vector<double>{0.0, 1.0, 0.0});  // the second step alone
    EXPECT_EQ(net.activation(plan), 0.0) << "the second step before the first counts for nothing";
    for (int i = 0; i < 60; ++i) net.step(std::vector<double>{0.0, 0.0, 0.0});  // it dies away
    EXPECT_FALSE(net.fired(*spec.node("second")));
    for (int i = 0; i < 30; ++i) net.step(std::vector<double>{1.0, 0.0, 0.0});  // then the first alone
    EXPECT_EQ(net.activation(plan), 0.0) << "the second step has not followed the first yet";
    net.step(std::vector<double>{0.0, 1.0, 0.0});  // the second step, now after the first
    EXPECT_GT(net.activation(plan), 0.0);
    for (int i = 0; i < 10; ++i) net.step(std::vector<double>{1.0, 1.0, 0.0});
    EXPECT_TRUE(net.detected(plan));
}

TEST(Activation, ShippedNetworksLoad) {
    const auto dir = std::filesystem::path(NAVINT_SCENARIOS_DIR) / "networks";
    const NetworkSpec blockade = load_network(dir / "blockade.json");
    ASSERT_TRUE(blockade.node("blockade"));
    EXPECT_TRUE(blockade.nodes[*blockade.node("blockade")].detect_threshold);
    EXPECT_EQ(blockade.nodes[*blockade.node("intercepts")].input->min_actors, 3);
    const NetworkSpec hammer = load_network(dir / "hammer_and_anvil.json");
    EXPECT_TRUE(hammer.nodes[*hammer.node("hammer_and_anvil")].ordered);
    EXPECT_EQ(hammer.nodes[*hammer.node("approach_astern")].input->aspect, Aspect::astern);
    const NetworkSpec threat = load_network(dir / "threat.json");
    ASSERT_TRUE(threat.node("threat"));
    EXPECT_EQ(threat.nodes.size(), 6U);  // five hostile items and the level
    EXPECT_TRUE(threat.nodes[*threat.node("hiding")].input->per_actor);
}

TEST(Activation, ShippedBlockadeIsDetectedOnlyWithThreeInterceptors) {
    const NetworkSpec spec = load_network(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "networks" / "blockade.json");
    ActivationNetwork net(spec);
    const std::size_t blockade = *spec.node("blockade");
    for (int i = 0; i < 100; ++i) net.step(std::vector<double>{0.0, 0.0});
    EXPECT_FALSE(net.detected(blockade));
    int frames = 0;
    while (!net.detected(blockade) && frames < 100) {
        net.step(std::vector<double>{1.0, 0.0});  // the planner's input: ≥ 3 interceptors this frame
        ++frames;
    }
    EXPECT_TRUE(net.detected(blockade));
    EXPECT_LE(frames, 5) << "a blockade is detected within a few frames of forming";
}

TEST(Activation, BadNetworksNameTheField) {
    expect_error([](nlohmann::json& d) { d["nodes"][0]["input"]["evidence"] = "waving"; }, "/nodes/0/input/evidence",
                 "unknown evidence 'waving'");
    expect_error([](nlohmann::json& d) { d["links"].push_back({{"from", "b"}, {"to", "a"}}); }, "/links", "cycle");
    expect_error([](nlohmann::json& d) { d["links"][0]["to"] = "c"; }, "/links/0/to", "no node 'c'");
    expect_error([](nlohmann::json& d) { d["links"][0]["weight"] = "heavy"; }, "/links/0/weight", "");
    expect_error([](nlohmann::json& d) { d["nodes"][1]["id"] = "a"; }, "/nodes/1/id", "duplicate node id 'a'");
    expect_error([](nlohmann::json& d) { d["nodes"][1]["colour"] = "red"; }, "/nodes/1/colour", "unknown field");
    expect_error([](nlohmann::json& d) { d["decay"] = 1.5; }, "/decay", "(0, 1]");
    expect_error([](nlohmann::json& d) { d["links"] = nlohmann::json::array(); }, "/nodes",
                 "node 'b' has neither an input nor an incoming link");
}

TEST(Activation, NonFiniteWeightIsRefusedWithItsLine) {
    const auto tmp = std::filesystem::temp_directory_path() / ("navint_net_" + std::to_string(::getpid()) + ".json");
    std::ofstream(tmp) << "{\"navint_network\": 1, \"name\": \"x\",\n \"nodes\": [{\"id\": \"a\", \"input\": "
                          "{\"evidence\": \"pass\"}}, {\"id\": \"b\"}],\n \"links\": [{\"from\": \"a\", \"to\": "
                          "\"b\", \"weight\": NaN}]}\n";
    EXPECT_THROW(load_network(tmp), FileError);
    std::filesystem::remove(tmp);
}

TEST(Evidence, BlockadeNeedsThreeDistinctInterceptorsOfTheSameVessel) {
    const NetworkSpec spec = load_network(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "networks" / "blockade.json");
    const std::size_t intercepts = *spec.node("intercepts");
    Poses poses;
    // Each held four recognition frames in a row: the shipped network's min_steps.
    std::vector<Recognized> r{{10, 1, Intention::intercept, 4},
                              {11, 1, Intention::intercept, 5},
                              {12, 2, Intention::intercept, 4},   // another vessel
                              {10, 1, Intention::intercept, 4}};  // the same ship twice
    EXPECT_EQ(origin_inputs(spec, 1, r, {}, poses)[intercepts], 0.0) << "two distinct ships are not a blockade";
    r.push_back({13, 1, Intention::intercept, 3});
    EXPECT_EQ(origin_inputs(spec, 1, r, {}, poses)[intercepts], 0.0) << "an intercept three frames old counted";
    r.back().held_steps = 4;
    EXPECT_EQ(origin_inputs(spec, 1, r, {}, poses)[intercepts], 1.0);
    EXPECT_EQ(origin_inputs(spec, 2, r, {}, poses)[intercepts], 0.0);
}

TEST(Evidence, AspectAndPerActorInputs) {
    const auto dir = std::filesystem::path(NAVINT_SCENARIOS_DIR) / "networks";
    const NetworkSpec hammer = load_network(dir / "hammer_and_anvil.json");
    const std::size_t astern = *hammer.node("approach_astern");
    Poses poses{{1, {{0, 0}, 0.0}},          // the vessel, heading north
                {20, {{0, -2000}, 0.0}},     // astern of it
                {21, {{0, 2000}, 3.14159}},  // ahead of it
                {22, {{2000, 0}, 0.0}}};     // abeam
    EXPECT_EQ(aspect_of(poses[1], poses[20]), Aspect::astern);
    EXPECT_EQ(aspect_of(poses[1], poses[21]), Aspect::ahead);
    EXPECT_EQ(aspect_of(poses[1], poses[22]), Aspect::abeam);
    std::vector<Recognized> ahead_only{{21, 1, Intention::approach}, {22, 1, Intention::approach}};
    EXPECT_EQ(origin_inputs(hammer, 1, ahead_only, {}, poses)[astern], 0.0);
    ahead_only.push_back({20, 1, Intention::approach});
    EXPECT_EQ(origin_inputs(hammer, 1, ahead_only, {}, poses)[astern], 1.0);

    const NetworkSpec threat = load_network(dir / "threat.json");
    const std::vector<Abnormal> hiding{{"hiding", 20, 1}, {"hiding", 21, 1}, {"restricted_zone", 22, 1}};
    const auto in = origin_inputs(threat, 1, ahead_only, hiding, poses);
    EXPECT_EQ(in[*threat.node("hiding")], 2.0) << "per ship: two ships hiding";
    EXPECT_EQ(in[*threat.node("approach")], 3.0);
    EXPECT_EQ(in[*threat.node("restricted_zone")], 1.0);
    EXPECT_EQ(in[*threat.node("intercept")], 0.0);
}
