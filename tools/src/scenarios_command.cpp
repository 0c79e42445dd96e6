// `navint scenarios check FILE...`: validates scenario files and prints a one-line summary each.

#include "commands.hpp"

#include "navint/common/app.hpp"
#include "navint/common/scenario.hpp"

#include <cstdio>
#include <map>

namespace navint::tools {

void add_scenario_commands(CLI::App& app) {
    auto* scenarios = app.add_subcommand("scenarios", "work with scenario files");
    scenarios->require_subcommand(1);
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
}

}  // namespace navint::tools
