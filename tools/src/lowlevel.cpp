#include "lowlevel.hpp"

#include "generators.hpp"

#include "navint/common/error.hpp"
#include "navint/common/random.hpp"
#include "navint/kernels/frame_recognizer.hpp"
#include "navint/kernels/symbolizer.hpp"
#include "navint/simulator/runner.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace navint::tools {

namespace {

using Random = SplitMix64;

const TruthLabel& low_level_label(const Scenario& s) {
    for (const TruthLabel& l : s.truth) {
        if (is_low_level(l.intention)) return l;
    }
    throw Error("scenario '" + s.name + "' has no low-level truth label");
}

/// A model set with the right features and period and one uniform model: enough to sample symbols.
ModelSet sampling_set(const ModelSet& like) {
    ModelSet s;
    s.features = like.features;
    s.symbol_period_s = like.symbol_period_s;
    s.filter.window_symbols = 1;
    s.max_range_m = 0.0;  // training sees the whole labelled interval
    s.min_actor_speed_mps = 0.0;
    HmmModel uniform;
    uniform.states = 1;
    uniform.pi = {1.0};
    uniform.a = {1.0};
    uniform.b.assign(static_cast<std::size_t>(s.symbols()), 1.0 / s.symbols());
    s.models = {uniform};
    return s;
}

void agent_samples(const sim::World& world, std::vector<kernels::AgentSample>& out) {
    const auto states = world.states();
    out.resize(states.size());
    for (std::size_t i = 0; i < states.size(); ++i) {
        out[i] = {world.scenario().agents[i].id, {states[i].position, states[i].heading_rad, states[i].speed_mps}};
    }
}

void record_step(const kernels::FrameRecognizer& recognizer, std::span<const kernels::AgentSample> agents,
                 const TruthLabel& label, double t, std::vector<SymbolStep>& steps) {
    SymbolStep step;
    step.time_s = t;
    const auto find = [&](std::uint32_t id) {
        return std::find_if(agents.begin(), agents.end(), [id](const auto& a) { return a.id == id; });
    };
    const auto actor = find(label.actor);
    const auto target = find(label.target);
    if (actor != agents.end() && target != agents.end()) {
        step.distance_m = distance(actor->kinematics.position, target->kinematics.position);
        step.closest_approach_m = kernels::closest_approach_m(actor->kinematics, target->kinematics);
        step.speed_difference_mps = actor->kinematics.speed_mps - target->kinematics.speed_mps;
    }
    step.symbol = recognizer.last_symbol(label.actor, label.target);
    step.result = recognizer.result(label.actor, label.target).value_or(kernels::PairResult{});
    step.log_likelihoods = recognizer.log_likelihoods(label.actor, label.target);
    step.manoeuvre = recognizer.manoeuvre_margin_bound(label.actor, label.target);
    steps.push_back(std::move(step));
}

}  // namespace

kernels::Sequence pair_symbols(const Scenario& scenario, std::uint32_t actor, std::uint32_t target, double start_s,
                               double end_s, const ModelSet& like) {
    kernels::FrameRecognizer sampler(sampling_set(like), kernels::CoreKind::cpu);
    sim::Runner runner(scenario);
    std::vector<kernels::AgentSample> agents;
    kernels::Sequence symbols;
    const auto frames = static_cast<std::uint64_t>(std::llround(scenario.duration_s * scenario.physics_hz));
    for (std::uint64_t f = 0; f <= frames; ++f) {
        if (f > 0) runner.step();
        agent_samples(runner.world(), agents);
        const double t = runner.world().sim_time_s();
        if (t < start_s || t > end_s) continue;
        if (sampler.observe(t, agents)) {
            const int symbol = sampler.last_symbol(actor, target);
            if (symbol >= 0) symbols.push_back(symbol);
        }
    }
    return symbols;
}

kernels::Sequence labelled_symbols(const Scenario& scenario, const ModelSet& like) {
    const TruthLabel& label = low_level_label(scenario);
    return pair_symbols(scenario, label.actor, label.target, label.start_s, label.end_s.value_or(scenario.duration_s),
                        like);
}

std::pair<std::uint64_t, std::uint64_t> parse_seed_range(const std::string& text, const std::string& option) {
    const auto colon = text.find(':');
    try {
        if (colon == std::string::npos) throw std::invalid_argument("no colon");
        std::size_t used = 0;
        const std::string first = text.substr(0, colon), count = text.substr(colon + 1);
        const auto f = std::stoull(first, &used);
        if (used != first.size()) throw std::invalid_argument("trailing characters");
        const auto n = std::stoull(count, &used);
        if (used != count.size() || n == 0 || first.front() == '-' || count.front() == '-')
            throw std::invalid_argument("bad count");
        return {f, n};
    } catch (const std::exception&) {
        throw ConfigError(option + ": expected FIRST:COUNT (COUNT at least 1), e.g. 1:5, got '" + text + "'");
    }
}

