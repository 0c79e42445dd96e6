// navint-visibility: each ship's local view (visible contacts, lost contacts projected from their last
// speed and heading), from navint/world/* to navint/visibility/views. Domain from NAVINT_DOMAIN.

#include "navint/common/app.hpp"
#include "navint/common/logging.hpp"
#include "navint/dds/participant.hpp"
#include "navint/visibility/visibility_service.hpp"

#include "navint/common/cli.hpp"

int main(int argc, char** argv) {
    CLI::App cli{"navint-visibility: what each ship can see (line of sight past land and hulls, sensor range)"};
    std::string profiles;
    std::string log_level;
    navint::visibility::VisibilityOptions options;
    cli.add_option("--threads", options.threads, "threads computing the views (0: one per core)")
        ->capture_default_str();
    navint::cli::add_service_options(cli, profiles, log_level);
    NAVINT_PARSE(cli, argc, argv);

    return navint::app::guarded_main("navint-visibility", [&] {
        navint::logging::setup(log_level);
        navint::app::install_signal_handlers();
        navint::dds::ParticipantOptions participant_options;
        participant_options.name = "navint-visibility";
        participant_options.profiles_file = profiles;
        navint::dds::Participant participant(participant_options);
        navint::visibility::VisibilityService service(participant, options);
        service.start();
        spdlog::info("navint-visibility: on DDS domain {}; Ctrl-C stops", participant.domain_id());
        while (!navint::app::wait_for_shutdown(std::chrono::seconds(1))) {
        }
        service.stop();
        const auto s = service.stats();
        spdlog::info(
            "navint-visibility: {} frames received, {} processed, {} dropped, {} before the map, {} bad, {} failed, "
            "{} copies of the map or ships' list ignored",
            s.frames_received, s.frames_processed, s.frames_dropped, s.frames_before_world, s.bad_samples,
            s.frames_failed, s.world_repeated);
        return 0;
    });
}
