// `navint scenarios generate|check|labels`: randomized training and test scenarios, validation of
// scenario files, and the ground truth a scenario's behaviours act out (for authoring "truth").

#include "commands.hpp"

#include "generators.hpp"
#include "navint/common/app.hpp"
#include "navint/common/error.hpp"
#include "navint/common/scenario.hpp"
#include "navint/simulator/runner.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <map>

namespace navint::tools {

void add_scenario_commands(CLI::App& app) {
    auto* scenarios = app.add_subcommand("scenarios", "work with scenario files");
    scenarios->require_subcommand(1);
    struct GenerateOptions {
        std::string intention = "all";
        std::uint64_t count = 20;
        std::uint64_t seed = 1;
        std::string set;
        std::string out;
    };
    auto g = std::make_shared<GenerateOptions>();
    auto* generate = scenarios->add_subcommand(
        "generate", "write randomized two-ship scenarios with ground truth (training: seeds " +
                        std::to_string(kTrainingSeeds.first) + ".." +
                        std::to_string(kTrainingSeeds.first + kTrainingSeeds.count - 1) + ", test: seeds " +
                        std::to_string(kTestSeeds.first) + ".." +
                        std::to_string(kTestSeeds.first + kTestSeeds.count - 1) + ")");
    generate->add_option("--intention", g->intention, "approach, pass, overtake, follow, intercept or all")
        ->capture_default_str();
    generate->add_option("--count", g->count, "scenarios per intention")
        ->check(navint::cli::positive)
        ->capture_default_str();
    generate->add_option("--seed", g->seed, "first seed")->capture_default_str();
    generate
        ->add_option("--set", g->set,
                     "a standard set: training (" + std::to_string(kTrainingSeeds.count) + " per intention) or test (" +
                         std::to_string(kTestSeeds.count) + " per intention)")
        ->check(CLI::IsMember({"training", "test"}));
    generate->add_option("--out", g->out, "output directory (created if missing)")->required();
    generate->callback([g] {
        command_result() = app::guarded_main("navint scenarios generate", [&] {
            std::vector<Intention> intentions;
            if (g->intention == "all") {
                intentions = generated_intentions();
            } else {
                const auto i = intention_from_string(g->intention);
                if (!i || !is_low_level(*i)) {
                    throw ConfigError("--intention: '" + g->intention +
                                      "' is not one of approach, pass, overtake, follow, intercept, all");
                }
                intentions = {*i};
            }
            SeedRange seeds{g->seed, g->count};
            if (g->set == "training") seeds = kTrainingSeeds;
            if (g->set == "test") seeds = kTestSeeds;
            std::filesystem::create_directories(g->out);
            app::StatusLine status(stderr, std::chrono::seconds(2));
            const std::size_t total = intentions.size() * seeds.count;
            std::size_t done = 0;
            for (Intention intention : intentions) {
                for (std::uint64_t seed = seeds.first; seed < seeds.first + seeds.count; ++seed) {
                    const auto path = std::filesystem::path(g->out) / generated_file_name(intention, seed);
                    save_scenario(generate_scenario(intention, seed), path);
                    ++done;
                    status.update(path.filename().string(), static_cast<double>(done) / static_cast<double>(total));
                }
            }
            status.finish();
            std::printf("wrote %zu scenarios to %s\n", total, g->out.c_str());
            return 0;
        });
    });

    auto files = std::make_shared<std::vector<std::string>>();
    auto* check = scenarios->add_subcommand("check", "validate scenario files (exit 1 on the first bad one)");
    check->add_option("files", *files, "scenario files")->required();
    check->callback([files] {
        command_result() = app::guarded_main("navint scenarios check", [&] {
            for (const std::string& file : *files) {
                const Scenario s = load_scenario(file);
                std::map<std::string, int> classes;
                for (const AgentSpec& a : s.agents) ++classes[std::string(to_string(a.agent_class))];
                std::string mix;
                for (const auto& [name, count] : classes)
                    mix += (mix.empty() ? "" : ", ") + std::to_string(count) + " " + name;
                std::printf(
                    "%s: ok: '%s', %zu agents (%s), %zu land masses, %zu plans, %.0f Hz%s\n", file.c_str(),
                    s.name.c_str(), s.agents.size(), mix.c_str(), s.land.size(), s.plans.size(), s.physics_hz,
                    s.duration_s > 0.0 ? (", " + std::to_string(static_cast<int>(s.duration_s)) + " s").c_str() : "");
            }
            return 0;
        });
    });

    auto labelled = std::make_shared<std::string>();
    auto* labels = scenarios->add_subcommand(
        "labels",
        "run a scenario in-process and print the truth labels its behaviours act out (JSON, as in \"truth\")");
    labels->add_option("file", *labelled, "scenario file")->required();
    labels->callback([labelled] {
        command_result() = app::guarded_main("navint scenarios labels", [&] {
            const Scenario s = load_scenario(*labelled);
            if (!(s.duration_s > 0.0)) throw ConfigError(*labelled + ": needs a duration_s to run to");
            sim::Runner runner(s);
            runner.run_for(s.duration_s);
            nlohmann::json out = nlohmann::json::array();
            for (const TruthLabel& l : runner.director().labels()) {
                nlohmann::json j = {{"actor", l.actor},
                                    {"target", l.target},
                                    {"intention", std::string(to_string(l.intention))},
                                    {"start_s", l.start_s}};
                if (l.end_s) j["end_s"] = std::round(*l.end_s * 10.0) / 10.0;
                out.push_back(std::move(j));
            }
            for (const auto& j : out) std::printf("%s\n", j.dump().c_str());
            return 0;
        });
    });
}

}  // namespace navint::tools
