// `navint eval ais`: recorded AIS traffic (a scenario with an "ais" section, default the Solent)
// through visibility and the low-level recognizer in-process, as `navint run` wires them, and the
// recognizer's calls at every close pass against a geometric truth from the tracks.
//
// Close pass: two vessels, both under way (> 1 kn), within 0.25 nm; its closest point of approach
// (CPA) is the moment of least distance while they are that close (one encounter until they have
// not been that close for two minutes). Geometric truth for the ordered
// pair (A, B) at the CPA, from their courses over ground and speeds:
//   courses 45° or more apart                               A passes B (head-on or crossing);
//   within 45°, A faster by more than 1 kn, A astern of B a minute before    A overtakes B;
//   within 45°, speeds within 1 kn, A astern of B a minute before            A follows B;
// (astern: more than 50 m behind along B's course).
//   otherwise (A slower, or ahead)                           no truth for (A, B) (B's pair has it).
// The recognizer's call for (A, B): the intention it recognized most often at the symbol steps of
// the minute before the CPA ("none" when it recognized nothing).

#include "ais_truth.hpp"
#include "commands.hpp"
#include "highlevel.hpp"

#include "navint/common/app.hpp"
#include "navint/common/error.hpp"
#include "navint/common/logging.hpp"
#include "navint/kernels/frame_recognizer.hpp"
#include "navint/perception/recording.hpp"
#include "navint/simulator/ais_world.hpp"
#include "navint/visibility/visibility.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

