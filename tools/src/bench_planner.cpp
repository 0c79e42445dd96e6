// `navint bench planner`: milliseconds per step of the plan recognizer (planner.hpp, no DDS) on the
// generated worlds of `navint bench sim` (one ship in ten a naval vessel, each with an instance of
// every shipped network), fed `--pairs` low-level intentions a step, drawn at random toward the
// naval vessels (actors any ship, the five intentions alike; with `--any-target`, toward any ship),
// the ships moving on one frame a step;
// with `--views`, each vessel's local view as well (visibility.hpp, not timed), so hiding is judged;
// `--follows` and `--kept` draw them as a recognizer's are: mostly follows, mostly held.

#include "commands.hpp"
#include "highlevel.hpp"

#include "navint/common/app.hpp"
#include "navint/common/error.hpp"
#include "navint/common/logging.hpp"
#include "navint/common/random.hpp"
#include "navint/planner/planner.hpp"
#include "navint/simulator/runner.hpp"
#include "navint/visibility/visibility.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <tuple>

namespace navint::tools {

Scenario make_benchmark_scenario(std::size_t agents, std::uint64_t seed, std::size_t islands);

namespace {

struct BenchPlannerOptions {
    std::vector<std::size_t> agents{1000, 10000};
    std::size_t pairs = 5000;
    double seconds = 2.0;
    std::uint64_t seed = 1;
    bool views = false;
    bool any_target = false;
    std::optional<double> follows;  // the share of the intentions that are follows (else the five alike)
    double kept = 0.0;              // the share of a step's intentions that the next step keeps
    int threads = 0;
    bool json = false;
};

int run_bench_planner(const BenchPlannerOptions& o) {
    logging::setup("warn");
    const planner::NetworkSet networks = planner::load_networks(scenarios_dir() / "networks");
    if (!o.json)
        std::printf("%8s %8s %8s %10s %10s %8s   %s\n", "agents", "vessels", "pairs", "ms/step", "views", "threads",
                    "mean ms: intentions, hiding, groups, networks");
    for (const std::size_t agents : o.agents) {
        const Scenario s = make_benchmark_scenario(agents, o.seed, 0);
        sim::Runner runner(s);
        planner::PlannerOptions options;
        options.threads = o.threads;
        planner::Planner planner(networks, options);
        planner.set_agents(s.agents);
        const std::vector<std::uint32_t> vessels = planner.vessels();
        if (vessels.empty()) throw navint::Error(std::to_string(agents) + " ships hold no naval vessel");
        std::optional<visibility::Visibility> sight;
        if (o.views) sight.emplace(s.land, s.agents);
        SplitMix64 rng(o.seed);
        const auto pick = [&rng](std::size_t n) {
            return static_cast<std::size_t>(rng.uniform() * static_cast<double>(n)) % n;
        };
        constexpr std::array kIntentions{Intention::approach, Intention::pass, Intention::overtake, Intention::follow,
                                         Intention::intercept};
        constexpr std::array kOthers{Intention::approach, Intention::pass, Intention::overtake, Intention::intercept};
        std::vector<visibility::ShipState> ships;
        std::vector<planner::Recognized> previous;  // the step before's intentions (--kept)
        auto step = [&] {
            runner.step();
            const auto states = runner.world().states();
            planner::PlannerFrame f;
            f.frame = runner.world().frame();
            f.sim_time_s = runner.world().sim_time_s();
            ships.resize(states.size());
            for (std::size_t i = 0; i < states.size(); ++i) {
                f.poses[s.agents[i].id] = {states[i].position, states[i].heading_rad, states[i].speed_mps};
                ships[i] = {s.agents[i].id, states[i].position, states[i].heading_rad, states[i].speed_mps};
            }
            f.recognized.reserve(o.pairs);
            for (std::size_t k = 0; k < o.pairs; ++k) {
                if (o.kept > 0.0 && k < previous.size() && rng.uniform() < o.kept) {
                    f.recognized.push_back(previous[k]);  // a recognizer's pairs mostly hold from step to step
                    continue;
                }
                const std::uint32_t target =
                    o.any_target ? s.agents[pick(s.agents.size())].id : vessels[pick(vessels.size())];
                std::uint32_t actor = s.agents[pick(s.agents.size())].id;
                if (actor == target) actor = s.agents[(pick(s.agents.size()) + 1) % s.agents.size()].id;
                Intention intention = Intention::follow;
                if (!o.follows) {
                    intention = kIntentions[pick(kIntentions.size())];
                } else if (rng.uniform() >= *o.follows) {
                    intention = kOthers[pick(kOthers.size())];
                }
                f.recognized.push_back({actor, target, intention});
            }
            // In the order a recognizer publishes them (actor-major), which the planner need not sort.
            std::sort(f.recognized.begin(), f.recognized.end(), [](const auto& a, const auto& b) {
                return std::tie(a.actor, a.target, a.intention) < std::tie(b.actor, b.target, b.intention);
            });
            if (o.kept > 0.0) previous = f.recognized;
            if (sight) {
                sight->update(f.sim_time_s, ships);
                f.views = vessel_views(*sight, vessels);
            }
            const auto t0 = std::chrono::steady_clock::now();
            planner.step(f);
            return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        };
        for (int i = 0; i < 3; ++i) step();  // warm-up: streaks, evidence, the networks' first activation
        std::vector<double> times;
        planner::PlannerStepTimes parts;  // summed over the measured steps
        double total = 0.0;
        while (times.size() < 5 || total < 1000.0 * o.seconds) {
            times.push_back(step());
            parts += planner.last_step_times();
            total += times.back();
        }
        std::sort(times.begin(), times.end());
        const double median = times[times.size() / 2];
        const auto mean_ms = [&times](double sum_s) {
            return std::round(sum_s * 1e6 / static_cast<double>(times.size())) / 1000.0;
        };
        const auto per_step = [&times](std::uint64_t count) {  // to a tenth
            return std::round(static_cast<double>(count) * 10.0 / static_cast<double>(times.size())) / 10.0;
        };
        if (o.json) {
            nlohmann::json row = {{"agents", agents},
                                  {"vessels", vessels.size()},
                                  {"pairs", o.pairs},
                                  {"targets", o.any_target ? "any ship" : "naval vessels"},
                                  {"ms_per_step", std::round(median * 1000.0) / 1000.0},
                                  {"steps", times.size()},
                                  {"networks_threads", parts.networks_threads},
                                  {"groups_beside_networks", parts.groups_beside_networks},
                                  {"follows_per_step", per_step(parts.follows)},
                                  {"group_events_per_step", per_step(parts.group_events)},
                                  {"mean_ms",
                                   {{"intentions", mean_ms(parts.intentions_s)},
                                    {"hiding", mean_ms(parts.hiding_s)},
                                    {"groups", mean_ms(parts.groups_s)},
                                    {"networks", mean_ms(parts.networks_s)}}},
                                  {"views", o.views}};
            if (o.follows) row["follows"] = *o.follows;
            if (o.kept > 0.0) row["kept"] = o.kept;
            std::printf("%s\n", row.dump().c_str());
        } else {
            std::printf("%8zu %8zu %8zu %10.3f %10s %8d   %.3f, %.3f, %.3f, %.3f%s\n", agents, vessels.size(), o.pairs,
                        median, o.views ? "yes" : "no", parts.networks_threads, mean_ms(parts.intentions_s),
                        mean_ms(parts.hiding_s), mean_ms(parts.groups_s), mean_ms(parts.networks_s),
                        parts.groups_beside_networks ? planner::PlannerStepTimes::kGroupsBesideNote.data() : "");
        }
        std::fflush(stdout);
    }
    return 0;
}

}  // namespace

void add_bench_planner_command(CLI::App& bench) {
    auto o = std::make_shared<BenchPlannerOptions>();
    auto* cmd = bench.add_subcommand("planner", "milliseconds per step of the plan recognizer (no DDS)");
    cmd->add_option("--agents", o->agents, "ship counts to measure (one in ten a naval vessel)")
        ->check(navint::cli::fleet_size)
        ->delimiter(',')
        ->capture_default_str();
    cmd->add_option("--pairs", o->pairs, "low-level intentions toward the vessels each step")->capture_default_str();
    cmd->add_option("--seconds", o->seconds, "planner time per measurement (at least 5 steps)")
        ->check(navint::cli::positive)
        ->capture_default_str();
    cmd->add_option("--seed", o->seed, "seed of the generated worlds and intentions")->capture_default_str();
    cmd->add_option("--threads", o->threads,
                    "threads stepping the vessels' networks where there are " +
                        std::to_string(planner::kParallelVessels) + " vessels or more (0: one per core, at most 8)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    cmd->add_flag("--views", o->views, "give the planner each vessel's view too (hiding judged; views not timed)");
    cmd->add_flag("--any-target", o->any_target,
                  "draw each intention's target from every ship, as a recognizer's pairs are (groups of followers "
                  "form among all ships), not only the naval vessels");
    cmd->add_option("--follows", o->follows,
                    "the share of the intentions that are follows, the rest the other four alike (default: the five "
                    "alike); a recognizer's pairs in bench pipeline's fleets are 97% follows")
        ->check(CLI::Range(0.0, 1.0));
    cmd->add_option("--kept", o->kept,
                    "the share of a step's intentions the next step keeps, the rest drawn anew (0: all anew; a "
                    "recognizer's pairs mostly hold, and its groups change by a few percent a step)")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    cmd->add_flag("--json", o->json, "one JSON object per line");
    cmd->callback(
        [o] { command_result() = app::guarded_main("navint bench planner", [&] { return run_bench_planner(*o); }); });
}

}  // namespace navint::tools
