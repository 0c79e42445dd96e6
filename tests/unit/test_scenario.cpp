#include "navint/common/error.hpp"
#include "navint/common/json_reader.hpp"
#include "navint/common/scenario.hpp"
#include "navint/controller/policy.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <functional>

using namespace navint;
using nlohmann::json;

namespace {

json minimal() {
    return json::parse(R"({
      "navint_scenario": 1,
      "name": "minimal",
      "bounds": {"min": [0, 0], "max": [1000, 1000]},
      "land": [{"name": "rock", "outline": [[400, 400], [600, 400], [600, 600], [400, 600]]}],
      "agents": [
        {"id": 1, "name": "navy one", "class": "navy", "length_m": 100, "max_speed_mps": 10,
         "max_accel_mps2": 0.2, "max_turn_rate_deg_s": 3, "start": {"position": [100, 100], "heading_deg": 90, "speed_mps": 5}},
        {"id": 2, "name": "trawler", "class": "fishing", "length_m": 20, "max_speed_mps": 5,
         "max_accel_mps2": 0.2, "max_turn_rate_deg_s": 5, "start": {"position": [800, 800]}}
      ],
      "plans": [{"agent": 2, "orders": [{"at_s": 0, "waypoints": [[900, 900], [800, 900]], "loop": true, "speed_mps": 3},
                                        {"at_s": 60, "heading_deg": 180}]}]
    })");
}

