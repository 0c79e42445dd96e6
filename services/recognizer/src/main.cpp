// navint-recognizer: low-level intent recognition of every ordered pair of ships, from
// navint/world/state to navint/intent/low. Domain from NAVINT_DOMAIN.

#include "navint/common/app.hpp"
#include "navint/common/logging.hpp"
#include "navint/common/model.hpp"
#include "navint/dds/participant.hpp"
#include "navint/kernels/recognizer.hpp"
#include "navint/recognizer/recognizer_service.hpp"

#include "navint/common/cli.hpp"

int main(int argc, char** argv) {
    CLI::App cli{
        "navint-recognizer: recognizes approach, pass, overtake, follow and intercept between every pair of ships"};
    std::string models_path;
    navint::recognizer::RecognizerOptions options;
    std::string profiles;
    std::string log_level;
    cli.add_option("--models", models_path,
                   "model file (navint train writes one; default: $NAVINT_SCENARIOS/models/default.json, else the "
                   "source tree's)");
    cli.add_option("--backend", options.backend, "cpu, serial (the thesis's baseline), cuda, or auto")
        ->check(CLI::IsMember({"cpu", "serial", "cuda", "auto"}))
        ->capture_default_str();
    cli.add_flag("--log-likelihoods", options.log_likelihoods, "publish every model's log-likelihood per pair");
    cli.add_flag("!--only-recognized", options.only_recognized, "also publish pairs with no intention");
    int threads = 0;
    cli.add_option("--threads", threads, "threads of the cpu backend (0: one per core)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    std::string shard;
    cli.add_option("--shard", shard,
                   "K/N: recognize only the pairs whose actor's id is K modulo N (N recognizers, one per GPU or "
                   "host, share the work; the planner merges them)");
    navint::cli::add_service_options(cli, profiles, log_level);
    NAVINT_PARSE(cli, argc, argv);

    return navint::app::guarded_main("navint-recognizer", [&] {
        navint::logging::setup(log_level);
        navint::app::install_signal_handlers();
        if (!shard.empty()) std::tie(options.shard_index, options.shard_count) = navint::recognizer::parse_shard(shard);
        navint::kernels::set_cpu_threads(threads);
        if (models_path.empty())
            models_path =
                (navint::app::scenarios_dir(NAVINT_SOURCE_SCENARIOS_DIR) / "models" / "default.json").string();
        navint::ModelSet models = navint::load_model_set(models_path);
        navint::dds::ParticipantOptions participant_options;
        participant_options.name = "navint-recognizer";
        participant_options.profiles_file = profiles;
        navint::dds::Participant participant(participant_options);
        navint::recognizer::RecognizerService recognizer(participant, std::move(models), options);
        recognizer.start();
        spdlog::info("navint-recognizer: on DDS domain {}; Ctrl-C stops", participant.domain_id());
        while (!navint::app::wait_for_shutdown(std::chrono::seconds(1))) {
        }
        recognizer.stop();
        const auto s = recognizer.stats();
        spdlog::info(
            "navint-recognizer: {} frames received, {} processed, {} dropped, {} bad, {} failed, {} symbol steps "
            "({} from local views), {} bad views",
            s.frames_received, s.frames_processed, s.frames_dropped, s.bad_samples, s.frames_failed, s.symbol_steps,
            s.steps_with_views, s.bad_views);
        if (s.symbol_steps > 0) {
            spdlog::info(
                "navint-recognizer: per symbol step: first {:.1f} ms, mean {:.2f} ms, slowest after it {:.1f} ms",
                s.first_step_ms, s.step_ms_total / static_cast<double>(s.symbol_steps), s.slowest_step_ms);
        }
        return 0;
    });
}
