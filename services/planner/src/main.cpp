// navint-planner: coordinated plans (blockade, hammer and anvil), abnormal behaviours and the threat
// level of each naval vessel, from navint/intent/low (every shard), navint/world/*, navint/visibility/
// views and navint/alerts to navint/intent/high and navint/alerts. Domain from NAVINT_DOMAIN.

#include "navint/common/app.hpp"
#include "navint/common/logging.hpp"
#include "navint/dds/participant.hpp"
#include "navint/planner/planner_service.hpp"

#include "navint/common/cli.hpp"

#include <cstdlib>
#include <filesystem>

int main(int argc, char** argv) {
    CLI::App cli{"navint-planner: plans, abnormal behaviours and threat levels from the recognized intentions"};
    std::string networks;
    std::string profiles;
    std::string log_level;
    navint::planner::PlannerOptions options;
    cli.add_option("--networks", networks,
                   "directory of activation networks (default: $NAVINT_SCENARIOS/networks, else the source tree's)");
    cli.add_option("--group-radius", options.group_radius_m,
                   "metres: group events count as evidence for naval vessels this close to a member")
        ->check(navint::cli::positive)
        ->capture_default_str();
    cli.add_option("--threads", options.threads,
                   "threads stepping the naval vessels' networks where there are " +
                       std::to_string(navint::planner::kParallelVessels) +
                       " vessels or more (0: one per core, at most 8)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    navint::cli::add_service_options(cli, profiles, log_level);
    NAVINT_PARSE(cli, argc, argv);

    return navint::app::guarded_main("navint-planner", [&] {
        navint::logging::setup(log_level);
        navint::app::install_signal_handlers();
        std::filesystem::path dir = networks;
        if (dir.empty()) dir = navint::app::scenarios_dir(NAVINT_SOURCE_SCENARIOS_DIR) / "networks";
        auto set = navint::planner::load_networks(dir);
        navint::dds::ParticipantOptions participant_options;
        participant_options.name = "navint-planner";
        participant_options.profiles_file = profiles;
        navint::dds::Participant participant(participant_options);
        navint::planner::PlannerService service(participant, std::move(set), options);
        service.start();
        spdlog::info("navint-planner: networks from {}, on DDS domain {}; Ctrl-C stops", dir.string(),
                     participant.domain_id());
        while (!navint::app::wait_for_shutdown(std::chrono::seconds(1))) {
        }
        service.stop();
        const auto s = service.stats();
        spdlog::info(
            "navint-planner: {} intent samples, {} frames processed ({} incomplete, {} dropped, {} before the "
            "ships' list), {} bad, {} bad views, {} alerts, {} copies of the ships' list ignored",
            s.intent_samples, s.frames_processed, s.frames_incomplete, s.frames_dropped, s.frames_before_agents,
            s.bad_samples, s.bad_views, s.alerts, s.agent_lists_repeated);
        if (s.frames_processed > 0) {
            const double per_frame_ms = 1000.0 / static_cast<double>(s.frames_processed);
            spdlog::info("navint-planner: per frame processed: inputs {:.3f} ms, step {:.3f} ms, publish {:.3f} ms",
                         s.inputs_s * per_frame_ms, s.step_s * per_frame_ms, s.publish_s * per_frame_ms);
            const auto& p = s.step_parts;
            spdlog::info(
                "navint-planner: the step per frame: intentions {:.3f} ms, hiding {:.3f} ms, groups {:.3f} ms, "
                "networks {:.3f} ms on {} threads{}",
                p.intentions_s * per_frame_ms, p.hiding_s * per_frame_ms, p.groups_s * per_frame_ms,
                p.networks_s * per_frame_ms, p.networks_threads,
                p.groups_beside_networks ? navint::planner::PlannerStepTimes::kGroupsBesideNote : "");
            spdlog::info(
                "navint-planner: the follow groups per frame: {:.1f} follows, {:.1f} groups formed or broken up",
                static_cast<double>(p.follows) / static_cast<double>(s.frames_processed),
                static_cast<double>(p.group_events) / static_cast<double>(s.frames_processed));
        }
        return 0;
    });
}
