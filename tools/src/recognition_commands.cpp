// `navint train` and `navint eval lowlevel`: the low-level recognizer trained and judged in-process.

#include "commands.hpp"
#include "generators.hpp"
#include "lowlevel.hpp"
#include "report.hpp"
#include "svg_plot.hpp"

#include "navint/common/app.hpp"
#include "navint/common/error.hpp"
#include "navint/common/logging.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace navint::tools {

namespace {

struct TrainCli {
    std::string out;
    std::string scenarios;
    // The thesis's five variables with thresholds tuned on the training set (a 1° "faces" cone, which
    // is what tells a pure-pursuit approach, dead on, from a head-on pass offset by 100 m or more,
    // and a finer bearing trend), plus where the actor is seen from the target (ahead, starboard,
    // astern, port), the predicted closest point of approach (collision, near, clear), which is what
    // tells an intercept from an overtake, whether the actor is faster or slower than the target
    // by 2.5 m/s, which tells an overtake from a follower still settling onto its station, and
    // whether the actor speeds up, slows down or holds its speed (by 0.2 m/s over a symbol), which
    // tells a boat gathering way onto a collision course from a ship passing at a steady speed:
    // 3·3·2·2·2·4·3·3·3 = 7776 symbols. (The sensors' models, scenarios/models/sensors.json, widen
    // the two cones and the speed trend by two σ of the tracks' velocity error: scenarios/sensors/README.md.)
    std::vector<std::string> features{"distance_trend",     "bearing_trend:0.15", "actor_faces_target:1",
                                      "target_faces_actor", "headings_alike:30",  "target_aspect",
                                      "closest_approach",   "relative_speed:2.5", "actor_speed_trend:0.2"};
    double symbol_period_s = 2.0;
    std::string filter = "forgetting";
    int window = 45;
    double forgetting = 0.95;
    double switch_margin = 45.0;
    double manoeuvre_margin = 3.0;
    double manoeuvre_turn_deg = 20.0;
    double manoeuvre_speed_mps = 1.0;
    int manoeuvre_min_symbols = 3;
    int min_symbols = 1;
    std::vector<int> states{2, 3, 4, 5, 6};
    int folds = 4;
    int restarts = kTrainRestarts;
    std::uint64_t seed = 1;
    // A model's mean log-likelihood per symbol below which a pair has no intention: with the speed
    // trend the alphabet is three times the thesis's, every model's likelihood per symbol about ln 3 lower.
    double threshold = -8.0;
    std::uint64_t background = kBackgroundSeeds.count;
    // Each training run's symbols under each of these sensors (a shore station's), so that one
    // model set serves every profile.
    std::vector<std::string> sensors{"perfect"};
    double backoff = 0.0;
    double floor = kernels::BaumWelchOptions{}.floor;
};

struct EvalCli {
    std::string models;
    std::string scenarios;
    std::string seeds;
    bool json = false;
    bool failures = false;
    std::string csv;
    std::string plot;
    std::string sensor;
    Noise noise;
};

/// --sensor NAME|FILE into the evaluation's perception (exclusive with the noise flags, which
/// describe a sensor of their own).
void apply_sensor(const std::string& sensor, Noise& noise) {
    if (sensor.empty()) return;
    if (noise.position_m > 0 || noise.heading_deg > 0 || noise.speed_mps > 0)
        throw ConfigError("--sensor excludes --position-noise-m, --heading-noise-deg and --speed-noise-mps");
    noise.sensor = perception::resolve_sensor(sensor);
}

/// --models, else the sensor's own (its profile's "models"), else the shipped default.
std::filesystem::path models_for(const std::string& models, const Noise& noise) {
    if (!models.empty()) return models;
    if (noise.sensor && !noise.sensor->models.empty()) return noise.sensor->models;
    return scenarios_dir() / "models" / "default.json";
}

std::vector<FeatureSpec> parse_features(const std::vector<std::string>& names) {
    std::vector<FeatureSpec> out;
    for (const std::string& item : names) {
        // NAME, NAME:THRESHOLD or NAME:THRESHOLD:MARGIN_SIGMAS
        const auto colon = item.find(':');
        const std::string n = item.substr(0, colon);
        const auto f = feature_from_string(n);
        if (!f) throw ConfigError("--features: unknown feature '" + n + "' (expected " + feature_names() + ")");
        FeatureSpec spec{*f, default_threshold(*f), 0.0};
        const auto number = [&](const std::string& text, const char* what) {
            std::size_t used = 0;
            double v = 0.0;
            try {
                v = std::stod(text, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used == 0 || used != text.size() || !(v >= 0.0))
                throw ConfigError("--features: '" + item + "': the " + what + " is not a number ≥ 0");
            return v;
        };
        if (colon != std::string::npos) {
            const auto second = item.find(':', colon + 1);
            spec.threshold = number(item.substr(colon + 1, second - colon - 1), "threshold after ':'");
            if (second != std::string::npos)
                spec.margin_sigmas = number(item.substr(second + 1), "margin after the second ':'");
        }
        out.push_back(spec);
    }
    return out;
}

int run_train(const TrainCli& c) {
    logging::setup("warn");
    TrainOptions o;
    o.features = parse_features(c.features);
    o.symbol_period_s = c.symbol_period_s;
    o.filter.mode = c.filter == "window" ? FilterConfig::Mode::window : FilterConfig::Mode::forgetting;
    o.filter.window_symbols = c.window;
    o.filter.forgetting = c.forgetting;
    o.filter.switch_margin = c.switch_margin;
    o.filter.manoeuvre_margin = c.manoeuvre_margin;
    o.filter.manoeuvre_turn_deg = c.manoeuvre_turn_deg;
    o.filter.manoeuvre_speed_mps = c.manoeuvre_speed_mps;
    o.filter.manoeuvre_min_symbols = c.manoeuvre_min_symbols;
    o.state_candidates = c.states;
    o.folds = c.folds;
    o.baum_welch.restarts = c.restarts;
    o.baum_welch.seed = c.seed;
    o.threshold_per_symbol = c.threshold;
    o.min_symbols = c.min_symbols;
    o.background_runs = c.background;
    for (const std::string& name : c.sensors) o.sensors.push_back(perception::resolve_sensor(name));
    o.baum_welch.backoff = c.backoff;
    o.baum_welch.floor = c.floor;
    const std::filesystem::path dir =
        c.scenarios.empty() ? scenarios_dir() / "generated" / "training" : std::filesystem::path(c.scenarios);
    const auto scenarios = load_labelled_scenarios(dir);
    app::StatusLine status(stderr, std::chrono::seconds(2));
    const auto started = std::chrono::steady_clock::now();
    TrainReport report = train(scenarios, o, [&](const std::string& what, double f) { status.update(what, f); });
    status.finish();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    nlohmann::json info = {{"scenarios", dir.string()},
                           {"sequences", scenarios.size()},
                           {"seed", c.seed},
                           {"restarts", c.restarts},
                           {"folds", c.folds},
                           {"sensors", c.sensors},
                           {"backoff", c.backoff},
                           {"floor", c.floor},
                           {"seconds", std::round(seconds * 10) / 10}};
    nlohmann::json cv = nlohmann::json::object();
    std::printf("%-10s %7s   held-out log-likelihood per symbol by state count\n", "intention", "states");
    for (const auto& [intention, result] : report.cross_validation) {
        std::string curve;
        nlohmann::json per = nlohmann::json::object();
        for (const auto& [states, ll] : result.mean_log_likelihood_per_symbol) {
            char buf[48];
            std::snprintf(buf, sizeof buf, "  %d: %.4f", states, ll);
            curve += buf;
            per[std::to_string(states)] = std::round(ll * 1e4) / 1e4;
        }
        cv[std::string(to_string(intention))] = per;
        std::printf("%-10s %7d %s\n", std::string(to_string(intention)).c_str(), result.best_states, curve.c_str());
    }
    if (report.background_cross_validation) {
        std::string curve;
        nlohmann::json per = nlohmann::json::object();
        for (const auto& [states, ll] : report.background_cross_validation->mean_log_likelihood_per_symbol) {
            char buf[48];
            std::snprintf(buf, sizeof buf, "  %d: %.4f", states, ll);
            curve += buf;
            per[std::to_string(states)] = std::round(ll * 1e4) / 1e4;
        }
        cv["none"] = per;
        std::printf("%-10s %7d %s\n", "none", report.background_cross_validation->best_states, curve.c_str());
    }
    info["cross_validation"] = cv;
    info["background_runs"] = c.background;
    report.models.training_info = info.dump();
    const std::filesystem::path out =
        c.out.empty() ? scenarios_dir() / "models" / "default.json" : std::filesystem::path(c.out);
    if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
    save_model_set(report.models, out);
    std::printf("wrote %s (%d symbols, %.1f s)\n", out.string().c_str(), report.models.symbols(), seconds);
    return 0;
}

/// Share of runs recognized correctly at each 1% of scenario time (thesis Figures 4.1/4.2).
LinePlot correct_over_time_plot(const std::map<Intention, IntentionScore>& scores) {
    LinePlot plot;
    plot.title = "Share of runs with the right intention, by share of scenario time";
    plot.x_label = "scenario time";
    plot.y_label = "runs right";
    plot.tick_suffix = "%";
    plot.x_lo = 0.0, plot.x_hi = 100.0, plot.y_lo = 0.0, plot.y_hi = 100.0;
    for (const auto& [intention, sc] : scores) {
        PlotSeries series{std::string(to_string(intention)), {}};
        for (int p = 0; p <= 100; ++p)
            series.points.emplace_back(p, sc.correct_at_percent[static_cast<std::size_t>(p)]);
        plot.series.push_back(std::move(series));
    }
    return plot;
}

/// Table 4.1's figures per intention as JSON, to 0.01.
nlohmann::json scores_json(const std::map<Intention, IntentionScore>& scores) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [intention, sc] : scores) {
        out[std::string(to_string(intention))] = {{"accuracy", std::round(sc.accuracy * 100) / 100},
                                                  {"early_detection", std::round(sc.early_detection * 100) / 100},
                                                  {"correct_duration", std::round(sc.correct_duration * 100) / 100},
                                                  {"runs", sc.runs}};
    }
    return out;
}