namespace navint::tools {

namespace {

struct AisEvalCli {
    std::string scenario;
    std::string models;
    std::optional<double> duration_s;
    bool json = false;
    bool no_visibility = false;
    bool interpolated = false;
};

int run_ais(const AisEvalCli& c) {
    logging::setup("warn");
    const Scenario scenario =
        load_scenario(c.scenario.empty() ? scenarios_dir() / "solent.json" : std::filesystem::path(c.scenario));
    if (!scenario.ais) throw ConfigError("navint eval ais: " + scenario.name + " replays no AIS (no \"ais\" section)");
    // The recording through the tracker takes the AIS profile's models; interpolated, the default.
    const perception::SensorProfile ais_profile = perception::resolve_sensor("ais");
    const ModelSet models =
        load_model_set(!c.models.empty()                                ? std::filesystem::path(c.models)
                       : !c.interpolated && !ais_profile.models.empty() ? ais_profile.models
                                                                        : scenarios_dir() / "models" / "default.json");
    sim::AisWorld world(scenario);
    double duration = scenario.duration_s > 0 ? std::min(scenario.duration_s, world.duration_s()) : world.duration_s();
    if (c.duration_s) duration = std::min(duration, *c.duration_s);
    const auto frames = static_cast<std::uint64_t>(std::floor(duration / world.time_step_s()));
    kernels::FrameRecognizer recognizer(models, kernels::CoreKind::cpu);
    std::optional<visibility::Visibility> sight;
    if (!c.no_visibility) sight.emplace(scenario.land, world.agents());

    // Per ordered pair, the symbol steps' calls.
    PairCalls calls;
    std::map<Intention, std::uint64_t> pair_steps;
    std::vector<kernels::AgentSample> agents;
    std::vector<visibility::ShipState> ships;
    // The recording's reports through the tracker (the AIS profile's errors assumed): what a live
    // feed would give, each frame from the reports before it.
    perception::RecordedPicture picture(world.tracks(), world.tracks().start_s() + scenario.ais->start_s, ais_profile);
    std::vector<perception::TrackEstimate> estimates;
    std::uint64_t steps = 0;
    app::StatusLine status(stderr, std::chrono::seconds(2));
    const auto started = std::chrono::steady_clock::now();
    for (std::uint64_t f = 0; f <= frames; ++f) {
        if (f > 0) world.step();
        const double t = world.sim_time_s();
        agents.clear();
        ships.clear();
        if (c.interpolated) {
            for (const ais::Sample& s : world.present()) {
                agents.push_back({s.mmsi, {s.position, s.heading_rad, s.speed_mps}});
                ships.push_back({s.mmsi, s.position, s.heading_rad, s.speed_mps});
            }
        } else {
            picture.advance(t, estimates);
            for (const perception::TrackEstimate& e : estimates) {
                agents.push_back({e.contact, {e.position, e.course_rad, e.speed_mps, e.velocity_sigma_mps()}});
                ships.push_back({e.contact, e.position, e.course_rad, e.speed_mps});
            }
        }
        if (!observe_frame(recognizer, sight ? &*sight : nullptr, t, agents, ships)) continue;
        ++steps;
        for (const auto& r : recognizer.recognitions()) {
            const Intention i = models.models[static_cast<std::size_t>(r.result.model)].intention;
            calls[{r.actor, r.target}].emplace_back(t, i);
            ++pair_steps[i];
        }
        if (f % 500 == 0) status.update(fmt::format("{}: t={:.0f} s", scenario.name, t), t / duration);
    }
    status.finish();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

    const double t0 = world.tracks().start_s() + scenario.ais->start_s;
    const EncounterJudgement judgement = judge_encounters(world.tracks(), t0, duration, calls);
    nlohmann::json encounters = nlohmann::json::array();
    for (const JudgedPass& j : judgement.passes) {
        nlohmann::json e{
            {"a", j.pass.a}, {"b", j.pass.b}, {"cpa_s", j.pass.time_s}, {"cpa_m", std::round(j.pass.distance_m)}};
        for (const auto& [key, d] : {std::pair("a_to_b", &j.a_to_b), std::pair("b_to_a", &j.b_to_a)})
            e[key] = {{"truth", name_of(d->truth)}, {"recognized", name_of(d->recognized)}};
        encounters.push_back(e);
    }
    // Per ordered pair, its calls over time as runs of one intention: [from s, to s, intention].
    nlohmann::json timeline = nlohmann::json::object();
    const double period = models.symbol_period_s;
    // Ordered pairs held as "intercept" for 20 s or more without a break: what would alarm a watch.
    std::size_t intercepts_held = 0;
    for (const auto& [pair, list] : calls) {
        nlohmann::json runs = nlohmann::json::array();
        bool held = false;
        for (std::size_t i = 0; i < list.size();) {
            std::size_t j = i;
            while (j + 1 < list.size() && list[j + 1].second == list[i].second &&
                   list[j + 1].first - list[j].first <= period * 1.5)
                ++j;
            runs.push_back({list[i].first, list[j].first, to_string(list[i].second)});
            held = held || (list[i].second == Intention::intercept && list[j].first - list[i].first + period >= 20.0);
            i = j + 1;
        }
        if (held) ++intercepts_held;
        timeline[fmt::format("{}>{}", pair.first, pair.second)] = runs;
    }
    nlohmann::json recognized = nlohmann::json::object();
    for (const auto& [i, n] : pair_steps) recognized[std::string(to_string(i))] = n;
    const nlohmann::json out{{"scenario", scenario.name},
                             {"vessels", world.agents().size()},
                             {"bad_rows", world.read_stats().bad},
                             {"outliers", world.tracks().outliers()},
                             {"duration_s", duration},
                             {"frames", frames + 1},
                             {"symbol_steps", steps},
                             {"frames_per_s", std::round(static_cast<double>(frames + 1) / wall)},
                             {"visibility", sight.has_value()},
                             {"tracker", !c.interpolated},
                             {"pairs_recognized", calls.size()},
                             {"pair_steps", recognized},
                             {"close_passes", judgement.passes.size()},
                             {"judged", judgement.judged},
                             {"agreement", std::round(10.0 * judgement.agreement_percent()) / 10.0},
                             {"intercepts_held_20s", intercepts_held},
                             {"confusion", judgement.confusion},
                             {"encounters", encounters},
                             {"timeline", timeline}};
    if (c.json) {
        std::printf("%s\n", out.dump().c_str());
        return 0;
    }
    std::printf("%s: %zu vessels, %.0f s of recording, %llu frames at %.0f Hz (%.0f frames/s in-process, %s, %s)\n",
                scenario.name.c_str(), world.agents().size(), duration, static_cast<unsigned long long>(frames + 1),
                1.0 / world.time_step_s(), static_cast<double>(frames + 1) / wall,
                sight ? "local views" : "global knowledge",
                c.interpolated ? "interpolated between reports" : "through the tracker");
    std::printf("recognized: %zu ordered pairs;", calls.size());
    for (const auto& [i, n] : pair_steps)
        std::printf(" %s %llu", to_string(i).data(), static_cast<unsigned long long>(n));
    std::printf(" pair-steps; %zu ordered pairs held as intercept for 20 s or more\n", intercepts_held);
    std::printf(
        "close passes (under way, within 0.25 nm): %zu; ordered pairs with a geometric truth: %d, the recognizer "
        "agreed on %d (%.1f%%)\n",
        judgement.passes.size(), judgement.judged, judgement.agreed, judgement.agreement_percent());
    std::printf("%-10s | %s\n", "truth", "recognized in the minute before the closest approach");
    for (const auto& [truth, row] : judgement.confusion) {
        std::printf("%-10s |", truth.c_str());
        for (const auto& [call, n] : row) std::printf(" %s %d", call.c_str(), n);
        std::printf("\n");
    }
    return 0;
}

}  // namespace

void add_ais_eval_command(CLI::App& eval) {
    auto c = std::make_shared<AisEvalCli>();
    auto* cmd = eval.add_subcommand(
        "ais",
        "recorded AIS traffic (default: the Solent) through the recognizers in-process: intentions per pair, "
        "close passes, the recognizer's calls against a geometric truth, frame rate");
    cmd->add_option("scenario", c->scenario, "a scenario with an \"ais\" section (default: scenarios/solent.json)");
    cmd->add_option("--models", c->models, "model file (default: scenarios/models/default.json)");
    cmd->add_option("--duration", c->duration_s, "only this many seconds of the recording")->check(CLI::PositiveNumber);
    cmd->add_flag("--json", c->json,
                  "one JSON object instead of the summary: every encounter, and every ordered pair's intentions "
                  "over time (\"timeline\": \"actor>target\": [[from s, to s, intention], ...])");
    cmd->add_flag("--no-visibility", c->no_visibility, "recognize every pair (global knowledge)");
    cmd->add_flag("--interpolated", c->interpolated,
                  "the recording interpolated between reports (which knows each vessel's next report) instead of "
                  "through the tracker");
    cmd->callback([c] { command_result() = app::guarded_main("navint eval ais", [&] { return run_ais(*c); }); });
}

}  // namespace navint::tools
