// Training and evaluation of the low-level recognizer, in-process.

#include "lowlevel.hpp"

#include "navint/common/error.hpp"
#include "navint/common/json_reader.hpp"
#include "navint/common/model.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

using namespace navint;
using namespace navint::tools;

namespace {

std::filesystem::path models_path() { return std::filesystem::path(NAVINT_SCENARIOS_DIR) / "models" / "default.json"; }

void expect_model_error(const std::function<void(nlohmann::json&)>& mutate, const std::string& field,
                        const std::string& needle) {
    nlohmann::json doc = read_json_file(models_path());
    mutate(doc);
    try {
        model_set_from_json(doc, "m.json");
        ADD_FAILURE() << "accepted a bad model file; expected an error at " << field;
    } catch (const FileError& e) {
        EXPECT_EQ(e.field(), field) << e.what();
        EXPECT_NE(e.problem().find(needle), std::string::npos) << e.what();
    }
}

void expect_training_gives(const std::filesystem::path& path) {
    const ModelSet committed = load_model_set(path);
    const auto scenarios =
        load_labelled_scenarios(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "generated" / "training");
    const TrainReport report = train(scenarios, train_options_of(committed));
    ASSERT_EQ(report.models.models.size(), 6U);  // five intentions and the background
    EXPECT_EQ(std::count_if(report.models.models.begin(), report.models.models.end(),
                            [](const HmmModel& h) { return h.background; }),
              1);
    EXPECT_TRUE(report.models == committed) << path << " is stale: train it again (scenarios/models/README.md)";
}

}  // namespace

TEST(Models, CommittedModelsAreWhatTrainingGivesNow) { expect_training_gives(models_path()); }

// The sensors' models: every training run's symbols drawn under the perfect, AIS and radar
// profiles (the training record names them), the cones and speed trend with margins.
TEST(Models, CommittedSensorModelsAreWhatTrainingGivesNow) {
    const auto path = std::filesystem::path(NAVINT_SCENARIOS_DIR) / "models" / "sensors.json";
    EXPECT_EQ(train_options_of(load_model_set(path)).sensors.size(), 3U);
    expect_training_gives(path);
}

TEST(Models, TrainingOptionsAreReadBackFromTheRecord) {
    ModelSet m;
    m.features = {{Feature::distance_trend, 7.0}, {Feature::closest_approach, 80.0}};
    m.symbol_period_s = 1.5;
    m.threshold_per_symbol = -7.5;
    m.min_symbols = 2;
    m.filter.forgetting = 0.9;
    m.training_info =
        R"({"seed": 7, "restarts": 5, "folds": 3, "background_runs": 10,
            "cross_validation": {"pass": {"4": -1.2, "2": -1.5, "3": -1.3}}})";
    TrainOptions o = train_options_of(m);
    EXPECT_EQ(o.features, m.features);
    EXPECT_EQ(o.symbol_period_s, 1.5);
    EXPECT_EQ(o.threshold_per_symbol, -7.5);
    EXPECT_EQ(o.min_symbols, 2);
    EXPECT_EQ(o.filter, m.filter);
    EXPECT_EQ(o.baum_welch.seed, 7U);
    EXPECT_EQ(o.baum_welch.restarts, 5);
    EXPECT_EQ(o.folds, 3);
    EXPECT_EQ(o.background_runs, 10U);
    EXPECT_EQ(o.state_candidates, (std::vector<int>{2, 3, 4}));
    // No record, or one that is not an object: navint train's defaults.
    for (const std::string info : {"", "[1, 2]", "not json"}) {
        m.training_info = info;
        o = train_options_of(m);
        EXPECT_EQ(o.baum_welch.restarts, kTrainRestarts) << info;
        EXPECT_EQ(o.folds, 4) << info;
        EXPECT_EQ(o.baum_welch.seed, 1U) << info;
        EXPECT_EQ(o.state_candidates, (std::vector<int>{2, 3, 4, 5, 6})) << info;
    }
}

