// `navint bench visibility`: milliseconds per frame of every ship's local view (sightlines past
// land and hulls, tracks), one core, on the generated worlds of `navint bench sim` (~1 ship per km²)
// with one island per 4 ships (4 to 100): 200 ships among 50 land polygons.

#include "commands.hpp"

#include "navint/common/app.hpp"
#include "navint/common/logging.hpp"
#include "navint/simulator/runner.hpp"
#include "navint/visibility/visibility.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

namespace navint::tools {

Scenario make_benchmark_scenario(std::size_t agents, std::uint64_t seed, std::size_t islands);

namespace {

struct BenchVisibilityOptions {
    std::vector<std::size_t> agents{20, 200, 2000};
    double seconds = 2.0;
    std::optional<std::size_t> frames;  // exactly this many measured frames instead of --seconds
    std::uint64_t seed = 1;
    bool json = false;
    unsigned threads = 1;
};

int run_bench_visibility(const BenchVisibilityOptions& o) {
    logging::setup("warn");
    if (!o.json) {
        std::printf("%8s %6s %10s %12s %14s\n", "agents", "land", "ms/frame", "pairs tested", "seen per ship");
    }
    for (std::size_t agents : o.agents) {
        const Scenario s = make_benchmark_scenario(agents, o.seed, std::clamp<std::size_t>(agents / 4, 4, 100));
        sim::Runner runner(s);
        visibility::VisibilityOptions options;
        options.threads = o.threads;
        visibility::Visibility v(s.land, s.agents, options);
        std::vector<visibility::ShipState> ships;
        auto frame = [&] {
            runner.step();
            const auto states = runner.world().states();
            ships.resize(states.size());
            for (std::size_t i = 0; i < states.size(); ++i) {
                ships[i] = {s.agents[i].id, states[i].position, states[i].heading_rad, states[i].speed_mps};
            }
            const auto t0 = std::chrono::steady_clock::now();
            v.update(runner.world().sim_time_s(), ships);
            return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        };
        for (int i = 0; i < 10; ++i) frame();  // warm-up: Bullet's caches, the tracks
        std::vector<double> times;
        double total = 0.0, pairs = 0.0, seen = 0.0;
        // A fixed count makes two builds measure the same worlds (the scene moves on with each frame).
        const auto more = [&] {
            return o.frames ? times.size() < *o.frames : times.size() < 5 || total < 1000.0 * o.seconds;
        };
        while (more()) {
            const double ms = frame();
            times.push_back(ms);
            total += ms;
            pairs += static_cast<double>(v.pairs_tested());
            for (const auto& view : v.views()) seen += static_cast<double>(view.visible.size());
        }
        std::sort(times.begin(), times.end());
        const double median = times[times.size() / 2];
        const double n = static_cast<double>(times.size());
        nlohmann::json row = {{"agents", agents},
                              {"land_polygons", v.land_polygons()},
                              {"ms_per_frame", std::round(median * 1000.0) / 1000.0},
                              {"pairs_tested", std::round(pairs / n)},
                              {"seen_per_ship", std::round(seen / n / static_cast<double>(agents) * 10.0) / 10.0},
                              {"frames", times.size()},
                              {"threads", o.threads}};
        if (o.json) {
            std::printf("%s\n", row.dump().c_str());
        } else {
            std::printf("%8zu %6zu %10.3f %12.0f %14.1f\n", agents, v.land_polygons(), median, pairs / n,
                        seen / n / static_cast<double>(agents));
        }
        std::fflush(stdout);
    }
    return 0;
}

}  // namespace

void add_bench_visibility_command(CLI::App& bench) {
    auto o = std::make_shared<BenchVisibilityOptions>();
    auto* cmd = bench.add_subcommand("visibility", "milliseconds per frame of every ship's local view");
    cmd->add_option("--agents", o->agents, "ship counts to measure")
        ->check(navint::cli::fleet_size)
        ->delimiter(',')
        ->capture_default_str();
    auto* seconds = cmd->add_option("--seconds", o->seconds, "wall time per measurement (at least 5 frames)")
                        ->check(navint::cli::positive)
                        ->capture_default_str();
    cmd->add_option("--frames", o->frames,
                    "measure exactly this many frames after the warm-up (the same worlds every run: for comparing "
                    "two builds)")
        ->check(CLI::Range(1, 1000000))
        ->excludes(seconds);
    cmd->add_option("--seed", o->seed, "seed of the generated worlds")->capture_default_str();
    cmd->add_option("--threads", o->threads, "threads computing the views (0: one per core)")->capture_default_str();
    cmd->add_flag("--json", o->json, "one JSON object per line");
    cmd->callback([o] {
        command_result() = app::guarded_main("navint bench visibility", [&] { return run_bench_visibility(*o); });
    });
}

}  // namespace navint::tools