std::vector<Scenario> load_labelled_scenarios(const std::filesystem::path& dir) {
    if (!std::filesystem::is_directory(dir)) throw FileError(dir.string(), "", "not a directory of scenario files");
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        if (e.path().extension() == ".json") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    std::vector<Scenario> out;
    for (const auto& f : files) {
        Scenario s = load_scenario(f);
        const auto n = std::count_if(s.truth.begin(), s.truth.end(),
                                     [](const TruthLabel& l) { return is_low_level(l.intention); });
        if (n != 1)
            throw FileError(f.string(), "/truth", "needs exactly one low-level label, has " + std::to_string(n));
        out.push_back(std::move(s));
    }
    if (out.empty()) throw FileError(dir.string(), "", "no scenario files (*.json) here");
    return out;
}

TrainReport train(const std::vector<Scenario>& scenarios, const TrainOptions& o,
                  const std::function<void(const std::string&, double)>& progress) {
    TrainReport report;
    ModelSet& m = report.models;
    m.features = o.features;
    m.symbol_period_s = o.symbol_period_s;
    m.filter = o.filter;
    m.threshold_per_symbol = o.threshold_per_symbol;
    m.min_symbols = o.min_symbols;
    std::map<Intention, std::vector<kernels::Sequence>> by_intention;
    for (std::size_t i = 0; i < scenarios.size(); ++i) {
        by_intention[low_level_label(scenarios[i]).intention].push_back(labelled_symbols(scenarios[i], m));
        if (progress)
            progress("symbols of " + scenarios[i].name,
                     0.3 * static_cast<double>(i + 1) / static_cast<double>(scenarios.size()));
    }
    std::vector<kernels::Sequence> background;
    for (std::uint64_t k = 0; k < o.background_runs; ++k) {
        const Scenario b = generate_background(kBackgroundSeeds.first + k);
        background.push_back(pair_symbols(b, 2, 1, 0.0, b.duration_s, m));
    }
    std::size_t done = 0;
    const std::size_t total = by_intention.size() + (background.empty() ? 0 : 1);
    if (!background.empty()) {
        const auto cv = kernels::cross_validate_states(background, Intention::transit, m.symbols(), o.state_candidates,
                                                       o.folds, o.baum_welch);
        auto result = kernels::baum_welch(background, Intention::transit, cv.best_states, m.symbols(), o.baum_welch);
        result.model.background = true;
        report.background_cross_validation = cv;
        m.models.push_back(std::move(result.model));
        ++done;
    }
    for (const auto& [intention, sequences] : by_intention) {
        const auto cv = kernels::cross_validate_states(sequences, intention, m.symbols(), o.state_candidates, o.folds,
                                                       o.baum_welch);
        auto result = kernels::baum_welch(sequences, intention, cv.best_states, m.symbols(), o.baum_welch);
        result.model.intention = intention;
        m.models.push_back(std::move(result.model));
        report.cross_validation.emplace_back(intention, cv);
        ++done;
        if (progress)
            progress("trained " + std::string(to_string(intention)),
                     0.3 + 0.7 * static_cast<double>(done) / static_cast<double>(total));
    }
    return report;
}

TrainOptions train_options_of(const ModelSet& models) {
    TrainOptions o;
    o.features = models.features;
    o.symbol_period_s = models.symbol_period_s;
    o.filter = models.filter;
    o.threshold_per_symbol = models.threshold_per_symbol;
    o.min_symbols = models.min_symbols;
    o.baum_welch.restarts = kTrainRestarts;  // navint train's defaults
    o.folds = 4;
    o.background_runs = models.models.empty() || std::any_of(models.models.begin(), models.models.end(),
                                                             [](const HmmModel& h) { return h.background; })
                            ? kBackgroundSeeds.count
                            : 0;
    if (models.training_info.empty()) return o;
    const auto info = nlohmann::json::parse(models.training_info, nullptr, false);
    if (!info.is_object()) return o;
    const auto integer = [&](const char* key, auto fallback) {
        const auto it = info.find(key);
        return it != info.end() && it->is_number_unsigned() ? static_cast<decltype(fallback)>(it->get<std::uint64_t>())
                                                            : fallback;
    };
    o.baum_welch.restarts = integer("restarts", o.baum_welch.restarts);
    o.baum_welch.seed = integer("seed", o.baum_welch.seed);
    o.folds = integer("folds", o.folds);
    o.background_runs = integer("background_runs", o.background_runs);
    // The state counts cross-validated: the keys of any intention's curve.
    if (const auto cv = info.find("cross_validation"); cv != info.end() && cv->is_object() && !cv->empty()) {
        std::vector<int> states;
        for (const auto& [key, value] : cv->begin().value().items()) {
            try {
                states.push_back(std::stoi(key));
            } catch (const std::exception&) {
                return o;  // not a curve over state counts: keep the defaults
            }
        }
        std::sort(states.begin(), states.end());
        if (!states.empty()) o.state_candidates = states;
    }
    return o;
}

std::map<Intention, std::vector<RunTrace>> evaluate_scenarios(
    const std::vector<Scenario>& scenarios, const ModelSet& models, const Noise& noise,
    const std::function<void(const Scenario&, std::size_t)>& progress) {
    std::map<Intention, std::vector<RunTrace>> traces;
    for (std::size_t i = 0; i < scenarios.size(); ++i) {
        RunTrace t = evaluate_scenario(scenarios[i], models, noise);
        traces[t.truth].push_back(std::move(t));
        if (progress) progress(scenarios[i], i + 1);
    }
    return traces;
}

