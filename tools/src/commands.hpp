#pragma once
// The subcommands of the `navint` launcher; each registers itself on the CLI.

#include "navint/common/cli.hpp"

#include <filesystem>

namespace navint::tools {

void add_run_commands(CLI::App& app);    // run, demo
void add_bench_commands(CLI::App& app);  // bench sim|recognize|visibility|planner|pipeline
void add_bench_recognize_command(CLI::App& bench);
void add_bench_visibility_command(CLI::App& bench);
void add_bench_planner_command(CLI::App& bench);
void add_bench_pipeline_command(CLI::App& bench);
void add_scenario_commands(CLI::App& app);     // scenarios check
void add_recognition_commands(CLI::App& app);  // train, eval lowlevel|trace
void add_plan_eval_commands(CLI::App& eval);   // eval complex|highlevel|intents
void add_ais_eval_command(CLI::App& eval);     // eval ais
void add_record_commands(CLI::App& app);       // record, replay, mcap info|cat
void add_view_command(CLI::App& app);          // view
void add_discovery_command(CLI::App& app);     // discovery
void add_spy_commands(CLI::App& app);          // spy participants|topics|info|echo|hz|bw

/// The exit code of the subcommand that ran (set by its callback).
int& command_result();

/// Where the shipped scenarios live: $NAVINT_SCENARIOS, else the source tree's scenarios/.
std::filesystem::path scenarios_dir();

}  // namespace navint::tools
