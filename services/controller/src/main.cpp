// navint-controller: steers the ships of a scenario over DDS (navint/control/commands) from the world
// state it receives, and publishes the ground truth (navint/truth/labels). Domain from NAVINT_DOMAIN.

#include "navint/common/app.hpp"
#include "navint/common/logging.hpp"
#include "navint/common/scenario.hpp"
#include "navint/controller/controller_service.hpp"
#include "navint/dds/participant.hpp"

#include "navint/common/cli.hpp"

int main(int argc, char** argv) {
    CLI::App cli{"navint-controller: runs a scenario's behaviours and publishes ship commands over DDS"};
    std::string scenario_path;
    std::string profiles;
    std::string policy;
    std::string log_level;
    cli.add_option("scenario", scenario_path, "scenario file (JSON), the same one the simulator runs")->required();
    cli.add_option("--policy", policy, "reaction policy file (JSON), e.g. scenarios/policies/evade.json");
    navint::cli::add_service_options(cli, profiles, log_level);
    NAVINT_PARSE(cli, argc, argv);

    return navint::app::guarded_main("navint-controller", [&] {
        navint::logging::setup(log_level);
        navint::app::install_signal_handlers();
        navint::Scenario scenario = navint::load_scenario(scenario_path);
        navint::dds::ParticipantOptions participant_options;
        participant_options.name = "navint-controller";
        participant_options.profiles_file = profiles;
        navint::dds::Participant participant(participant_options);
        navint::controller::ControllerOptions options;
        if (!policy.empty()) options.policy = navint::controller::load_policy(policy);
        navint::controller::ControllerService controller(participant, std::move(scenario), options);
        controller.start();
        spdlog::info("navint-controller: on DDS domain {}; Ctrl-C stops", participant.domain_id());
        while (!navint::app::wait_for_shutdown(std::chrono::seconds(1))) {
        }
        controller.stop();
        const auto stats = controller.stats();
        spdlog::info("navint-controller: {} frames seen, {} commands sent, {} labels", stats.frames_seen,
                     stats.commands_sent, stats.labels);
        return 0;
    });
}