TEST(Evaluation, SeedRangesAreFirstAndCount) {
    EXPECT_EQ(parse_seed_range("1:5", "--seeds"), std::make_pair(std::uint64_t{1}, std::uint64_t{5}));
    EXPECT_EQ(parse_seed_range("200001:40", "--seeds"), std::make_pair(std::uint64_t{200001}, std::uint64_t{40}));
    for (const std::string bad : {"", "5", "1:", ":3", "1:0", "-1:2", "1:-2", "1:2x", "a:b"}) {
        try {
            parse_seed_range(bad, "--seeds");
            ADD_FAILURE() << "accepted '" << bad << "'";
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find("--seeds: expected FIRST:COUNT"), std::string::npos) << e.what();
        }
    }
}

TEST(Models, EachFeatureHasItsOwnShortName) {
    // The trace's column headings: four letters at most, none shared (the first four letters of the
    // names were: "targ" for both target_faces_actor and target_aspect).
    std::set<std::string_view> seen;
    std::stringstream names(feature_names());  // "distance_trend, bearing_trend, ..."
    for (std::string name; std::getline(names >> std::ws, name, ',');) {
        const auto f = feature_from_string(name);
        ASSERT_TRUE(f) << name;
        const std::string_view a = abbreviation(*f);
        EXPECT_FALSE(a.empty()) << name;
        EXPECT_LE(a.size(), 4U) << name;
        EXPECT_TRUE(seen.insert(a).second) << name << ": " << a << " is taken";
    }
    EXPECT_EQ(seen.size(), 11U);  // every feature was read from the list
}

TEST(Models, RoundTripThroughTheFile) {
    const ModelSet m = load_model_set(models_path());
    const auto tmp = std::filesystem::temp_directory_path() / ("navint_models_" + std::to_string(::getpid()) + ".json");
    save_model_set(m, tmp);
    EXPECT_TRUE(load_model_set(tmp) == m);
    std::filesystem::remove(tmp);
}

TEST(Models, BadFilesNameTheField) {
    expect_model_error([](nlohmann::json& d) { d["models"][0]["a"][0][0] = 0.9; }, "/models/0/a/0", "sum to");
    expect_model_error([](nlohmann::json& d) { d["models"][1]["pi"].erase(0); }, "/models/1/pi", "expected");
    expect_model_error([](nlohmann::json& d) { d["models"][0]["b"][0][0] = -0.1; }, "/models/0/b/0/0", "negative");
    expect_model_error([](nlohmann::json& d) { d["features"][0]["name"] = "vibes"; }, "/features/0/name",
                       "unknown feature 'vibes'");
    expect_model_error([](nlohmann::json& d) { d["models"][2]["intention"] = "hide"; }, "/models/2/intention",
                       "unknown intention");
    expect_model_error([](nlohmann::json& d) { d["filter"]["mode"] = "kalman"; }, "/filter/mode",
                       "unknown filter mode");
    expect_model_error([](nlohmann::json& d) { d["filter"]["manoeuvre_margin"] = -1.0; }, "/filter/manoeuvre_margin",
                       ">= 0");
    expect_model_error([](nlohmann::json& d) { d["filter"]["manoeuvre_turn_deg"] = 180.0; },
                       "/filter/manoeuvre_turn_deg", "within (0, 180)");
    expect_model_error([](nlohmann::json& d) { d["filter"]["manoeuvre_speed_mps"] = 0.0; },
                       "/filter/manoeuvre_speed_mps", "> 0");
    expect_model_error([](nlohmann::json& d) { d["filter"]["manoeuvre_min_symbols"] = -2; },
                       "/filter/manoeuvre_min_symbols", "");
    expect_model_error(
        [](nlohmann::json& d) {
            d["models"][0]["b"][0] = nlohmann::json::array({0.5, 0.5});
        },
        "/models/0/b/0", "expected " + std::to_string(load_model_set(models_path()).symbols()) + " values");
}

