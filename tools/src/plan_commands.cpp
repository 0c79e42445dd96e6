// `navint eval complex` (Table 4.2), `navint eval highlevel` (Table 5.1, Figures 5.3 and 5.4) and
// `navint eval intents` (every step's output): the scenarios through the whole pipeline in-process.

#include "commands.hpp"
#include "highlevel.hpp"
#include "lowlevel.hpp"
#include "report.hpp"

#include "navint/common/app.hpp"
#include "navint/common/error.hpp"
#include "navint/common/logging.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>

namespace navint::tools {

namespace {

struct PlanEvalCli {
    std::string models;
    std::string networks;
    std::vector<std::string> scenarios;
    bool json = false;
    bool no_visibility = false;
    double symbol_phase_s = 0.0;
    std::string plot_dir;
    std::string report;
};

double round2(double v) { return std::round(v * 100.0) / 100.0; }

struct Loaded {
    ModelSet models;
    planner::NetworkSet networks;
    PipelineOptions options;
};

Loaded load_inputs(const PlanEvalCli& c) {
    Loaded l;
    l.models = load_model_set(c.models.empty() ? scenarios_dir() / "models" / "default.json"
                                               : std::filesystem::path(c.models));
    l.networks =
        planner::load_networks(c.networks.empty() ? scenarios_dir() / "networks" : std::filesystem::path(c.networks));
    l.options.visibility = !c.no_visibility;
    check_symbol_phase(c.symbol_phase_s, l.models);
    l.options.symbol_phase_s = c.symbol_phase_s;
    return l;
}

/// What the figures were made under: local views or global knowledge, and the symbol steps' phase
/// where it is not 0.
std::string conditions(const Loaded& l) {
    std::string out = l.options.visibility ? "local views" : "global knowledge";
    if (l.options.symbol_phase_s > 0.0)
        out += fmt::format(", symbol steps at {} s + k × {} s", l.options.symbol_phase_s, l.models.symbol_period_s);
    return out;
}

Scenario load_named(const std::string& name) {
    const std::filesystem::path given(name);
    if (given.extension() == ".json" || std::filesystem::exists(given)) return load_scenario(given);
    return load_scenario(scenarios_dir() / (name + ".json"));
}

/// How far a run of `s` is at `step`, 0–1 (for a status line).
double run_fraction(const Scenario& s, const PipelineStep& step) {
    return s.duration_s > 0 ? step.time_s / s.duration_s : 0.0;
}

std::vector<PipelineStep> run_with_status(const Scenario& s, const Loaded& l) {
    app::StatusLine status(stderr, std::chrono::seconds(2));
    auto steps = run_pipeline(s, l.models, l.networks, l.options,
                              [&](const PipelineStep& step) { status.update(s.name, run_fraction(s, step)); });
    status.finish();
    return steps;
}

/// One row of Table 5.1 judged on its scenario's run: the plan's truth (at the naval vessel the
/// scenario's intercepts are aimed at) and what the planner did.
std::pair<PlanTruth, PlanResult> judge_plan(const ThesisPlan& row, const Scenario& s,
                                            const std::vector<PipelineStep>& steps) {
    std::optional<PlanTruth> truth;
    for (const AgentSpec& a : s.agents) {
        if (a.agent_class == AgentClass::navy && (truth = plan_truth(s, row.plan, a.id))) break;
    }
    if (!truth) throw Error("scenario '" + s.name + "': its truth labels hold no " + row.plan);
    return {*truth, evaluate_plan(*truth, steps)};
}

// The scenarios of Table 4.2: the thesis's five, and two with nothing hostile in them (false alarms only).
const std::vector<std::string> kComplexScenarios{"hormuz",           "san_diego", "hide",   "blockade",
                                                 "hammer_and_anvil", "harbour",   "transit"};

/// The scenarios of kComplexScenarios, read once, by name.
std::map<std::string, Scenario> load_complex_scenarios() {
    std::map<std::string, Scenario> out;
    for (const std::string& name : kComplexScenarios) out.emplace(name, load_named(name));
    return out;
}

struct PlanTables {
    std::vector<ComplexResult> complex;
    std::vector<std::size_t> false_alarms;
    std::vector<PlanResult> plans;
};

/// Tables 4.2 and 5.1 of one configuration: each complex scenario (in kComplexScenarios' order, from
/// `scenarios`) through the pipeline and judged, with its false alarms, and each thesis plan (in
/// thesis_plans()' order) judged on its scenario's run. `progress` sees every step of every run.
PlanTables run_plan_tables(const Loaded& l, const std::map<std::string, Scenario>& scenarios,
                           const std::function<void(const Scenario&, std::size_t, const PipelineStep&)>& progress) {
    PlanTables t;
    std::map<std::string, std::vector<PipelineStep>> runs;
    for (std::size_t i = 0; i < kComplexScenarios.size(); ++i) {
        const Scenario& s = scenarios.at(kComplexScenarios[i]);
        auto steps =
            run_pipeline(s, l.models, l.networks, l.options, [&](const PipelineStep& step) { progress(s, i, step); });
        t.complex.push_back(evaluate_complex(s, steps));
        t.false_alarms.push_back(false_alarms(s, steps).size());
        runs.emplace(kComplexScenarios[i], std::move(steps));
    }
    for (const ThesisPlan& p : thesis_plans())
        t.plans.push_back(judge_plan(p, scenarios.at(p.scenario), runs.at(p.scenario)).second);
    return t;
}

int run_complex(const PlanEvalCli& c) {
    logging::setup("warn");
    const Loaded l = load_inputs(c);
    const std::vector<std::string> names = c.scenarios.empty() ? kComplexScenarios : c.scenarios;
    nlohmann::json out = {{"visibility", l.options.visibility}, {"symbol_phase_s", l.options.symbol_phase_s}};
    if (!c.json) {
        std::printf("Table 4.2 — key intentions of the complex scenarios (%s)\n", conditions(l).c_str());
        std::printf("%-18s %5s | %9s | %11s %9s | %s\n", "scenario", "keys", "accuracy", "early det.", "(thesis)",
                    "false alarms");
    }
    HtmlReport report("navint — key intentions of the complex scenarios (thesis Table 4.2)");
    std::vector<std::vector<std::string>> report_rows;
    std::vector<std::string> timelines;
    for (const std::string& name : names) {
        const Scenario s = load_named(name);
        const auto steps = run_with_status(s, l);
        const ComplexResult r = evaluate_complex(s, steps);
        const auto alarms = false_alarms(s, steps);
        {
            const auto t = thesis_complex().find(s.name);
            report_rows.push_back({s.name, std::to_string(r.keys.size()), r.keys.empty() ? "-" : fixed(r.accuracy, 1),
                                   r.keys.empty() ? "-" : fixed(r.early_detection),
                                   t == thesis_complex().end() ? "-" : fixed(t->second),
                                   std::to_string(alarms.size())});
            if (!r.keys.empty())
                timelines.push_back("<h3>" + s.name + "</h3>" + timeline_svg(pair_timelines(s, steps), s.duration_s));
        }
        nlohmann::json alarm_list = nlohmann::json::array();
        for (const FalseAlarm& a : alarms) {
            alarm_list.push_back({{"what", a.what},
                                  {"actor", a.actor},
                                  {"vessel", a.vessel},
                                  {"start_s", round2(a.start_s)},
                                  {"end_s", round2(a.end_s)}});
        }
        nlohmann::json keys = nlohmann::json::array();
        for (const KeyIntention& k : r.keys) {
            keys.push_back({{"actor", k.label.actor},
                            {"target", k.label.target},
                            {"intention", std::string(to_string(k.label.intention))},
                            {"start_s", k.label.start_s},
                            {"end_s", k.label.end_s.value_or(s.duration_s)},
                            {"right", k.judged.final_right},
                            {"early_detection", round2(k.judged.early_detection)},
                            {"correct_duration", round2(k.judged.correct_duration)}});
        }
        out["scenarios"][s.name] = {
            {"accuracy", r.keys.empty() ? nlohmann::json(nullptr) : nlohmann::json(round2(r.accuracy))},
            {"early_detection", r.keys.empty() ? nlohmann::json(nullptr) : nlohmann::json(round2(r.early_detection))},
            {"keys", keys},
            {"false_alarms", alarm_list}};
        if (!c.json) {
            const auto t = thesis_complex().find(s.name);
            const std::string thesis = t == thesis_complex().end() ? "-" : fmt::format("{:.2f}%", t->second);
            if (r.keys.empty()) {
                std::printf("%-18s %5zu | %9s | %11s %9s | %zu\n", s.name.c_str(), r.keys.size(), "-", "-",
                            thesis.c_str(), alarms.size());
            } else {
                std::printf("%-18s %5zu | %8.1f%% | %10.2f%% %9s | %zu\n", s.name.c_str(), r.keys.size(), r.accuracy,
                            r.early_detection, thesis.c_str(), alarms.size());
            }
            for (const KeyIntention& k : r.keys) {
                std::printf("    %3u %-10s %3u [%5.0f, %5.0f] s: %-5s early %6.2f%%, right %5.1f%% of the time\n",
                            k.label.actor, std::string(to_string(k.label.intention)).c_str(), k.label.target,
                            k.label.start_s, k.label.end_s.value_or(s.duration_s),
                            k.judged.final_right ? "right" : "WRONG", k.judged.early_detection,
                            k.judged.correct_duration);
            }
            for (const FalseAlarm& a : alarms) {
                if (a.actor != 0) {
                    std::printf("    false alarm: %u %s %u over [%.0f, %.0f] s\n", a.actor, a.what.c_str(), a.vessel,
                                a.start_s, a.end_s);
                } else {
                    std::printf("    false alarm: %s against %u over [%.0f, %.0f] s\n", a.what.c_str(), a.vessel,
                                a.start_s, a.end_s);
                }
            }
        }
    }
    if (!c.report.empty()) {
        report.paragraph(std::string("The whole pipeline in-process (") + conditions(l) +
                         "). Early detection: t*/T over each key intention's interval, lower is better. False alarms: "
                         "an approach or intercept toward a naval vessel or hiding from one, held 10 s or more, or a "
                         "plan, that neither a truth label nor the scenario's orders back.");
        report.table({"scenario", "key intentions", "right %", "early detection %", "thesis %", "false alarms"},
                     report_rows);
        report.heading(
            "Recognized per pair over time (outline: the truth label; fill: what was recognized, by intention)");
        for (const auto& t : timelines) report.svg(t);
        report.write(c.report);
        if (!c.json) std::printf("wrote %s\n", c.report.c_str());
    }
    if (c.json) {
        std::printf("%s\n", out.dump().c_str());
    } else {
        std::printf(
            "early detection: t*/T over each key intention's interval, lower is better; false alarms: an "
            "approach or intercept toward a naval vessel or hiding from one, held 10 s or more, or a plan, that "
            "neither a truth label nor the scenario's orders back\n");
    }
    return 0;
}

int run_highlevel(const PlanEvalCli& c) {
    logging::setup("warn");
    const Loaded l = load_inputs(c);
    const std::vector<ThesisPlan>& rows = thesis_plans();
    std::map<std::string, Scenario> scenarios;
    std::map<std::string, std::vector<PipelineStep>> runs;
    for (const std::string& name : {std::string("blockade"), std::string("hammer_and_anvil"), std::string("transit")}) {
        scenarios.emplace(name, load_named(name));
        runs[name] = run_with_status(scenarios.at(name), l);
    }
    nlohmann::json out = {{"visibility", l.options.visibility}, {"symbol_phase_s", l.options.symbol_phase_s}};
    if (!c.json) {
        std::printf("Table 5.1 — plans recognized by the activation networks (%s)\n", conditions(l).c_str());
        std::printf("%-30s %-18s | %9s | %11s %9s | %s\n", "plan", "scenario", "accuracy", "early det.", "(thesis)",
                    "truth interval, first detected");
    }
    for (const ThesisPlan& row : rows) {
        const auto [truth, r] = judge_plan(row, scenarios.at(row.scenario), runs.at(row.scenario));
        const double accuracy = r.judged.final_right ? 100.0 : 0.0;
        out["plans"][row.key] = {
            {"accuracy", accuracy},
            {"early_detection", round2(r.judged.early_detection)},
            {"correct_duration", round2(r.judged.correct_duration)},
            {"scenario", row.scenario},
            {"vessel", truth.vessel},
            {"truth_start_s", truth.start_s},
            {"truth_end_s", truth.end_s},
            {"first_detected_s", r.first_detected_s ? nlohmann::json(*r.first_detected_s) : nlohmann::json(nullptr)},
            {"thesis_early_detection", row.early_detection}};
        if (!c.json) {
            std::printf(
                "%-30s %-18s | %8.1f%% | %10.2f%% %8.2f%% | [%.0f, %.0f] s, %s\n", row.key.c_str(),
                row.scenario.c_str(), accuracy, r.judged.early_detection, row.early_detection, truth.start_s,
                truth.end_s,
                r.first_detected_s ? (std::to_string(static_cast<int>(*r.first_detected_s)) + " s").c_str() : "never");
        }
    }
    std::map<std::string, double> peaks;
    for (const auto& [name, steps] : runs) out["peak_threat"][name] = round2(peaks[name] = peak_threat(steps));
    // Figures 5.3 and 5.4, and the transit's threat: for --report and --plot alike.
    std::vector<std::pair<std::string, LinePlot>> figures;
    if (!c.report.empty() || !c.plot_dir.empty()) {
        figures.emplace_back("fig5_3_blockade.svg",
                             activation_plot("blockade", runs.at("blockade"), l.networks, "blockade", 1));
        figures.emplace_back(
            "fig5_4_hammer_and_anvil.svg",
            activation_plot("hammer_and_anvil", runs.at("hammer_and_anvil"), l.networks, "hammer_and_anvil", 1));
        figures.emplace_back("threat_transit.svg",
                             activation_plot("transit", runs.at("transit"), l.networks, "blockade", 1));
    }
    if (!c.report.empty()) {
        HtmlReport report("navint — plans recognized by the activation networks (thesis Table 5.1)");
        std::vector<std::vector<std::string>> rows_out;
        for (const ThesisPlan& row : rows) {
            const auto& p = out["plans"][row.key];
            rows_out.push_back(
                {row.key, row.scenario, fixed(p["accuracy"].get<double>(), 1),
                 fixed(p["early_detection"].get<double>()), fixed(row.early_detection),
                 p["first_detected_s"].is_null() ? "never" : fixed(p["first_detected_s"].get<double>(), 0)});
        }
        report.table({"plan", "scenario", "right %", "early detection %", "thesis %", "first detected (s)"}, rows_out);
        report.paragraph(
            fmt::format("Peak threat level: blockade {:.1f}, hammer and anvil {:.1f}, benign transit {:.1f}.",
                        peaks.at("blockade"), peaks.at("hammer_and_anvil"), peaks.at("transit")));
        report.heading("Activation and threat over time (thesis Figures 5.3 and 5.4)");
        for (const auto& [file, plot] : figures) report.svg(render_svg(plot));
        report.write(c.report);
        if (!c.json) std::printf("wrote %s\n", c.report.c_str());
    }
    if (c.json) {
        std::printf("%s\n", out.dump().c_str());
    } else {
        std::printf("peak threat level: blockade %.2f, hammer and anvil %.2f, benign transit %.2f\n",
                    peaks.at("blockade"), peaks.at("hammer_and_anvil"), peaks.at("transit"));
    }
    if (!c.plot_dir.empty()) {
        std::filesystem::create_directories(c.plot_dir);
        const std::filesystem::path dir(c.plot_dir);
        for (const auto& [file, plot] : figures) write_svg(plot, (dir / file).string());
        if (!c.json)
            std::printf("wrote %s/{fig5_3_blockade,fig5_4_hammer_and_anvil,threat_transit}.svg\n", c.plot_dir.c_str());
    }
    return 0;
}

/// Every recognition step as one JSON line: what a lock-step run over DDS publishes, step for step.
int run_intents(const PlanEvalCli& c) {
    logging::setup("warn");
    const Loaded l = load_inputs(c);
    if (c.scenarios.size() != 1) throw ConfigError("navint eval intents: give one scenario");
    const Scenario s = load_named(c.scenarios.front());
    run_pipeline(s, l.models, l.networks, l.options, [](const PipelineStep& step) {
        nlohmann::json pairs = nlohmann::json::array();
        auto recognized = step.recognized;
        std::sort(recognized.begin(), recognized.end(), [](const auto& a, const auto& b) {
            return std::pair(a.actor, a.target) < std::pair(b.actor, b.target);
        });
        for (const auto& r : recognized)
            pairs.push_back({{"actor", r.actor}, {"target", r.target}, {"intention", to_string(r.intention)}});
        nlohmann::json plans = nlohmann::json::array();
        for (const auto& p : step.planner.plans)
            plans.push_back({{"plan", p.plan}, {"target", p.target}, {"members", p.members}});
        nlohmann::json threats = nlohmann::json::array();
        for (const auto& t : step.planner.threats) threats.push_back({{"vessel", t.vessel}, {"level", t.level}});
        const nlohmann::json line{{"frame", step.planner.frame},
                                  {"sim_time_s", step.time_s},
                                  {"pairs", pairs},
                                  {"plans", plans},
                                  {"threats", threats}};
        std::printf("%s\n", line.dump().c_str());
    });
    return 0;
}

struct PhasesCli {
    PlanEvalCli eval;
    int phases = 4;
};

/// Tables 4.2 and 5.1 at `phases` evenly spaced symbol phases: how much each figure owes to where
/// the recognizer's steps fall against the scenarios' events (README, "Where the symbol steps fall").
int run_phases(const PhasesCli& c) {
    logging::setup("warn");
    Loaded l = load_inputs(c.eval);
    const double period = l.models.symbol_period_s;
    std::vector<double> phases;
    for (int k = 0; k < c.phases; ++k) phases.push_back(period * k / c.phases);
    struct Row {
        std::string name;
        bool plan = false;  // a Table 5.1 row (its false alarms are its scenario's)
        std::optional<double> thesis;
        std::vector<std::optional<double>> early;  // per phase; nullopt: no key intention
        std::vector<double> accuracy;
        std::vector<std::size_t> false_alarms;
    };
    std::vector<Row> rows;
    for (const std::string& name : kComplexScenarios) {
        const auto t = thesis_complex().find(name);
        rows.push_back(
            {name, false, t == thesis_complex().end() ? std::nullopt : std::optional(t->second), {}, {}, {}});
    }
    for (const ThesisPlan& p : thesis_plans())
        rows.push_back({"table 5.1: " + p.key, true, p.early_detection, {}, {}, {}});
    const auto scenarios = load_complex_scenarios();  // read once, run at every phase
    for (const double phase : phases) {
        l.options.symbol_phase_s = phase;
        app::StatusLine status(stderr, std::chrono::seconds(2));
        const PlanTables t =
            run_plan_tables(l, scenarios, [&](const Scenario& s, std::size_t, const PipelineStep& step) {
                status.update(s.name, run_fraction(s, step));
            });
        status.finish();
        std::size_t i = 0;
        for (std::size_t k = 0; k < t.complex.size(); ++k) {
            const ComplexResult& r = t.complex[k];
            Row& row = rows[i++];
            row.early.push_back(r.keys.empty() ? std::nullopt : std::optional(r.early_detection));
            row.accuracy.push_back(r.accuracy);
            row.false_alarms.push_back(t.false_alarms[k]);
        }
        for (const PlanResult& r : t.plans) {
            Row& row = rows[i++];
            row.early.push_back(r.judged.early_detection);
            row.accuracy.push_back(r.judged.final_right ? 100.0 : 0.0);
        }
    }
    const auto mean = [](const std::vector<std::optional<double>>& v) -> std::optional<double> {
        double sum = 0.0;
        for (const auto& x : v) {
            if (!x) return std::nullopt;
            sum += *x;
        }
        return v.empty() ? std::nullopt : std::optional(sum / static_cast<double>(v.size()));
    };
    const auto opt = [](const std::optional<double>& v) { return v ? nlohmann::json(round2(*v)) : nlohmann::json(); };
    if (c.eval.json) {
        nlohmann::json out = {{"visibility", l.options.visibility}, {"phases_s", phases}};
        for (const Row& r : rows) {
            nlohmann::json early = nlohmann::json::array(), accuracy = nlohmann::json::array();
            for (const auto& e : r.early) early.push_back(opt(e));
            for (const double a : r.accuracy) accuracy.push_back(round2(a));
            out["rows"][r.name] = {{"early_detection", early},
                                   {"mean_early_detection", opt(mean(r.early))},
                                   {"accuracy", accuracy},
                                   {"thesis_early_detection", opt(r.thesis)}};
            if (!r.plan) out["rows"][r.name]["false_alarms"] = r.false_alarms;
        }
        std::printf("%s\n", out.dump().c_str());
        return 0;
    }
    std::printf("Early detection (%%) at each symbol phase (%s; symbol period %g s)\n",
                l.options.visibility ? "local views" : "global knowledge", period);
    std::printf("%-40s", "");
    for (const double p : phases) std::printf(" %7s", fmt::format("{:g} s", p).c_str());
    std::printf(" %7s %7s | %s\n", "mean", "thesis", "accuracy %, false alarms per phase");
    for (const Row& r : rows) {
        std::printf("%-40s", r.name.c_str());
        for (const auto& e : r.early) std::printf(" %7s", e ? fmt::format("{:.2f}", *e).c_str() : "-");
        const auto m = mean(r.early);
        std::printf(" %7s %7s |", m ? fmt::format("{:.2f}", *m).c_str() : "-",
                    r.thesis ? fmt::format("{:.2f}", *r.thesis).c_str() : "-");
        std::string acc;
        for (std::size_t k = 0; k < r.accuracy.size(); ++k) {
            acc += " " + (r.early[k] ? fmt::format("{:.0f}", r.accuracy[k]) : std::string("-"));
        }
        std::printf("%s", acc.c_str());
        if (!r.plan) {
            std::string fa;
            for (const std::size_t n : r.false_alarms) fa += (fa.empty() ? "" : " ") + std::to_string(n);
            std::printf(", %s", fa.c_str());
        }
        std::printf("\n");
    }
    std::printf(
        "early detection: t*/T, lower is better (eval complex and eval highlevel at one phase: --symbol-phase)\n");
    return 0;
}

struct SeedsCli {
    PlanEvalCli eval;  // --models: the configuration trained again; --networks, --json, --no-visibility
    std::string seeds = "1:5";
    std::string training;
    std::string test;
    std::string keep;
};

/// Tables 4.1, 4.2 and 5.1 with the models trained again at each of several seeds (the shipped
/// models' configuration, training set and options; only Baum-Welch's initialisations change): how
/// much each figure owes to the seed rather than to the method.
int run_seeds(const SeedsCli& c) {
    logging::setup("warn");
    const auto [first, count] = parse_seed_range(c.seeds, "--seeds");
    const Loaded configuration = load_inputs(c.eval);
    TrainOptions options = train_options_of(configuration.models);
    const std::filesystem::path training_dir =
        c.training.empty() ? scenarios_dir() / "generated" / "training" : std::filesystem::path(c.training);
    const std::filesystem::path test_dir =
        c.test.empty() ? scenarios_dir() / "generated" / "test" : std::filesystem::path(c.test);
    const auto training = load_labelled_scenarios(training_dir);
    const auto test = load_labelled_scenarios(test_dir);
    const auto complex = load_complex_scenarios();
    if (!c.keep.empty()) std::filesystem::create_directories(c.keep);

    struct Row {
        std::string table, name, measure;
        std::optional<double> thesis;
        bool lower_is_better = false;
        std::vector<double> values;  // per seed
    };
    std::vector<Row> rows;  // in the order the first seed fills them
    std::vector<std::uint64_t> seeds;
    for (std::uint64_t seed = first; seed < first + count; ++seed) {
        seeds.push_back(seed);
        std::size_t next = 0;
        const auto add = [&](Row row, double value) {
            if (rows.size() <= next) rows.push_back(std::move(row));
            rows[next++].values.push_back(value);
        };
        options.baum_welch.seed = seed;
        app::StatusLine status(stderr, std::chrono::seconds(2));
        const std::string label = fmt::format("seed {} ({} of {})", seed, seed - first + 1, count);
        Loaded l = configuration;
        l.models = train(training, options, [&](const std::string& what, double f) {
                       status.update(label + ": " + what, 0.5 * f);
                   }).models;
        l.models.min_actor_speed_mps = configuration.models.min_actor_speed_mps;
        l.models.max_range_m = configuration.models.max_range_m;
        if (!c.keep.empty()) {
            l.models.training_info =
                nlohmann::json{{"scenarios", training_dir.string()},
                               {"seed", seed},
                               {"restarts", options.baum_welch.restarts},
                               {"folds", options.folds},
                               {"background_runs", options.background_runs},
                               {"configuration_of", c.eval.models.empty() ? "default.json" : c.eval.models}}
                    .dump();
            save_model_set(l.models, std::filesystem::path(c.keep) / fmt::format("seed_{}.json", seed));
        }
        const auto traces = evaluate_scenarios(test, l.models, {}, [&](const Scenario&, std::size_t done) {
            status.update(label + ": Table 4.1",
                          0.5 + 0.25 * static_cast<double>(done) / static_cast<double>(test.size()));
        });
        for (const auto& [intention, runs] : traces) {
            const IntentionScore sc = score(runs);
            const auto t = thesis_lowlevel().find(intention);
            const auto thesis = [&](int k) {
                return t == thesis_lowlevel().end() ? std::nullopt : std::optional(t->second[k]);
            };
            const std::string name(to_string(intention));
            add({"4.1", name, "accuracy", thesis(0), false, {}}, sc.accuracy);
            add({"4.1", name, "early_detection", thesis(1), true, {}}, sc.early_detection);
            add({"4.1", name, "correct_duration", thesis(2), false, {}}, sc.correct_duration);
        }
        const PlanTables t =
            run_plan_tables(l, complex, [&](const Scenario& s, std::size_t i, const PipelineStep& step) {
                const double f = run_fraction(s, step);
                status.update(label + ": " + s.name, 0.75 + 0.25 * (static_cast<double>(i) + f) /
                                                                static_cast<double>(kComplexScenarios.size()));
            });
        double alarms = 0.0;
        for (std::size_t k = 0; k < t.complex.size(); ++k) {
            const ComplexResult& r = t.complex[k];
            alarms += static_cast<double>(t.false_alarms[k]);
            if (r.keys.empty()) continue;
            const std::string& name = complex.at(kComplexScenarios[k]).name;
            const auto th = thesis_complex().find(name);
            const auto thesis = th == thesis_complex().end() ? std::nullopt : std::optional(th->second);
            add({"4.2", name, "accuracy", thesis ? std::optional(100.0) : std::nullopt, false, {}}, r.accuracy);
            add({"4.2", name, "early_detection", thesis, true, {}}, r.early_detection);
        }
        add({"4.2",
             "all " + std::to_string(kComplexScenarios.size()) + " scenarios",
             "false_alarms",
             std::nullopt,
             true,
             {}},
            alarms);
        for (std::size_t k = 0; k < t.plans.size(); ++k) {
            const ThesisPlan& p = thesis_plans()[k];
            add({"5.1", p.key, "accuracy", 100.0, false, {}}, t.plans[k].judged.final_right ? 100.0 : 0.0);
            add({"5.1", p.key, "early_detection", p.early_detection, true, {}}, t.plans[k].judged.early_detection);
        }
        status.finish();
    }
    const auto meets = [](const Row& r, double v) {
        return !r.thesis || (r.lower_is_better ? round2(v) <= *r.thesis : round2(v) >= *r.thesis);
    };
    const auto meeting = [&](const Row& r) {
        return static_cast<std::size_t>(
            std::count_if(r.values.begin(), r.values.end(), [&](double v) { return meets(r, v); }));
    };
    const std::string configuration_name = c.eval.models.empty() ? "scenarios/models/default.json" : c.eval.models;
    if (c.eval.json) {
        nlohmann::json out = {{"configuration", configuration_name},
                              {"seeds", seeds},
                              {"visibility", configuration.options.visibility},
                              {"rows", nlohmann::json::array()}};
        for (const Row& r : rows) {
            nlohmann::json values = nlohmann::json::array();
            for (const double v : r.values) values.push_back(round2(v));
            nlohmann::json row = {{"table", r.table}, {"name", r.name}, {"measure", r.measure}, {"values", values}};
            row["thesis"] = r.thesis ? nlohmann::json(*r.thesis) : nlohmann::json();
            if (r.thesis) row["seeds_meeting_thesis"] = meeting(r);
            out["rows"].push_back(row);
        }
        std::printf("%s\n", out.dump().c_str());
        return 0;
    }
    std::printf("Tables 4.1, 4.2 and 5.1 with the models trained at seeds %llu to %llu (the configuration of %s; %s)\n",
                static_cast<unsigned long long>(first), static_cast<unsigned long long>(first + count - 1),
                configuration_name.c_str(), configuration.options.visibility ? "local views" : "global knowledge");
    std::printf("%-5s %-30s %-17s", "table", "intention, scenario or plan", "measure (%)");
    for (const std::uint64_t seed : seeds) std::printf(" %8s", fmt::format("seed {}", seed).c_str());
    std::printf(" %8s  %s\n", "thesis", "seeds meeting it");
    for (const Row& r : rows) {
        std::printf("%-5s %-30s %-17s", r.table.c_str(), r.name.c_str(), r.measure.c_str());
        for (const double v : r.values) {
            std::printf(" %7s%s",
                        (r.measure == "false_alarms" ? fmt::format("{:.0f}", v) : fmt::format("{:.2f}", v)).c_str(),
                        meets(r, v) ? " " : "*");
        }
        if (r.thesis) {
            std::printf(" %8.2f  %zu of %zu\n", *r.thesis, meeting(r), r.values.size());
        } else {
            std::printf(" %8s\n", "-");
        }
    }
    std::printf(
        "*: short of the thesis's figure; early detection and false alarms: lower is better, the others "
        "higher\n");
    return 0;
}

void common_options(CLI::App* cmd, PlanEvalCli& c) {
    cmd->add_option("--models", c.models, "model file (default: scenarios/models/default.json)");
    cmd->add_option("--networks", c.networks, "directory of activation networks (default: scenarios/networks)");
    cmd->add_flag("--json", c.json, "one JSON object instead of the table");
    cmd->add_option("--report", c.report, "also write one self-contained HTML report here (tables and plots)");
    cmd->add_flag("--no-visibility", c.no_visibility,
                  "recognize every pair (global knowledge) instead of the pairs in each target's view");
    cmd->add_option("--symbol-phase", c.symbol_phase_s,
                    "symbol steps at this many seconds past each multiple of the symbol period (less than it): how "
                    "much a figure owes to where the steps fall against the scenario's events")
        ->check(navint::cli::non_negative)
        ->capture_default_str();
}

}  // namespace

void add_plan_eval_commands(CLI::App& eval) {
    auto c = std::make_shared<PlanEvalCli>();
    auto* complex = eval.add_subcommand(
        "complex", "Table 4.2: accuracy and early detection of the key intentions of the complex scenarios");
    common_options(complex, *c);
    complex->add_option("scenarios", c->scenarios,
                        "scenario names or files (default: the five complex scenarios, harbour and transit)");
    complex->callback(
        [c] { command_result() = app::guarded_main("navint eval complex", [&] { return run_complex(*c); }); });

    auto h = std::make_shared<PlanEvalCli>();
    auto* high = eval.add_subcommand(
        "highlevel", "Table 5.1: blockade and hammer and anvil recognized by the activation networks; threat levels");
    common_options(high, *h);
    high->add_option("--plot", h->plot_dir,
                     "directory for the plots of activation and threat over time (thesis Figures 5.3 and 5.4)");
    high->callback(
        [h] { command_result() = app::guarded_main("navint eval highlevel", [&] { return run_highlevel(*h); }); });

    auto ph = std::make_shared<PhasesCli>();
    auto* phases = eval.add_subcommand(
        "phases",
        "Tables 4.2 and 5.1 at evenly spaced symbol phases: how much each early detection owes to where the "
        "recognizer's steps fall against the scenarios' events");
    phases->add_option("--phases", ph->phases, "phases over one symbol period (0, P/N, 2P/N, ...)")
        ->check(CLI::Range(1, 20))
        ->capture_default_str();
    phases->add_option("--models", ph->eval.models, "model file (default: scenarios/models/default.json)");
    phases->add_option("--networks", ph->eval.networks,
                       "directory of activation networks (default: scenarios/networks)");
    phases->add_flag("--json", ph->eval.json, "one JSON object instead of the table");
    phases->add_flag("--no-visibility", ph->eval.no_visibility,
                     "recognize every pair (global knowledge) instead of the pairs in each target's view");
    phases->callback(
        [ph] { command_result() = app::guarded_main("navint eval phases", [&] { return run_phases(*ph); }); });

    auto sd = std::make_shared<SeedsCli>();
    auto* seeds = eval.add_subcommand(
        "seeds",
        "Tables 4.1, 4.2 and 5.1 with the models trained again at several seeds (the same configuration, "
        "training set and options): how much each figure owes to Baum-Welch's initialisation");
    seeds->add_option("--seeds", sd->seeds, "FIRST:COUNT, the Baum-Welch seeds to train at")->capture_default_str();
    seeds->add_option("--models", sd->eval.models,
                      "the model file whose configuration is trained again (default: scenarios/models/default.json)");
    seeds->add_option("--training", sd->training,
                      "training scenarios (default: scenarios/generated/training, as navint train)");
    seeds->add_option("--test", sd->test, "Table 4.1's scenarios (default: scenarios/generated/test)");
    seeds->add_option("--networks", sd->eval.networks,
                      "directory of activation networks (default: scenarios/networks)");
    seeds->add_option("--keep", sd->keep, "also write each seed's models here (seed_N.json)");
    seeds->add_flag("--json", sd->eval.json, "one JSON object instead of the table");
    seeds->add_flag("--no-visibility", sd->eval.no_visibility,
                    "recognize every pair (global knowledge) instead of the pairs in each target's view");
    seeds->callback(
        [sd] { command_result() = app::guarded_main("navint eval seeds", [&] { return run_seeds(*sd); }); });

    auto i = std::make_shared<PlanEvalCli>();
    auto* intents = eval.add_subcommand(
        "intents",
        "one scenario through the pipeline in-process: every recognition step's intentions per pair, plans and "
        "threat levels as JSON lines (what a lock-step run publishes on navint/intent/low and navint/intent/high)");
    intents->add_option("scenario", i->scenarios, "scenario name or file")->required()->expected(1);
    intents->add_option("--models", i->models, "model file (default: scenarios/models/default.json)");
    intents->add_option("--networks", i->networks, "directory of activation networks (default: scenarios/networks)");
    intents->add_flag("--no-visibility", i->no_visibility,
                      "recognize every pair (global knowledge) instead of the pairs in each target's view");
    intents->callback(
        [i] { command_result() = app::guarded_main("navint eval intents", [&] { return run_intents(*i); }); });
}

}  // namespace navint::tools
