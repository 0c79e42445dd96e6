// navint: one entry point with subcommands, like git or ros2. `navint --help` lists them.

#include "../src/commands.hpp"

#include "navint/common/cli.hpp"

namespace navint::tools {
int& command_result() {
    static int result = 0;
    return result;
}
}  // namespace navint::tools

int main(int argc, char** argv) {
    CLI::App app{
        "navint: live recognition of ship intentions and coordinated plans over DDS.\n"
        "Every service can run on its own (navint-simulator, ...) or together here."};
    app.set_version_flag("--version", std::string("navint ") + NAVINT_VERSION);
    app.require_subcommand(1);
    navint::tools::add_run_commands(app);
    navint::tools::add_scenario_commands(app);
    navint::tools::add_recognition_commands(app);
    navint::tools::add_bench_commands(app);
    navint::tools::add_spy_commands(app);
    navint::tools::add_record_commands(app);
    navint::tools::add_view_command(app);
    navint::tools::add_discovery_command(app);
    NAVINT_PARSE(app, argc, argv);
    return navint::tools::command_result();
}
