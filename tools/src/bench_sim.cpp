// `navint bench sim`: steps per second of the simulator without DDS and with DDS publishing, on
// generated worlds of N ships among islands (density ~1 ship per km², so cost reflects ship count).

#include "commands.hpp"

#include "navint/common/app.hpp"
#include "navint/common/logging.hpp"
#include "navint/common/scenario.hpp"
#include "navint/dds/participant.hpp"
#include "navint/simulator/world.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <random>
#include <thread>

namespace navint::tools {

namespace {

struct Island {
    Vec2 centre;
    double radius_m;
};

double segment_point_distance(Vec2 a, Vec2 b, Vec2 p) {
    const Vec2 ab = b - a;
    const double len2 = dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return distance(a + ab * t, p);
}

}  // namespace

/// A world of `agents` ships on looping routes that keep clear of the islands (`islands`: 0 means
/// one per 20 ships, 4 to 100).
Scenario make_benchmark_scenario(std::size_t agents, std::uint64_t seed, std::size_t islands_wanted) {
    std::mt19937_64 rng(seed);
    auto uniform = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    Scenario s;
    s.name = "bench-" + std::to_string(agents);
    s.seed = seed;
    const double side_m = std::max(4000.0, 1000.0 * std::sqrt(static_cast<double>(agents)));
    s.bounds_min = {0.0, 0.0};
    s.bounds_max = {side_m, side_m};
    const std::size_t islands = islands_wanted > 0 ? islands_wanted : std::clamp<std::size_t>(agents / 20, 4, 100);
    std::vector<Island> placed;
    for (std::size_t k = 0; k < islands; ++k) {
        const Island island{{uniform(0.1 * side_m, 0.9 * side_m), uniform(0.1 * side_m, 0.9 * side_m)},
                            uniform(100.0, 300.0)};
        LandMass land;
        land.name = "island " + std::to_string(k);
        for (int v = 0; v < 8; ++v) {
            const double angle = kTwoPi * v / 8.0;
            const double r = island.radius_m * uniform(0.7, 1.0);
            land.outline.push_back({island.centre.x_m + r * std::cos(angle), island.centre.y_m + r * std::sin(angle)});
        }
        placed.push_back(island);
        s.land.push_back(std::move(land));
    }
    auto clear_of_land = [&](Vec2 a, Vec2 b) {
        return std::all_of(placed.begin(), placed.end(), [&](const Island& i) {
            return segment_point_distance(a, b, i.centre) > i.radius_m + 150.0;
        });
    };
    for (std::size_t n = 0; n < agents; ++n) {
        AgentSpec a;
        a.id = static_cast<std::uint32_t>(n + 1);
        a.name = "ship " + std::to_string(a.id);
        a.agent_class = n % 10 == 0 ? AgentClass::navy : (n % 3 == 0 ? AgentClass::fishing : AgentClass::merchant);
        a.length_m = uniform(10.0, 150.0);
        a.beam_m = a.length_m / 6.0;
        a.max_speed_mps = uniform(5.0, 15.0);
        a.max_accel_mps2 = 0.2;
        a.max_turn_rate_deg_s = 3.0;
        AgentPlan plan;
        plan.agent = a.id;
        Order route;
        route.loop = true;
        route.speed_mps = a.max_speed_mps * 0.8;
        for (int attempt = 0; attempt < 200 && route.waypoints.size() < 4; ++attempt) {
            const Vec2 p{uniform(0.05 * side_m, 0.95 * side_m), uniform(0.05 * side_m, 0.95 * side_m)};
            if (!clear_of_land(p, p)) continue;
            if (!route.waypoints.empty() && !clear_of_land(route.waypoints.back(), p)) continue;
            if (route.waypoints.size() == 3 && !clear_of_land(p, route.waypoints.front())) continue;
            route.waypoints.push_back(p);
        }
        if (route.waypoints.size() < 2)
            route.waypoints = {route.waypoints.empty() ? Vec2{10.0, 10.0} : route.waypoints[0]};
        a.start_position = route.waypoints.front();
        a.start_heading_deg = uniform(0.0, 360.0);
        a.start_speed_mps = *route.speed_mps;
        route.loop = route.waypoints.size() > 1;
        s.agents.push_back(a);
        plan.orders.push_back(route);
        s.plans.push_back(std::move(plan));
    }
    return s;
}

namespace {

struct BenchSimOptions {
    std::vector<std::size_t> agents{20, 200, 2000};
    double seconds = 2.0;
    bool json = false;
    std::string dds = "both";
    std::uint64_t seed = 1;
};

msg::WorldState& fill(msg::WorldState& out, const sim::World& world) {
    const auto states = world.states();
    out.frame(world.frame());
    out.sim_time_s(world.sim_time_s());
    out.agents().resize(states.size());
    for (std::size_t i = 0; i < states.size(); ++i) {
        auto& m = out.agents()[i];
        m.id(world.scenario().agents[i].id);
        m.x_m(states[i].position.x_m);
        m.y_m(states[i].position.y_m);
        m.heading_rad(states[i].heading_rad);
        m.speed_mps(states[i].speed_mps);
        m.turn_rate_radps(states[i].turn_rate_radps);
        m.aground(states[i].aground);
    }
    return out;
}

nlohmann::json bench_one(std::size_t agents, bool with_dds, const BenchSimOptions& o) {
    sim::World world(make_benchmark_scenario(agents, o.seed, 0));
    std::unique_ptr<dds::Participant> participant;
    std::optional<dds::Writer<msg::WorldState>> writer;
    std::optional<dds::Reader<msg::WorldState>> reader;
    std::atomic<bool> stop{false};
    std::atomic<std::uint64_t> received{0};
    std::thread consumer;
    if (with_dds) {
        dds::ParticipantOptions po;
        po.name = "navint-bench";
        po.loopback_only = true;
        po.topic_prefix = "bench/" + std::to_string(::getpid()) + "/";
        participant = std::make_unique<dds::Participant>(po);
        writer.emplace(participant->writer(dds::topics::world_state));
        // One subscriber taking the newest frame, as a recognizer would.
        reader.emplace(participant->reader(dds::topics::world_state));
        writer->wait_for_matched(1, std::chrono::seconds(10));
        consumer = std::thread([&] {
            msg::WorldState latest;
            while (!stop) {
                if (reader->wait_for_data(std::chrono::milliseconds(50)) && reader->take_latest(latest)) ++received;
            }
        });
    }
    msg::WorldState out;
    for (int i = 0; i < 30; ++i) {  // warm-up: allocations, caches, Bullet's pair cache
        world.step();
        if (writer) writer->write(fill(out, world));
    }
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    std::uint64_t steps = 0;
    double elapsed = 0.0;
    while (elapsed < o.seconds || steps < 10) {
        world.step();
        if (writer) writer->write(fill(out, world));
        ++steps;
        elapsed = std::chrono::duration<double>(clock::now() - start).count();
    }
    stop = true;
    if (consumer.joinable()) consumer.join();
    const double steps_per_s = static_cast<double>(steps) / elapsed;
    nlohmann::json row = {{"agents", agents},
                          {"dds", with_dds},
                          {"steps_per_s", std::round(steps_per_s * 10.0) / 10.0},
                          {"ms_per_step", std::round(1000.0 / steps_per_s * 1000.0) / 1000.0},
                          {"realtime_factor", std::round(steps_per_s * world.time_step_s() * 100.0) / 100.0},
                          {"land_polygons", world.scenario().land.size()},
                          {"steps", steps}};
    if (with_dds) row["frames_received"] = received.load();
    return row;
}

int run_bench_sim(const BenchSimOptions& o) {
    logging::setup("warn");
    std::vector<bool> variants;
    if (o.dds == "off" || o.dds == "both") variants.push_back(false);
    if (o.dds == "on" || o.dds == "both") variants.push_back(true);
    if (!o.json) {
        std::printf("%8s %5s %12s %12s %10s %6s\n", "agents", "dds", "steps/s", "ms/step", "x realtime", "land");
    }
    for (std::size_t agents : o.agents) {
        for (bool with_dds : variants) {
            const auto row = bench_one(agents, with_dds, o);
            if (o.json) {
                std::printf("%s\n", row.dump().c_str());
            } else {
                std::printf("%8zu %5s %12.1f %12.3f %10.2f %6zu\n", agents, with_dds ? "yes" : "no",
                            row["steps_per_s"].get<double>(), row["ms_per_step"].get<double>(),
                            row["realtime_factor"].get<double>(), row["land_polygons"].get<std::size_t>());
            }
            std::fflush(stdout);
        }
    }
    return 0;
}

}  // namespace

void add_bench_commands(CLI::App& app) {
    auto* bench = app.add_subcommand("bench", "benchmarks (speed is measured here, never in tests)");
    bench->require_subcommand(1);
    auto o = std::make_shared<BenchSimOptions>();
    auto* sim = bench->add_subcommand("sim", "simulator steps per second, without and with DDS publishing (one core)");
    sim->add_option("--agents", o->agents, "ship counts to measure")
        ->check(navint::cli::fleet_size)
        ->delimiter(',')
        ->capture_default_str();
    sim->add_option("--seconds", o->seconds, "wall time per measurement")
        ->check(navint::cli::positive)
        ->capture_default_str();
    sim->add_option("--dds", o->dds, "off, on or both")
        ->check(CLI::IsMember({"off", "on", "both"}))
        ->capture_default_str();
    sim->add_option("--seed", o->seed, "seed of the generated worlds")->capture_default_str();
    sim->add_flag("--json", o->json, "one JSON object per line");
    sim->callback([o] { command_result() = app::guarded_main("navint bench sim", [&] { return run_bench_sim(*o); }); });
    add_bench_recognize_command(*bench);
    add_bench_visibility_command(*bench);
    add_bench_planner_command(*bench);
    add_bench_pipeline_command(*bench);
}

}  // namespace navint::tools
