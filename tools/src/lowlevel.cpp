#include "lowlevel.hpp"

#include "generators.hpp"

#include "navint/common/error.hpp"
#include "navint/common/random.hpp"
#include "navint/kernels/frame_recognizer.hpp"
#include "navint/kernels/symbolizer.hpp"
#include "navint/simulator/runner.hpp"

#include <fmt/format.h>
#include <omp.h>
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

/// A stream per scenario and sensor seed, apart from every other draw of the run.
std::uint64_t perception_seed(const Scenario& s, std::uint64_t seed) { return seed * 1000003 + s.seed + 0x5e45; }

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

perception::SensorProfile Noise::profile() const {
    if (sensor) return *sensor;
    if (position_m > 0 || heading_deg > 0 || speed_mps > 0)
        return perception::noise_profile(position_m, heading_deg, speed_mps, 0.0);
    perception::SensorProfile perfect;
    perfect.name = "perfect";
    perfect.source = "built-in";
    return perfect;
}

PerceivedShips::PerceivedShips(const Scenario& scenario, const perception::SensorProfile& profile, std::uint64_t seed)
    : scenario_(scenario),
      perception_(profile, perception_seed(scenario, seed), 0, perception::station_for(profile, scenario)) {
    if (profile.perfect()) return;
    const auto frames = static_cast<int>(std::llround(kPerceptionPrerollS * scenario.physics_hz));
    truth_.resize(scenario.agents.size());
    for (int f = frames; f > 0; --f) {
        const double t = -f * scenario.time_step_s();
        for (std::size_t i = 0; i < scenario.agents.size(); ++i) {
            const AgentSpec& a = scenario.agents[i];
            const double heading = deg_to_rad(a.start_heading_deg);
            truth_[i] = perception::true_state(a, a.start_position + heading_vector(heading) * (a.start_speed_mps * t),
                                               heading, a.start_speed_mps);
        }
        perception_.observe(t, truth_, estimates_);
    }
}

void PerceivedShips::frame(const sim::World& world, std::vector<kernels::AgentSample>& out) {
    const auto states = world.states();
    truth_.resize(states.size());
    for (std::size_t i = 0; i < states.size(); ++i) {
        truth_[i] =
            perception::true_state(scenario_.agents[i], states[i].position, states[i].heading_rad, states[i].speed_mps);
    }
    perception_.observe(world.sim_time_s(), truth_, estimates_);
    out.resize(estimates_.size());
    for (std::size_t i = 0; i < estimates_.size(); ++i) {
        const auto& e = estimates_[i];
        out[i] = {e.contact, {e.position, e.course_rad, e.speed_mps, e.velocity_sigma_mps()}};
    }
}

std::vector<kernels::Sequence> pair_symbols(const Scenario& scenario, std::uint32_t actor, std::uint32_t target,
                                            double start_s, double end_s, const ModelSet& like,
                                            std::span<const Noise> perceived) {
    // One simulation, seen through every sensor at once: each its own tracks and its own sampler.
    const ModelSet sampling = sampling_set(like);
    std::vector<kernels::FrameRecognizer> samplers;
    std::vector<PerceivedShips> ships;
    samplers.reserve(perceived.size());
    ships.reserve(perceived.size());
    for (const Noise& n : perceived) {
        samplers.emplace_back(sampling, kernels::CoreKind::serial);
        ships.emplace_back(scenario, n.profile(), n.seed);
    }
    sim::Runner runner(scenario);
    std::vector<kernels::AgentSample> agents;
    std::vector<kernels::Sequence> symbols(perceived.size());
    const auto frames = static_cast<std::uint64_t>(std::llround(scenario.duration_s * scenario.physics_hz));
    for (std::uint64_t f = 0; f <= frames; ++f) {
        if (f > 0) runner.step();
        const double t = runner.world().sim_time_s();
        for (std::size_t k = 0; k < perceived.size(); ++k) {
            ships[k].frame(runner.world(), agents);
            if (t < start_s || t > end_s) continue;
            if (samplers[k].observe(t, agents)) {
                const int symbol = samplers[k].last_symbol(actor, target);
                if (symbol >= 0) symbols[k].push_back(symbol);
            }
        }
    }
    return symbols;
}

kernels::Sequence pair_symbols(const Scenario& scenario, std::uint32_t actor, std::uint32_t target, double start_s,
                               double end_s, const ModelSet& like, const Noise& perceived) {
    return pair_symbols(scenario, actor, target, start_s, end_s, like, std::span(&perceived, 1)).front();
}

