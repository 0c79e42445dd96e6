// navint-simulator: the naval simulator as its own process. Publishes navint/world/* and
// navint/alerts, takes navint/control/commands. Domain from NAVINT_DOMAIN.

#include "navint/common/app.hpp"
#include "navint/common/error.hpp"
#include "navint/common/logging.hpp"
#include "navint/common/scenario.hpp"
#include "navint/dds/participant.hpp"
#include "navint/simulator/ais_world.hpp"
#include "navint/simulator/simulator_service.hpp"

#include "navint/common/cli.hpp"

#include <algorithm>

int main(int argc, char** argv) {
    CLI::App cli{"navint-simulator: deterministic naval simulator publishing world state over DDS"};
    std::string scenario_path;
    std::string mode = "realtime";
    double time_scale = 1.0;
    std::optional<double> duration_s;
    std::optional<std::uint64_t> frames;
    std::string save_path;
    std::string profiles;
    std::string log_level;
    bool wait_for_controller = false;
    std::size_t wait_for_readers = 0;
    std::string ais_path;
    auto* scenario_opt = cli.add_option("scenario", scenario_path, "scenario file (JSON)");
    cli.add_option("--ais", ais_path,
                   "replay this AIS recording (decoded CSV or NMEA) as the world, without a scenario file: no land, "
                   "5 Hz, the whole recording")
        ->check(CLI::ExistingFile)
        ->excludes(scenario_opt);
    std::size_t lockstep_services = 0;
    double lockstep_timeout_s = 2.0;
    cli.add_option("--mode", mode,
                   "realtime (wall-clock paced), fast (as fast as possible) or lockstep (each frame once every "
                   "service has finished the one before: reproducible across processes)")
        ->check(CLI::IsMember({"realtime", "fast", "lockstep"}))
        ->capture_default_str();
    cli.add_option("--lockstep-services", lockstep_services,
                   "lockstep: before the first step, wait (up to 60 s) for this many services to announce themselves "
                   "(visibility, each recognizer shard, planner, controller)");
    cli.add_option("--lockstep-timeout", lockstep_timeout_s,
                   "lockstep: seconds a frame waits for a service before stepping on without it (with a warning)")
        ->check(navint::cli::positive)
        ->capture_default_str();
    cli.add_option("--time-scale", time_scale, "realtime mode: simulated seconds per wall second")
        ->check(navint::cli::positive)
        ->capture_default_str();
    cli.add_option("--duration", duration_s, "stop after this many simulated seconds (default: the scenario's)")
        ->check(navint::cli::non_negative);
    cli.add_option("--frames", frames, "stop after this many frames");
    cli.add_flag(
        "--wait-for-controller", wait_for_controller,
        "before the first step, wait (up to 60 s) for a navint-controller to match, so behaviours steer from frame 0");
    cli.add_option(
        "--wait-for-readers", wait_for_readers,
        "before the first step, wait (up to 60 s) for this many world-state readers (recognizers, viewers...)");
    cli.add_option("--save", save_path, "when stopping, save the world as a scenario file here");
    double republish_world_s = navint::sim::SimulatorOptions{}.republish_world_s;
    cli.add_option("--republish-world", republish_world_s,
                   "write the map and the ships' list again every this many wall-clock seconds, for a reader that "
                   "missed them (0: at the start only)")
        ->check(navint::cli::non_negative)
        ->capture_default_str();
    navint::cli::add_service_options(cli, profiles, log_level);
    NAVINT_PARSE(cli, argc, argv);

    return navint::app::guarded_main("navint-simulator", [&] {
        navint::logging::setup(log_level);
        navint::app::install_signal_handlers();
        if (scenario_path.empty() && ais_path.empty())
            throw navint::ConfigError("give a scenario file, or --ais FILE (see --help)");
        navint::Scenario scenario =
            ais_path.empty() ? navint::load_scenario(scenario_path) : navint::sim::scenario_of_recording(ais_path);
        navint::sim::SimulatorOptions options;
        options.mode = navint::sim::pacing_mode_from_string(mode);
        options.time_scale = time_scale;
        options.duration_s = duration_s;
        options.max_frames = frames;
        if (!save_path.empty()) options.save_path = save_path;
        if (wait_for_controller) {
            options.wait_for_state_readers = 1;
            options.wait_for_command_writers = 1;
        }
        options.wait_for_state_readers = std::max(options.wait_for_state_readers, wait_for_readers);
        options.match_timeout_s = 60.0;
        options.lockstep_services = lockstep_services;
        options.lockstep_timeout_s = lockstep_timeout_s;
        options.republish_world_s = republish_world_s;

        navint::dds::ParticipantOptions participant_options;
        participant_options.name = "navint-simulator";
        participant_options.profiles_file = profiles;
        navint::dds::Participant participant(participant_options);
        navint::sim::SimulatorService simulator(participant, std::move(scenario), options);
        simulator.start();
        spdlog::info("navint-simulator: publishing on DDS domain {}; Ctrl-C stops", participant.domain_id());
        while (!navint::app::shutdown_requested() && !simulator.finished()) {
            navint::app::wait_for_shutdown(std::chrono::milliseconds(100));
        }
        simulator.stop();
        const auto stats = simulator.stats();
        spdlog::info(
            "navint-simulator: {} frames, {:.1f} s simulated, {} alerts, {} commands applied, {} rejected, {} missed{}",
            stats.frames, stats.sim_time_s, stats.alerts, stats.commands_applied, stats.commands_rejected,
            stats.commands_missed,
            options.mode == navint::sim::PacingMode::lockstep
                ? fmt::format(", lockstep released {} frames after a timeout", stats.lockstep_releases)
                : std::string());
        return 0;
    });
}