int run_eval(const EvalCli& c) {
    logging::setup("warn");
    Noise noise = c.noise;
    apply_sensor(c.sensor, noise);
    const std::filesystem::path models_path = models_for(c.models, noise);
    const ModelSet models = load_model_set(models_path);
    std::vector<Scenario> scenarios;
    std::string source;
    if (!c.seeds.empty()) {
        const auto [first, count] = parse_seed_range(c.seeds, "--seeds");
        for (Intention i : generated_intentions()) {
            for (std::uint64_t s = first; s < first + count; ++s) scenarios.push_back(generate_scenario(i, s));
        }
        source = "generated seeds " + c.seeds;
    } else {
        const std::filesystem::path dir =
            c.scenarios.empty() ? scenarios_dir() / "generated" / "test" : std::filesystem::path(c.scenarios);
        scenarios = load_labelled_scenarios(dir);
        source = dir.string();
    }
    app::StatusLine status(stderr, std::chrono::seconds(2));
    const auto traces = evaluate_scenarios(scenarios, models, noise, [&](const Scenario& s, std::size_t done) {
        status.update(s.name, static_cast<double>(done) / static_cast<double>(scenarios.size()));
    });
    status.finish();
    std::map<Intention, IntentionScore> scores;
    for (const auto& [intention, runs] : traces) scores[intention] = score(runs);

    if (c.json) {
        nlohmann::json out = {
            {"models", models_path.string()}, {"scenarios", source}, {"sensor", noise.profile().name}};
        out["intentions"] = scores_json(scores);
        std::printf("%s\n", out.dump().c_str());
    } else {
        std::printf("Table 4.1 — low-level recognition on %zu scenarios (%s), sensor %s\n", scenarios.size(),
                    source.c_str(), noise.profile().name.c_str());
        std::printf("%-10s %5s | %9s %9s | %11s %11s | %11s %11s\n", "intention", "runs", "accuracy", "(thesis)",
                    "early det.", "(thesis)", "correct dur", "(thesis)");
        for (const auto& [intention, sc] : scores) {
            const auto& t = thesis_lowlevel().at(intention);
            std::printf("%-10s %5d | %8.1f%% %8.1f%% | %10.1f%% %10.1f%% | %10.1f%% %10.1f%%\n",
                        std::string(to_string(intention)).c_str(), sc.runs, sc.accuracy, t[0], sc.early_detection, t[1],
                        sc.correct_duration, t[2]);
        }
        std::printf("early detection: lower is better; accuracy and correct duration: higher is better\n\n");
        // Where the wrong final answers went.
        std::printf("final recognition (rows: truth) %10s", "none");
        for (const auto& [intention, sc] : scores) std::printf(" %10s", std::string(to_string(intention)).c_str());
        std::printf("\n");
        for (const auto& [truth, runs] : traces) {
            std::map<std::optional<Intention>, int> finals;
            for (const RunTrace& r : runs) ++finals[r.recognized.empty() ? std::nullopt : r.recognized.back()];
            std::printf("%-31s %10d", std::string(to_string(truth)).c_str(), finals[std::nullopt]);
            for (const auto& [intention, sc] : scores) std::printf(" %10d", finals[intention]);
            std::printf("\n");
        }
    }
    if (c.failures) {
        std::printf("\nruns whose final recognition is wrong:\n");
        for (const auto& [truth, runs] : traces) {
            for (const RunTrace& r : runs) {
                const auto final_answer = r.recognized.empty() ? std::nullopt : r.recognized.back();
                if (final_answer == truth) continue;
                std::printf("  %-22s truth %-10s final %s\n", r.scenario.c_str(), std::string(to_string(truth)).c_str(),
                            final_answer ? std::string(to_string(*final_answer)).c_str() : "none");
            }
        }
    }
    if (!c.csv.empty()) {
        std::ofstream csv(c.csv);
        if (!csv) throw FileError(c.csv, "", "cannot open for writing");
        csv << "percent_of_time";
        for (const auto& [intention, sc] : scores) csv << ',' << to_string(intention);
        csv << '\n';
        for (int p = 0; p <= 100; ++p) {
            csv << p;
            for (const auto& [intention, sc] : scores) csv << ',' << sc.correct_at_percent[static_cast<std::size_t>(p)];
            csv << '\n';
        }
    }
    if (!c.plot.empty()) write_svg(correct_over_time_plot(scores), c.plot);
    return 0;
}