std::filesystem::path write_temp(const std::string& text) {
    static int counter = 0;
    auto path = std::filesystem::temp_directory_path() /
                ("navint_scenario_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".json");
    std::ofstream(path) << text;
    return path;
}

/// Loads the document from a file and expects a FileError at `field` whose problem contains `needle`.
void expect_error(const std::string& text, const std::string& field, const std::string& needle) {
    const auto path = write_temp(text);
    try {
        load_scenario(path);
        ADD_FAILURE() << "loaded a bad scenario; expected an error at " << field;
    } catch (const FileError& e) {
        EXPECT_EQ(e.file(), path.string());
        EXPECT_EQ(e.field(), field) << e.what();
        EXPECT_NE(e.problem().find(needle), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
}

void expect_error(const std::function<void(json&)>& mutate, const std::string& field, const std::string& needle) {
    json doc = minimal();
    mutate(doc);
    expect_error(doc.dump(2), field, needle);
}

}  // namespace

TEST(Scenario, LoadsAValidFile) {
    const auto path = write_temp(minimal().dump());
    const Scenario s = load_scenario(path);
    std::filesystem::remove(path);
    EXPECT_EQ(s.name, "minimal");
    ASSERT_EQ(s.agents.size(), 2U);
    EXPECT_EQ(s.agents[0].agent_class, AgentClass::navy);
    EXPECT_DOUBLE_EQ(s.agents[0].beam_m, 100.0 / 6.0);  // default beam
    EXPECT_DOUBLE_EQ(s.physics_hz, 30.0);
    ASSERT_EQ(s.plans.size(), 1U);
    EXPECT_EQ(s.plans[0].orders.size(), 2U);
    EXPECT_TRUE(s.plans[0].orders[0].loop);
    EXPECT_EQ(s.plans[0].orders[1].heading_deg, 180.0);
    EXPECT_DOUBLE_EQ(s.rules.restricted_range_m, 100.0);
}

TEST(Scenario, RoundTripsThroughSave) {
    for (const auto& file :
         {std::filesystem::path(NAVINT_SCENARIOS_DIR) / "harbour.json", write_temp(minimal().dump())}) {
        const Scenario original = load_scenario(file);
        const auto saved = write_temp("");
        save_scenario(original, saved);
        const Scenario again = load_scenario(saved);
        EXPECT_EQ(original, again) << file;
        // And the saved text is stable: saving the reloaded scenario gives the same bytes.
        const auto saved_again = write_temp("");
        save_scenario(again, saved_again);
        EXPECT_EQ(read_json_file(saved), read_json_file(saved_again));
        std::filesystem::remove(saved);
        std::filesystem::remove(saved_again);
    }
}

TEST(ScenarioErrors, UnknownField) {
    expect_error([](json& d) { d["agents"][1]["colour"] = "red"; }, "/agents/1/colour", "unknown field");
    expect_error([](json& d) { d["speling"] = 1; }, "/speling", "unknown field");
}

TEST(ScenarioErrors, WrongType) {
    expect_error([](json& d) { d["agents"][0]["max_speed_mps"] = "fast"; }, "/agents/0/max_speed_mps",
                 "expected a number, got a string");
    expect_error([](json& d) { d["agents"] = json::object(); }, "/agents", "expected an array");
    expect_error([](json& d) { d["agents"][0]["start"]["position"] = json::array({1}); }, "/agents/0/start/position",
                 "expected a point");
}

TEST(ScenarioErrors, MissingField) {
    expect_error([](json& d) { d["agents"][0].erase("length_m"); }, "/agents/0/length_m", "missing required field");
}

TEST(ScenarioErrors, MissingAgent) {
    expect_error([](json& d) { d["plans"][0]["agent"] = 7; }, "/plans/0/agent", "no agent with id 7");
}

TEST(ScenarioErrors, PolygonWithTooFewPoints) {
    expect_error([](json& d) { d["land"][0]["outline"] = json::parse("[[0,0],[10,0]]"); }, "/land/0/outline",
                 "at least 3 points");
}

TEST(ScenarioErrors, SelfIntersectingPolygon) {
    expect_error([](json& d) { d["land"][0]["outline"] = json::parse("[[400,400],[600,600],[600,400],[400,600]]"); },
                 "/land/0/outline", "intersects itself");
}

TEST(ScenarioErrors, NaNIsASyntaxErrorWithLineAndColumn) {
    std::string text = minimal().dump(2);
    const auto at = text.find("\"length_m\": 100");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 15, "\"length_m\": NaN");
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    const auto path = write_temp(text);
    try {
        load_scenario(path);
        ADD_FAILURE() << "accepted NaN";
    } catch (const FileError& e) {
        EXPECT_NE(e.field().find("line " + std::to_string(line) + ","), std::string::npos) << e.what();
        EXPECT_NE(e.problem().find("invalid literal"), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
}

TEST(ScenarioErrors, NonFiniteNumber) {
    std::string text = minimal().dump(2);
    const auto at = text.find("\"length_m\": 100");
    text.replace(at, 15, "\"length_m\": 1e999");
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    const auto path = write_temp(text);
    try {
        load_scenario(path);
        ADD_FAILURE() << "accepted 1e999";
    } catch (const FileError& e) {
        EXPECT_NE(e.field().find("line " + std::to_string(line) + ","), std::string::npos) << e.what();
        EXPECT_NE(e.problem().find("not a finite number"), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
}

TEST(ScenarioErrors, AgentStartingOnLand) {
    expect_error(
        [](json& d) {
            d["agents"][1]["start"]["position"] = json::array({500, 500});
        },
        "/agents/1/start/position", "starts on land ('rock')");
}

TEST(ScenarioErrors, DuplicateId) {
    expect_error([](json& d) { d["agents"][1]["id"] = 1; }, "/agents/1/id", "duplicate agent id 1");
}

TEST(ScenarioErrors, ValuesOutOfRange) {
    expect_error([](json& d) { d["agents"][0]["max_speed_mps"] = -1; }, "/agents/0/max_speed_mps", "must be > 0");
    expect_error([](json& d) { d["agents"][0]["class"] = "submarine"; }, "/agents/0/class",
                 "unknown class 'submarine'");
    expect_error([](json& d) { d["plans"][0]["orders"][0]["speed_mps"] = 50; }, "/plans/0/orders/0/speed_mps",
                 "max_speed_mps");
    expect_error([](json& d) { d["plans"][0]["orders"][1]["at_s"] = -5; }, "/plans/0/orders/1/at_s", "must be >= 0");
    expect_error(
        [](json& d) {
            d["agents"][0]["start"]["position"] = json::array({5000, 100});
        },
        "/agents/0/start/position", "outside the world bounds");
    expect_error([](json& d) { d["navint_scenario"] = 2; }, "/navint_scenario", "unsupported format version");
}

TEST(ScenarioErrors, UnreadableFile) {
    try {
        load_scenario("/nonexistent/navint.json");
        ADD_FAILURE();
    } catch (const FileError& e) {
        EXPECT_EQ(e.problem(), "cannot open file");
    }
}

TEST(Policy, LoadsTheShippedExample) {
    const auto p = controller::load_policy(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "policies" / "evade.json");
    ASSERT_EQ(p.rules.size(), 2U);
    EXPECT_EQ(p.rules[0].when_intention, Intention::intercept);
    EXPECT_EQ(p.rules[0].vessel_class, AgentClass::navy);
    EXPECT_EQ(p.rules[1].when_threat_above, 0.7);
}

TEST(Policy, BadFilesNameTheField) {
    auto expect_policy_error = [](const std::string& text, const std::string& field, const std::string& needle) {
        const auto path = write_temp(text);
        try {
            controller::load_policy(path);
            ADD_FAILURE() << "accepted " << text;
        } catch (const FileError& e) {
            EXPECT_EQ(e.field(), field) << e.what();
            EXPECT_NE(e.problem().find(needle), std::string::npos) << e.what();
        }
        std::filesystem::remove(path);
    };
    expect_policy_error(R"({"navint_policy": 1, "rules": [{"when_intention": "hide"}]})", "/rules/0/when_intention",
                        "unknown intention 'hide'");
    expect_policy_error(R"({"navint_policy": 1, "rules": [{"when_threat_above": 1.5}]})", "/rules/0/when_threat_above",
                        "within [0, 1]");
    expect_policy_error(R"({"navint_policy": 1, "rules": [{"turn_away": true}]})", "/rules/0",
                        "needs when_intention or when_threat_above");
    expect_policy_error(R"({"navint_policy": 1, "rules": [{"when_intention": "pass", "colour": 1}]})",
                        "/rules/0/colour", "unknown field");
}

TEST(ScenarioErrors, BadBehaviours) {
    expect_error(
        [](json& d) {
            d["plans"][0]["orders"][1] =
                json::parse(R"({"at_s": 60, "behaviour": {"type": "intercept", "target": 9}})");
        },
        "/plans/0/orders/1/behaviour/target", "no agent with id 9");
    expect_error(
        [](json& d) {
            d["plans"][0]["orders"][1] = json::parse(R"({"at_s": 60, "behaviour": {"type": "dance", "target": 1}})");
        },
        "/plans/0/orders/1/behaviour/type", "unknown behaviour 'dance'");
    expect_error(
        [](json& d) {
            d["plans"][0]["orders"][1] = json::parse(R"({"at_s": 60, "behaviour": {"type": "follow", "target": 2}})");
        },
        "/plans/0/orders/1/behaviour/target", "cannot follow itself");
    expect_error(
        [](json& d) {
            d["plans"][0]["orders"][1] =
                json::parse(R"({"at_s": 60, "speed_mps": 2, "behaviour": {"type": "follow", "target": 1}})");
        },
        "/plans/0/orders/1/behaviour", "not both");
    expect_error(
        [](json& d) { d["truth"] = json::parse(R"([{"actor": 2, "intention": "pass", "start_s": 5, "end_s": 1}])"); },
        "/truth/0/end_s", "before start_s");
}