kernels::Sequence labelled_symbols(const Scenario& scenario, const ModelSet& like, const Noise& perceived) {
    const TruthLabel& label = low_level_label(scenario);
    return pair_symbols(scenario, label.actor, label.target, label.start_s, label.end_s.value_or(scenario.duration_s),
                        like, perceived);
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
    kernels::BaumWelchOptions baum_welch = o.baum_welch;
    baum_welch.radices.clear();
    for (const FeatureSpec& f : m.features) baum_welch.radices.push_back(alphabet_size(f.kind));
    std::vector<Noise> sensors(std::max<std::size_t>(1, o.sensors.size()));
    for (std::size_t k = 0; k < o.sensors.size(); ++k) sensors[k].sensor = o.sensors[k];
    // Each run's symbols under every sensor, the runs on every core (each run its own simulation:
    // the result is the same at any thread count), then filed in the runs' order.
    const std::size_t runs = scenarios.size() + o.background_runs;
    std::vector<std::vector<kernels::Sequence>> symbols(runs);
    std::size_t done_runs = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(kernels::cpu_threads())
    for (std::size_t i = 0; i < runs; ++i) {
        if (i < scenarios.size()) {
            const TruthLabel& label = low_level_label(scenarios[i]);
            symbols[i] = pair_symbols(scenarios[i], label.actor, label.target, label.start_s,
                                      label.end_s.value_or(scenarios[i].duration_s), m, sensors);
        } else {
            const Scenario b = generate_background(kBackgroundSeeds.first + (i - scenarios.size()));
            symbols[i] = pair_symbols(b, 2, 1, 0.0, b.duration_s, m, sensors);
        }
#pragma omp critical
        {
            ++done_runs;
            if (progress && omp_get_thread_num() == 0)
                progress("symbols of " + (i < scenarios.size() ? scenarios[i].name : "background pairs"),
                         0.3 * static_cast<double>(done_runs) / static_cast<double>(runs));
        }
    }
    std::map<Intention, std::vector<kernels::Sequence>> by_intention;
    std::vector<kernels::Sequence> background;
    for (std::size_t i = 0; i < runs; ++i) {
        auto& into = i < scenarios.size() ? by_intention[low_level_label(scenarios[i]).intention] : background;
        for (auto& seq : symbols[i]) into.push_back(std::move(seq));
    }
    // One job per model (the background first, then the intentions in order), on every core: each is
    // its own cross-validation and Baum-Welch, so the models are the same at any thread count.
    struct Job {
        std::optional<Intention> intention;  // none: the background
        const std::vector<kernels::Sequence>* sequences;
        kernels::CrossValidation cv;
        HmmModel model;
    };
    std::vector<Job> jobs;
    if (!background.empty()) jobs.push_back({std::nullopt, &background, {}, {}});
    for (const auto& [intention, sequences] : by_intention) jobs.push_back({intention, &sequences, {}, {}});
    std::size_t done = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(kernels::cpu_threads())
    for (std::size_t j = 0; j < jobs.size(); ++j) {
        Job& job = jobs[j];
        const Intention as = job.intention.value_or(Intention::transit);
        job.cv =
            kernels::cross_validate_states(*job.sequences, as, m.symbols(), o.state_candidates, o.folds, baum_welch);
        job.model = kernels::baum_welch(*job.sequences, as, job.cv.best_states, m.symbols(), baum_welch).model;
        job.model.background = !job.intention;
        if (job.intention) job.model.intention = *job.intention;
#pragma omp critical
        {
            ++done;
            if (progress && omp_get_thread_num() == 0)
                progress(job.intention ? "trained " + std::string(to_string(*job.intention)) : "trained the background",
                         0.3 + 0.7 * static_cast<double>(done) / static_cast<double>(jobs.size()));
        }
    }
    for (Job& job : jobs) {
        if (job.intention) {
            report.cross_validation.emplace_back(*job.intention, job.cv);
        } else {
            report.background_cross_validation = job.cv;
        }
        m.models.push_back(std::move(job.model));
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
    const auto real = [&](const char* key, double fallback) {
        const auto it = info.find(key);
        return it != info.end() && it->is_number() ? it->get<double>() : fallback;
    };
    o.baum_welch.backoff = real("backoff", o.baum_welch.backoff);
    o.baum_welch.floor = real("floor", o.baum_welch.floor);
    // The sensors the symbols were drawn under, by the names or files `navint train --sensors` took.
    if (const auto sensors = info.find("sensors"); sensors != info.end() && sensors->is_array()) {
        o.sensors.clear();
        for (const auto& name : *sensors) {
            if (name.is_string()) o.sensors.push_back(perception::resolve_sensor(name.get<std::string>()));
        }
    }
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
    PerceivedShips ships(scenario, noise.profile(), noise.seed);
    std::vector<kernels::AgentSample> agents;
    std::optional<Intention> current;
    const auto frames = static_cast<std::uint64_t>(std::llround(scenario.duration_s * scenario.physics_hz));
    for (std::uint64_t f = 0; f <= frames; ++f) {
        if (f > 0) runner.step();
        const double t = runner.world().sim_time_s();
        // The sensor and tracker see every frame; a dropped frame is one the recognizer never gets.
        ships.frame(runner.world(), agents);
        const bool dropped = noise.drop_frames > 0.0 && rng.uniform() < noise.drop_frames;
        if (!dropped) {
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