struct TraceCli {
    std::string scenario;
    std::string models;
    std::string pair;  // ACTOR:TARGET, one of the scenario's truth labels
    double symbol_phase_s = 0.0;
    std::string sensor;
};

/// One line per symbol step of a scenario's labelled pair: distance, each evidence variable, the
/// mean log-likelihood per symbol under each model and what was selected. The tool for "why did it
/// say pass?".
int run_trace(const TraceCli& c) {
    logging::setup("warn");
    Noise perceived;
    apply_sensor(c.sensor, perceived);
    const std::filesystem::path models_path = models_for(c.models, perceived);
    const ModelSet models = load_model_set(models_path);
    Scenario scenario = load_scenario(c.scenario);
    bool unlabelled = false;
    if (!c.pair.empty()) {
        // The label of that pair goes first: it is the one traced.
        unsigned actor = 0, target = 0;
        int used = 0;
        if (std::sscanf(c.pair.c_str(), "%u:%u%n", &actor, &target, &used) != 2 ||
            used != static_cast<int>(c.pair.size()))
            throw ConfigError("--pair: expected ACTOR:TARGET, e.g. 12:1, got '" + c.pair + "'");
        if (actor == target) throw ConfigError("--pair: a ship has no intention toward itself ('" + c.pair + "')");
        for (const unsigned id : {actor, target}) {
            const bool known = std::any_of(scenario.agents.begin(), scenario.agents.end(),
                                           [&](const AgentSpec& a) { return a.id == id; });
            if (!known) {
                std::string ids;
                for (const AgentSpec& a : scenario.agents) ids += (ids.empty() ? "" : ", ") + std::to_string(a.id);
                throw ConfigError("--pair: " + c.scenario + " has no ship " + std::to_string(id) +
                                  " (its ships: " + ids + ")");
            }
        }
        const auto it = std::find_if(scenario.truth.begin(), scenario.truth.end(), [&](const TruthLabel& l) {
            return l.actor == actor && l.target == target && is_low_level(l.intention);
        });
        if (it == scenario.truth.end()) {
            // No label: trace the pair over the whole scenario (its "truth" printed as none).
            TruthLabel none;
            none.actor = actor;
            none.target = target;
            none.intention = Intention::approach;
            none.start_s = 0.0;
            none.end_s = scenario.duration_s;
            scenario.truth.insert(scenario.truth.begin(), none);
            unlabelled = true;
        } else {
            std::rotate(scenario.truth.begin(), it, std::next(it));
        }
    }
    std::vector<SymbolStep> steps;
    check_symbol_phase(c.symbol_phase_s, models);
    const RunTrace run = evaluate_scenario(scenario, models, perceived, &steps, c.symbol_phase_s);
    std::printf("%s: truth %s over %.0f s; models %s\n", scenario.name.c_str(),
                unlabelled ? "none (no label for this pair)" : std::string(to_string(run.truth)).c_str(),
                run.duration_s, models_path.string().c_str());
    std::printf("%7s %8s %7s %6s ", "t_s", "range_m", "cpa_m", "dv_mps");
    for (const FeatureSpec& f : models.features) std::printf(" %4s", std::string(abbreviation(f.kind)).c_str());
    std::printf(" |");
    for (const HmmModel& m : models.models)
        std::printf(" %9.9s", m.background ? "none" : to_string(m.intention).data());
    std::printf(" | selected\n");
    for (const SymbolStep& s : steps) {
        std::printf("%7.1f %8.0f ", s.time_s, s.distance_m);
        s.closest_approach_m ? std::printf("%7.0f ", *s.closest_approach_m) : std::printf("%7s ", "-");
        // (a difference that prints as 0.0 without its sign: no "-0.0")
        std::printf("%6.1f ", std::abs(s.speed_difference_mps) < 0.05 ? 0.0 : s.speed_difference_mps);
        std::vector<int> values(models.features.size(), -1);
        if (s.symbol >= 0) {
            int rest = s.symbol;
            for (std::size_t i = models.features.size(); i-- > 0;) {
                const int k = alphabet_size(models.features[i].kind);
                values[i] = rest % k;
                rest /= k;
            }
        }
        for (int v : values) v < 0 ? std::printf("    -") : std::printf(" %4d", v);
        std::printf(" |");
        for (double ll : s.log_likelihoods) std::printf(" %9.1f", ll);
        const std::string chosen =
            s.result.model >= 0
                ? std::string(to_string(models.models[static_cast<std::size_t>(s.result.model)].intention))
                : "none";
        std::printf(" | %s %.2f%s\n", chosen.c_str(), s.result.confidence, s.manoeuvre ? "  (manoeuvre margin)" : "");
    }
    std::string legend;
    for (const FeatureSpec& f : models.features)
        legend +=
            (legend.empty() ? "" : ", ") + std::string(abbreviation(f.kind)) + " " + std::string(to_string(f.kind));
    std::printf("evidence: %s\n", legend.c_str());
    std::printf(
        "cpa_m: the distance at the closest point of approach if both hold course and speed (-: opening); dv_mps: "
        "the actor's speed less the target's\n");
    if (models.filter.mode == FilterConfig::Mode::forgetting && models.filter.manoeuvre_margin > 0.0) {
        std::printf(
            "(manoeuvre margin): the actor turned more than %g deg or changed speed by more than %g m/s, so no "
            "score stayed more than %g nats below the best\n",
            models.filter.manoeuvre_turn_deg, models.filter.manoeuvre_speed_mps, models.filter.manoeuvre_margin);
    }
    return 0;
}