TEST(Models, NanIsRefusedWithItsLine) {
    const auto tmp = std::filesystem::temp_directory_path() / ("navint_nan_" + std::to_string(::getpid()) + ".json");
    std::ofstream(tmp) << "{\n \"navint_models\": 1,\n \"symbol_period_s\": NaN\n}\n";
    try {
        load_model_set(tmp);
        ADD_FAILURE();
    } catch (const FileError& e) {
        EXPECT_NE(e.field().find("line 3"), std::string::npos) << e.what();
    }
    std::filesystem::remove(tmp);
}

// The issue's bars, which the committed models meet on the 200 test scenarios (README,
// "Recognition"): accuracy 100% for every intention, early detection and correct duration at
// least as good as the thesis's Table 4.1, and ≤ 25% / ≥ 90% for pass and overtake.
TEST(Evaluation, TestSetMeetsTheThesisBars) {
    const ModelSet models = load_model_set(models_path());
    const auto scenarios = load_labelled_scenarios(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "generated" / "test");
    ASSERT_EQ(scenarios.size(), 200U);
    std::map<Intention, std::vector<RunTrace>> traces;
    for (const Scenario& s : scenarios) {
        RunTrace t = evaluate_scenario(s, models, {});
        traces[t.truth].push_back(std::move(t));
    }
    // Thesis Table 4.1: early detection, correct duration (%).
    const std::map<Intention, std::pair<double, double>> thesis{{Intention::approach, {8.95, 90.9}},
                                                                {Intention::pass, {25.0, 96.5}},
                                                                {Intention::overtake, {25.0, 90.0}},
                                                                {Intention::follow, {1.92, 99.3}},
                                                                {Intention::intercept, {11.3, 88.8}}};
    ASSERT_EQ(traces.size(), thesis.size());
    for (const auto& [intention, runs] : traces) {
        const IntentionScore s = score(runs);
        EXPECT_EQ(s.runs, 40);
        EXPECT_DOUBLE_EQ(s.accuracy, 100.0) << to_string(intention);
        EXPECT_LE(s.early_detection, thesis.at(intention).first) << to_string(intention);
        EXPECT_GE(s.correct_duration, thesis.at(intention).second) << to_string(intention);
    }
}

// What a shore station's AIS receiver or radar gives, through the tracker, with the sensors' own
// models (the profiles name them): every intention recognized in the end on the committed test set.
TEST(Evaluation, UnderAisAndRadarEveryIntentionIsRecognized) {
    const auto scenarios = load_labelled_scenarios(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "generated" / "test");
    for (const std::string name : {"ais", "radar"}) {
        Noise sensor;
        sensor.sensor = perception::resolve_sensor(name);
        ASSERT_FALSE(sensor.sensor->models.empty()) << name;
        const ModelSet models = load_model_set(sensor.sensor->models);
        for (const auto& [intention, runs] : evaluate_scenarios(scenarios, models, sensor)) {
            const IntentionScore s = score(runs);
            EXPECT_GE(s.accuracy, name == "ais" ? 95.0 : 90.0) << name << ": " << to_string(intention);
            EXPECT_GE(s.correct_duration, 84.0) << name << ": " << to_string(intention);
        }
    }
}

TEST(Evaluation, ScoreFollowsTheDefinitions) {
    RunTrace t;
    t.truth = Intention::pass;
    t.duration_s = 10.0;
    for (int i = 0; i <= 10; ++i) {
        t.time_s.push_back(i);
        // wrong until t=2, right at 2..3, wrong at 4, right from 5 on
        const bool right = (i >= 2 && i <= 3) || i >= 5;
        t.recognized.push_back(right ? std::optional(Intention::pass) : std::optional(Intention::follow));
    }
    const IntentionScore s = score({t});
    EXPECT_DOUBLE_EQ(s.accuracy, 100.0);
    EXPECT_DOUBLE_EQ(s.early_detection, 50.0);  // right without a break from t = 5 of 10
    EXPECT_NEAR(s.correct_duration, 100.0 * 8.0 / 11.0, 1e-9);
}