void check_symbol_phase(double symbol_phase_s, const ModelSet& models) {
    if (symbol_phase_s < models.symbol_period_s) return;
    throw ConfigError(fmt::format("--symbol-phase {}: must be less than the models' symbol period ({} s)",
                                  symbol_phase_s, models.symbol_period_s));
}

RunTrace evaluate_scenario(const Scenario& scenario, const ModelSet& models, const Noise& noise,
                           std::vector<SymbolStep>* steps, double symbol_phase_s) {
    const TruthLabel& label = low_level_label(scenario);
    RunTrace trace;
    trace.scenario = scenario.name;
    trace.truth = label.intention;
    trace.duration_s = scenario.duration_s;
    kernels::FrameRecognizer recognizer(models, kernels::CoreKind::cpu);
    recognizer.set_symbol_phase(symbol_phase_s);
    sim::Runner runner(scenario);
    Random rng(noise.seed * 1000003 + scenario.seed);
    std::vector<kernels::AgentSample> agents;
    std::optional<Intention> current;
    const auto frames = static_cast<std::uint64_t>(std::llround(scenario.duration_s * scenario.physics_hz));
    for (std::uint64_t f = 0; f <= frames; ++f) {
        if (f > 0) runner.step();
        const double t = runner.world().sim_time_s();
        const bool dropped = noise.drop_frames > 0.0 && rng.uniform() < noise.drop_frames;
        if (!dropped) {
            agent_samples(runner.world(), agents);
            if (noise.any()) {
                for (auto& a : agents) {
                    a.kinematics.position.x_m += noise.position_m * rng.normal();
                    a.kinematics.position.y_m += noise.position_m * rng.normal();
                    a.kinematics.heading_rad =
                        wrap_two_pi(a.kinematics.heading_rad + deg_to_rad(noise.heading_deg) * rng.normal());
                    a.kinematics.speed_mps = std::max(0.0, a.kinematics.speed_mps + noise.speed_mps * rng.normal());
                }
            }
            if (recognizer.observe(t, agents)) {
                const auto r = recognizer.result(label.actor, label.target);
                current = r && r->model >= 0
                              ? std::optional(models.models[static_cast<std::size_t>(r->model)].intention)
                              : std::nullopt;
                if (steps != nullptr) record_step(recognizer, agents, label, t, *steps);
            }
        }
        // Judged over the labelled interval only: before it the intention has not begun, after it
        // (an approach that has arrived, a pass that is clear) it is over.
        if (t >= label.start_s && t <= label.end_s.value_or(scenario.duration_s)) {
            trace.time_s.push_back(t - label.start_s);
            trace.recognized.push_back(current);
        }
    }
    trace.duration_s = label.end_s.value_or(scenario.duration_s) - label.start_s;
    return trace;
}

Judged judge(const std::vector<double>& time_s, const std::vector<bool>& right, double duration_s) {
    Judged j;
    const std::size_t n = right.size();
    if (n == 0) return j;
    const double T = duration_s > 0.0 ? duration_s : time_s.back();
    j.final_right = right.back();
    if (j.final_right) {
        std::size_t i = n - 1;
        while (i > 0 && right[i - 1]) --i;
        j.early_detection = 100.0 * time_s[i] / T;
    }
    const auto correct = std::count(right.begin(), right.end(), true);
    j.correct_duration = 100.0 * static_cast<double>(correct) / static_cast<double>(n);
    return j;
}

IntentionScore score(const std::vector<RunTrace>& traces) {
    IntentionScore s;
    s.runs = static_cast<int>(traces.size());
    s.correct_at_percent.assign(101, 0.0);
    if (traces.empty()) return s;
    double accuracy = 0.0;
    double early = 0.0;
    double duration = 0.0;
    for (const RunTrace& t : traces) {
        const std::size_t n = t.recognized.size();
        if (n == 0) continue;
        auto right = [&](std::size_t i) { return t.recognized[i] == t.truth; };
        std::vector<bool> flags(n);
        for (std::size_t i = 0; i < n; ++i) flags[i] = right(i);
        const Judged j = judge(t.time_s, flags, t.duration_s);
        accuracy += j.final_right ? 1.0 : 0.0;
        early += j.early_detection / 100.0;
        duration += j.correct_duration / 100.0;
        for (int p = 0; p <= 100; ++p) {
            const auto i =
                std::min(n - 1, static_cast<std::size_t>(std::llround(p / 100.0 * static_cast<double>(n - 1))));
            s.correct_at_percent[static_cast<std::size_t>(p)] += right(i) ? 1.0 : 0.0;
        }
    }
    const double runs = static_cast<double>(traces.size());
    s.accuracy = 100.0 * accuracy / runs;
    s.early_detection = 100.0 * early / runs;
    s.correct_duration = 100.0 * duration / runs;
    for (double& v : s.correct_at_percent) v = 100.0 * v / runs;
    return s;
}

}  // namespace navint::tools