struct RobustnessCli {
    std::string scenarios;
    std::vector<std::string> sensors{"perfect", "ais", "radar"};
    std::uint64_t seed = 1;
    bool json = false;
};

/// Table 4.1 under each sensor (a shore station's picture through the tracker, each sensor with
/// its own models), beside the thesis: what robustness to real sensors costs, in one table.
int run_robustness(const RobustnessCli& c) {
    logging::setup("warn");
    const std::filesystem::path dir =
        c.scenarios.empty() ? scenarios_dir() / "generated" / "test" : std::filesystem::path(c.scenarios);
    const auto scenarios = load_labelled_scenarios(dir);
    struct Row {
        std::string sensor;
        std::filesystem::path models;
        std::map<Intention, IntentionScore> scores;
    };
    std::vector<Row> rows;
    app::StatusLine status(stderr, std::chrono::seconds(2));
    for (std::size_t k = 0; k < c.sensors.size(); ++k) {
        Noise noise;
        noise.seed = c.seed;
        apply_sensor(c.sensors[k], noise);
        Row row{noise.profile().name, models_for("", noise), {}};
        const ModelSet models = load_model_set(row.models);
        const auto traces = evaluate_scenarios(scenarios, models, noise, [&](const Scenario& s, std::size_t done) {
            status.update(row.sensor + ": " + s.name,
                          (static_cast<double>(k) + static_cast<double>(done) / static_cast<double>(scenarios.size())) /
                              static_cast<double>(c.sensors.size()));
        });
        for (const auto& [intention, runs] : traces) row.scores[intention] = score(runs);
        rows.push_back(std::move(row));
    }
    status.finish();
    if (c.json) {
        nlohmann::json out = {{"scenarios", dir.string()}, {"sensor_seed", c.seed}};
        for (const Row& r : rows) {
            nlohmann::json& j = out["sensors"][r.sensor];
            j["models"] = r.models.string();
            j["intentions"] = scores_json(r.scores);
        }
        std::printf("%s\n", out.dump().c_str());
        return 0;
    }
    std::printf("Table 4.1 under each sensor, %zu scenarios (%s): accuracy / early detection / correct duration, %%\n",
                scenarios.size(), dir.string().c_str());
    std::printf("%-10s", "intention");
    for (const Row& r : rows) std::printf(" | %-20s", r.sensor.c_str());
    std::printf(" | %-20s\n", "(thesis, perfect)");
    for (const auto& [intention, thesis] : thesis_lowlevel()) {
        std::printf("%-10s", std::string(to_string(intention)).c_str());
        for (const Row& r : rows) {
            const auto it = r.scores.find(intention);
            if (it == r.scores.end()) {
                std::printf(" | %-20s", "-");
                continue;
            }
            const std::string cell = fmt::format("{:.0f} / {:.1f} / {:.1f}", it->second.accuracy,
                                                 it->second.early_detection, it->second.correct_duration);
            std::printf(" | %-20s", cell.c_str());
        }
        const std::string t = fmt::format("{:.0f} / {:.1f} / {:.1f}", thesis[0], thesis[1], thesis[2]);
        std::printf(" | %-20s\n", t.c_str());
    }
    std::printf("models:");
    for (const Row& r : rows) std::printf(" %s %s;", r.sensor.c_str(), r.models.filename().string().c_str());
    std::printf(" early detection: lower is better\n");
    return 0;
}

}  // namespace

void add_recognition_commands(CLI::App& app) {
    auto t = std::make_shared<TrainCli>();
    auto* train_cmd =
        app.add_subcommand("train", "train the low-level HMMs (Baum-Welch, cross-validated state counts)");
    train_cmd->add_option("--out", t->out, "model file to write (default: scenarios/models/default.json)");
    train_cmd->add_option("--scenarios", t->scenarios, "training scenarios (default: scenarios/generated/training)");
    train_cmd
        ->add_option(
            "--features", t->features,
            "evidence variables, NAME, NAME:THRESHOLD or NAME:THRESHOLD:MARGIN_SIGMAS (" + feature_names() + ")")
        ->delimiter(',')
        ->capture_default_str();
    train_cmd->add_option("--symbol-period", t->symbol_period_s, "seconds of simulated time per symbol")
        ->check(navint::cli::positive)
        ->capture_default_str();
    train_cmd->add_option("--filter", t->filter, "window or forgetting")
        ->check(CLI::IsMember({"window", "forgetting"}))
        ->capture_default_str();
    train_cmd->add_option("--window", t->window, "window length in symbols")
        ->check(navint::cli::positive)
        ->capture_default_str();
    train_cmd->add_option("--forgetting", t->forgetting, "forgetting factor per symbol")
        ->check(CLI::Range(0.01, 1.0))
        ->capture_default_str();
    train_cmd
        ->add_option("--switch-margin", t->switch_margin,
                     "forgetting filter: no model's score below the best's minus this many nats (0: no limit)")
        ->check(navint::cli::non_negative)
        ->capture_default_str();
    train_cmd
        ->add_option("--manoeuvre-margin", t->manoeuvre_margin,
                     "forgetting filter: the switching margin instead at a step where the actor manoeuvred (0: none)")
        ->check(navint::cli::non_negative)
        ->capture_default_str();
    train_cmd
        ->add_option("--manoeuvre-turn", t->manoeuvre_turn_deg,
                     "a manoeuvre: a turn of more than this many degrees within a symbol period")
        ->check(CLI::Range(0.1, 179.9))
        ->capture_default_str();
    train_cmd
        ->add_option("--manoeuvre-speed", t->manoeuvre_speed_mps,
                     "a manoeuvre: or a speed change of more than this many m/s within a symbol period")
        ->check(navint::cli::positive)
        ->capture_default_str();
    train_cmd
        ->add_option("--manoeuvre-min-symbols", t->manoeuvre_min_symbols,
                     "the manoeuvre margin binds on pairs with at least this many symbols before the step")
        ->check(CLI::Range(0, 100000))
        ->capture_default_str();
    train_cmd->add_option("--states", t->states, "hidden-state counts to cross-validate")
        ->delimiter(',')
        ->capture_default_str();
    train_cmd->add_option("--folds", t->folds, "cross-validation folds")
        ->check(CLI::Range(2, 20))
        ->capture_default_str();
    train_cmd->add_option("--restarts", t->restarts, "random restarts of Baum-Welch")
        ->check(CLI::Range(1, 100))
        ->capture_default_str();
    train_cmd->add_option("--seed", t->seed, "seed of the initialisations")->capture_default_str();
    train_cmd->add_option("--min-symbols", t->min_symbols, "symbols a pair must have seen before it is judged")
        ->check(navint::cli::positive)
        ->capture_default_str();
    train_cmd->add_option("--threshold", t->threshold, "mean log-likelihood per symbol below which: no intention")
        ->capture_default_str();
    train_cmd
        ->add_option("--background", t->background,
                     "background pairs (two ships with no intention toward each other) for the 'none' model; 0: none")
        ->capture_default_str();
    train_cmd
        ->add_option("--sensors", t->sensors,
                     "draw each training run's symbols under each of these sensors: NAME (perfect, ais, radar) or FILE")
        ->delimiter(',')
        ->capture_default_str();
    train_cmd
        ->add_option("--backoff", t->backoff,
                     "emissions backed off toward the product of their per-variable marginals by this share (0: none)")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    train_cmd->add_option("--floor", t->floor, "smallest emission and transition probability")
        ->check(CLI::Range(0.0, 0.01))
        ->capture_default_str();
    train_cmd->callback([t] { command_result() = app::guarded_main("navint train", [&] { return run_train(*t); }); });

    auto e = std::make_shared<EvalCli>();
    auto* eval = app.add_subcommand("eval", "evaluate the recognizers in-process");
    eval->require_subcommand(1);
    add_plan_eval_commands(*eval);
    add_ais_eval_command(*eval);
    auto* low =
        eval->add_subcommand("lowlevel", "Table 4.1: accuracy, early detection and correct duration per intention");
    low->add_option("--models", e->models, "model file (default: scenarios/models/default.json)");
    low->add_option("--scenarios", e->scenarios,
                    "directory of scenarios with ground truth (default: scenarios/generated/test)");
    low->add_option("--seeds", e->seeds, "generate the test scenarios from seeds FIRST:COUNT instead");
    low->add_flag("--json", e->json, "one JSON object");
    low->add_flag("--failures", e->failures, "list the runs whose final recognition is wrong");
    low->add_option("--csv", e->csv, "write the per-percent curve (Figures 4.1/4.2) as CSV");
    low->add_option("--plot", e->plot, "write the per-percent curve as an SVG plot");
    low->add_option("--position-noise-m", e->noise.position_m, "sensor noise: position σ")
        ->check(navint::cli::non_negative);
    low->add_option("--heading-noise-deg", e->noise.heading_deg, "sensor noise: heading σ")
        ->check(navint::cli::non_negative);
    low->add_option("--speed-noise-mps", e->noise.speed_mps, "sensor noise: speed σ")->check(navint::cli::non_negative);
    low->add_option("--drop-frames", e->noise.drop_frames, "fraction of frames never seen")
        ->check(CLI::Range(0.0, 0.99));
    low->add_option(
        "--sensor", e->sensor,
        "what the recognizer perceives: a shore station's sensor and tracker, NAME (perfect, ais, radar) or a "
        "profile FILE (scenarios/sensors/README.md)");
    low->add_option("--sensor-seed", e->noise.seed, "seed of the sensor's errors and losses")->capture_default_str();
    auto tr = std::make_shared<TraceCli>();
    auto* trace = eval->add_subcommand(
        "trace",
        "one scenario's labelled pair symbol by symbol: evidence, log-likelihood per model, selection, "
        "where the manoeuvre margin held it");
    trace->add_option("scenario", tr->scenario, "scenario file with a low-level truth label")->required();
    trace->add_option("--models", tr->models, "model file (default: scenarios/models/default.json)");
    trace->add_option("--pair", tr->pair,
                      "ACTOR:TARGET to trace: its truth label, or any pair over the whole scenario (default: the first "
                      "label)");
    trace
        ->add_option("--symbol-phase", tr->symbol_phase_s,
                     "symbol steps at this many seconds past each multiple of the symbol period (less than it)")
        ->check(navint::cli::non_negative)
        ->capture_default_str();
    trace->add_option("--sensor", tr->sensor,
                      "what the recognizer perceives: NAME (perfect, ais, radar) or a profile FILE");
    trace->callback(
        [tr] { command_result() = app::guarded_main("navint eval trace", [&] { return run_trace(*tr); }); });
    auto rb = std::make_shared<RobustnessCli>();
    auto* robustness = eval->add_subcommand(
        "robustness", "Table 4.1 under each sensor (a shore station's picture through the tracker) beside the thesis");
    robustness->add_option("--scenarios", rb->scenarios,
                           "directory of scenarios with ground truth (default: scenarios/generated/test)");
    robustness->add_option("--sensors", rb->sensors, "sensors, NAME (perfect, ais, radar) or FILE")
        ->delimiter(',')
        ->capture_default_str();
    robustness->add_option("--sensor-seed", rb->seed, "seed of the sensors' errors and losses")->capture_default_str();
    robustness->add_flag("--json", rb->json, "one JSON object");
    robustness->callback(
        [rb] { command_result() = app::guarded_main("navint eval robustness", [&] { return run_robustness(*rb); }); });
    low->callback([e] { command_result() = app::guarded_main("navint eval lowlevel", [&] { return run_eval(*e); }); });
}

}  // namespace navint::tools
