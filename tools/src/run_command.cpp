// `navint run` and `navint demo`: every service in one process on NAVINT_DOMAIN, with a live
// summary line read back over DDS (so what it shows is what other hosts would see).

#include "commands.hpp"
#include "run_report.hpp"

#include "navint/common/app.hpp"
#include "navint/common/error.hpp"
#include "navint/common/logging.hpp"
#include "navint/common/scenario.hpp"
#include "navint/controller/controller_service.hpp"
#include "navint/dds/participant.hpp"
#include "navint/planner/planner_service.hpp"
#include "navint/recognizer/recognizer_service.hpp"
#include "navint/simulator/simulator_service.hpp"
#include "navint/visibility/visibility_service.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>
#include <set>

namespace navint::tools {

namespace {

struct RunOptions {
    std::string scenario;
    std::string mode = "realtime";
    double time_scale = 1.0;
    std::optional<double> duration_s;
    std::string save;
    std::string profiles;
    std::string policy;
    std::string models;
    std::string backend = "auto";
    bool no_recognizer = false;
    bool no_visibility = false;
    bool no_planner = false;
    std::string networks;
    std::string log_level;
    bool quiet_alerts = false;
    std::string report;
    std::vector<double> report_at;
    std::string secure;
};

const char* alert_kind_name(msg::AlertKind k) {
    switch (k) {
        case msg::ALERT_RESTRICTED_ZONE:
            return "restricted zone (100 m)";
        case msg::ALERT_WAKE_ZONE:
            return "wake zone (500 m)";
        case msg::ALERT_COLLISION:
            return "collision";
        case msg::ALERT_AGROUND:
            return "aground";
        case msg::ALERT_GROUP_FORMED:
            return "group formed";
        case msg::ALERT_GROUP_BROKEN:
            return "group broken";
        case msg::ALERT_HIDING:
            return "hiding";
        case msg::ALERT_PLAN_DETECTED:
            return "plan detected";
    }
    return "alert";
}

/// Watches the system's topics like any other participant would.
class Monitor {
public:
    /// `recorder`, when given, gets every sample the monitor hears (for --report).
    Monitor(dds::Participant& p, RunRecorder* recorder)
        : recorder_(recorder),
          state_reader_(p.reader(dds::topics::world_state, [this](const msg::WorldState& s) { on_state(s); })),
          alert_reader_(p.reader(dds::topics::alerts, [this](const msg::Alert& a) { on_alert(a); })),
          agents_reader_(p.reader(dds::topics::world_agents, [this](const msg::AgentInfoList& l) { on_agents(l); })),
          truth_reader_(p.reader(dds::topics::truth_labels, [this](const msg::GroundTruth& t) { on_truth(t); })),
          intent_reader_(p.reader(dds::topics::intent_low, [this](const msg::LowLevelIntents& i) { on_intents(i); })),
          high_reader_(p.reader(dds::topics::intent_high, [this](const msg::HighLevelIntents& h) { on_high(h); })) {}

    struct Snapshot {
        std::uint64_t frame = 0;
        double sim_time_s = 0.0;
        std::size_t agents = 0;
        std::size_t moving = 0;
        std::size_t aground = 0;
        std::uint64_t frames_received = 0;
        std::uint64_t alerts_active = 0;
        std::size_t pairs_recognized = 0;
        std::optional<double> max_threat;  // over the naval vessels, from navint/intent/high
        std::size_t plans_detected = 0;
    };

    Snapshot snapshot() {
        std::lock_guard lock(mutex_);
        return latest_;
    }
    std::deque<std::string> take_alert_lines() {
        std::lock_guard lock(mutex_);
        return std::exchange(alert_lines_, {});
    }
    std::map<std::string, std::uint64_t> alerts_by_kind() {
        std::lock_guard lock(mutex_);
        return by_kind_;
    }

private:
    void on_state(const msg::WorldState& s) {
        if (recorder_ != nullptr) recorder_->on_state(s);
        std::size_t moving = 0;
        std::size_t aground = 0;
        for (const auto& a : s.agents()) {
            if (a.speed_mps() > 0.1) ++moving;
            if (a.aground()) ++aground;
        }
        std::lock_guard lock(mutex_);
        latest_.frame = s.frame();
        latest_.sim_time_s = s.sim_time_s();
        latest_.agents = s.agents().size();
        latest_.moving = moving;
        latest_.aground = aground;
        ++latest_.frames_received;
    }
    void on_alert(const msg::Alert& a) {
        if (recorder_ != nullptr) recorder_->on_alert(a);
        std::lock_guard lock(mutex_);
        if (!a.active()) return;
        ++latest_.alerts_active;
        ++by_kind_[alert_kind_name(a.kind())];
        alert_lines_.push_back(
            fmt::format("  ALERT t={:7.1f}s  {:<24} {}", a.sim_time_s(), alert_kind_name(a.kind()), a.text()));
    }

    void on_high(const msg::HighLevelIntents& h) {
        if (recorder_ != nullptr) recorder_->on_high(h);
        double threat = 0.0;
        for (const auto& t : h.threats()) threat = std::max(threat, static_cast<double>(t.level()));
        std::lock_guard lock(mutex_);
        latest_.max_threat = threat;
        latest_.plans_detected = h.plans().size();
    }

    void on_agents(const msg::AgentInfoList& list) {
        std::lock_guard lock(mutex_);
        for (const auto& a : list.agents()) {
            names_[a.id()] = a.name();
            if (a.agent_class() == msg::AGENT_NAVY) navy_.insert(a.id());
        }
    }
    static const char* intention_name(msg::Intention i) {
        switch (i) {
            case msg::INTENT_APPROACH:
                return "approach";
            case msg::INTENT_PASS:
                return "pass";
            case msg::INTENT_OVERTAKE:
                return "overtake";
            case msg::INTENT_FOLLOW:
                return "follow";
            case msg::INTENT_INTERCEPT:
                return "intercept";
            default:
                return "none";
        }
    }
    /// Prints when an approach or intercept toward a naval vessel has been recognized steadily (what a
    /// watch officer would want called out); the full picture is on navint/intent/low.
    void on_intents(const msg::LowLevelIntents& intents) {
        if (recorder_ != nullptr) recorder_->on_intents(intents);
        std::lock_guard lock(mutex_);
        latest_.pairs_recognized = intents.pairs().size();
        std::map<std::pair<std::uint32_t, std::uint32_t>, msg::Intention> now;
        for (const auto& p : intents.pairs()) {
            const bool hostile = p.intention() == msg::INTENT_APPROACH || p.intention() == msg::INTENT_INTERCEPT;
            if (hostile && navy_.contains(p.target()) && !navy_.contains(p.actor()) && p.confidence() >= 0.9F) {
                now[{p.actor(), p.target()}] = p.intention();
            }
        }
        // Called out once it has held for kSteadySteps symbol steps in a row.
        constexpr int kSteadySteps = 5;
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<msg::Intention, int>> streaks;
        for (const auto& [pair, intention] : now) {
            const auto it = streaks_.find(pair);
            const int run = it != streaks_.end() && it->second.first == intention ? it->second.second + 1 : 1;
            streaks[pair] = {intention, run};
            if (run == kSteadySteps) {
                alert_lines_.push_back(fmt::format("  SEEN  t={:7.1f}s  {} {} {}", intents.sim_time_s(),
                                                   name(pair.first), intention_name(intention), name(pair.second)));
            }
        }
        streaks_ = std::move(streaks);
    }
    std::string name(std::uint32_t id) const {
        const auto it = names_.find(id);
        return it == names_.end() ? std::to_string(id) : "'" + it->second + "' (" + std::to_string(id) + ")";
    }
    void on_truth(const msg::GroundTruth& truth) {
        std::lock_guard lock(mutex_);
        const auto& labels = truth.labels();
        for (std::size_t i = 0; i < labels.size(); ++i) {
            const auto& l = labels[i];
            const bool known = i < truth_seen_.size();
            const bool was_open = known && truth_seen_[i];
            if (!known) {
                truth_seen_.push_back(l.open());
                const std::string toward = l.target() != 0 ? " toward " + name(l.target()) : "";
                alert_lines_.push_back(fmt::format("  TRUTH t={:7.1f}s  {} begins {}{}", l.start_sim_time_s(),
                                                   name(l.actor()), l.intention(), toward));
            }
            if ((was_open || !known) && !l.open()) {
                truth_seen_[i] = false;
                alert_lines_.push_back(
                    fmt::format("  TRUTH t={:7.1f}s  {} ends {}", l.end_sim_time_s(), name(l.actor()), l.intention()));
            }
        }
    }

    RunRecorder* const recorder_;
    std::mutex mutex_;
    std::map<std::uint32_t, std::string> names_;
    std::set<std::uint32_t> navy_;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<msg::Intention, int>> streaks_;
    std::vector<bool> truth_seen_;  // per label index: still open when last seen
    Snapshot latest_;
    std::deque<std::string> alert_lines_;
    std::map<std::string, std::uint64_t> by_kind_;
    dds::Reader<msg::WorldState> state_reader_;
    dds::Reader<msg::Alert> alert_reader_;
    dds::Reader<msg::AgentInfoList> agents_reader_;
    dds::Reader<msg::GroundTruth> truth_reader_;
    dds::Reader<msg::LowLevelIntents> intent_reader_;
    dds::Reader<msg::HighLevelIntents> high_reader_;
};

int run_system(const RunOptions& o) {
    logging::setup(o.log_level);
    app::install_signal_handlers();
    Scenario scenario = load_scenario(o.scenario);
    sim::SimulatorOptions sim_options;
    sim_options.mode = sim::pacing_mode_from_string(o.mode);
    sim_options.time_scale = o.time_scale;
    sim_options.duration_s = o.duration_s;
    if (!o.save.empty()) sim_options.save_path = o.save;
    const std::optional<double> duration = o.duration_s                ? o.duration_s
                                           : scenario.duration_s > 0.0 ? std::optional(scenario.duration_s)
                                                                       : std::nullopt;

    dds::ParticipantOptions participant_options;
    participant_options.name = "navint-run";
    participant_options.profiles_file = o.profiles;
    if (!o.secure.empty()) participant_options.security_dir = o.secure;
    dds::Participant participant(participant_options);
    std::optional<RunRecorder> recorder;
    if (!o.report.empty()) {
        // Fail before the run, not after it, when the report cannot be written.
        if (!std::ofstream(o.report, std::ios::app)) throw FileError(o.report, "", "cannot open for writing");
        recorder.emplace(scenario, o.report_at);
    }
    Monitor monitor(participant, recorder ? &*recorder : nullptr);
    // The controller first, and the simulator waits for it and the monitor, so behaviours steer from
    // frame 0 and the monitor sees every frame.
    controller::ControllerOptions controller_options;
    if (!o.policy.empty()) controller_options.policy = controller::load_policy(o.policy);
    controller::ControllerService controller(participant, scenario, controller_options);
    std::optional<recognizer::RecognizerService> recognizer;
    if (!o.no_recognizer) {
        recognizer::RecognizerOptions recognizer_options;
        recognizer_options.backend = o.backend;
        const std::filesystem::path models =
            o.models.empty() ? scenarios_dir() / "models" / "default.json" : std::filesystem::path(o.models);
        recognizer.emplace(participant, load_model_set(models), recognizer_options);
        recognizer->start();
    }
    std::optional<visibility::VisibilityService> visibility;
    if (!o.no_visibility) {
        visibility.emplace(participant);
        visibility->start();
    }
    std::optional<planner::PlannerService> planner;
    const planner::NetworkSet networks =
        planner::load_networks(o.networks.empty() ? scenarios_dir() / "networks" : std::filesystem::path(o.networks));
    if (!o.no_planner && recognizer) {
        planner.emplace(participant, networks);
        planner->start();
    }
    controller.start();
    sim_options.wait_for_state_readers = 2 + (o.no_recognizer ? 0 : 1) + (o.no_visibility ? 0 : 1);
    sim_options.wait_for_command_writers = 1;
    // Lock-step: the controller, and each recognizing service that runs.
    sim_options.lockstep_services = 1 + (recognizer ? 1 : 0) + (visibility ? 1 : 0) + (planner ? 1 : 0);
    sim::SimulatorService simulator(participant, std::move(scenario), sim_options);
    if (!controller.wait_for_simulator(std::chrono::seconds(10))) {
        spdlog::warn("navint run: the controller did not match the simulator within 10 s; behaviours may start late");
    }
    simulator.start();
    spdlog::info(
        "navint run: services up on DDS domain {} (watch from another terminal with the same NAVINT_DOMAIN); "
        "Ctrl-C stops",
        participant.domain_id());

    app::StatusLine status;
    const auto started = std::chrono::steady_clock::now();
    auto last_wall = std::chrono::steady_clock::now();
    std::uint64_t last_frames = 0;
    double fps = 0.0;
    auto draw = [&] {
        for (const std::string& line : monitor.take_alert_lines()) {
            if (!o.quiet_alerts) status.print_above(line);
        }
        const auto snap = monitor.snapshot();
        const auto now = std::chrono::steady_clock::now();
        const double wall = std::chrono::duration<double>(now - last_wall).count();
        if (wall >= 1.0) {
            fps = static_cast<double>(snap.frames_received - last_frames) / wall;
            last_frames = snap.frames_received;
            last_wall = now;
        } else if (last_frames == 0 && wall > 0.0) {
            fps = static_cast<double>(snap.frames_received) / wall;  // within the first second: the rate so far
        }
        std::string text =
            fmt::format("t={:7.1f}s  frame {:>7}  {:6.1f} fps  agents {:>4} ({} moving, {} aground)  alerts {}",
                        snap.sim_time_s, snap.frame, fps, snap.agents, snap.moving, snap.aground, snap.alerts_active);
        if (snap.max_threat) text += fmt::format("  threat {:.1f}  plans {}", *snap.max_threat, snap.plans_detected);
        status.update(text, duration ? std::optional(snap.sim_time_s / *duration) : std::nullopt);
    };
    while (!app::shutdown_requested() && !simulator.finished()) {
        app::wait_for_shutdown(std::chrono::milliseconds(100));
        draw();
    }
    simulator.stop();
    controller.stop();
    std::optional<planner::PlannerStats> planner_stats;
    if (planner) {
        planner->stop();
        planner_stats = planner->stats();
    }
    std::optional<visibility::VisibilityStats> visibility_stats;
    if (visibility) {
        visibility->stop();
        visibility_stats = visibility->stats();
    }
    std::optional<recognizer::RecognizerStats> recognizer_stats;
    if (recognizer) {
        recognizer->stop();
        recognizer_stats = recognizer->stats();
    }
    draw();
    status.finish();
    const auto stats = simulator.stats();
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::fprintf(stderr,
                 "navint run: %llu frames, %.1f s simulated in %.1f s wall (%.0f frames/s), %llu alerts raised (%llu "
                 "commands applied, %llu rejected)\n",
                 static_cast<unsigned long long>(stats.frames), stats.sim_time_s, wall_s,
                 static_cast<double>(stats.frames) / std::max(wall_s, 1e-9),
                 static_cast<unsigned long long>(monitor.snapshot().alerts_active),
                 static_cast<unsigned long long>(stats.commands_applied),
                 static_cast<unsigned long long>(stats.commands_rejected));
    if (sim_options.mode == sim::PacingMode::lockstep) {
        std::fprintf(stderr, "  lockstep: %llu frames stepped without a service after a timeout\n",
                     static_cast<unsigned long long>(stats.lockstep_releases));
    }
    if (recognizer_stats) {
        std::fprintf(stderr,
                     "  recognizer: %llu frames processed, %llu skipped (newest first), %llu symbol steps (%llu "
                     "from local views)\n",
                     static_cast<unsigned long long>(recognizer_stats->frames_processed),
                     static_cast<unsigned long long>(recognizer_stats->frames_dropped),
                     static_cast<unsigned long long>(recognizer_stats->symbol_steps),
                     static_cast<unsigned long long>(recognizer_stats->steps_with_views));
    }
    if (planner_stats) {
        std::fprintf(stderr,
                     "  planner: %llu recognition frames through the networks (%llu incomplete, %llu skipped), "
                     "%llu bad samples dropped, %llu alerts\n",
                     static_cast<unsigned long long>(planner_stats->frames_processed),
                     static_cast<unsigned long long>(planner_stats->frames_incomplete),
                     static_cast<unsigned long long>(planner_stats->frames_dropped),
                     static_cast<unsigned long long>(planner_stats->bad_samples),
                     static_cast<unsigned long long>(planner_stats->alerts));
    }
    if (visibility_stats) {
        std::fprintf(stderr, "  visibility: %llu frames processed, %llu skipped (newest first)\n",
                     static_cast<unsigned long long>(visibility_stats->frames_processed),
                     static_cast<unsigned long long>(visibility_stats->frames_dropped));
    }
    for (const auto& [kind, count] : monitor.alerts_by_kind()) {
        std::fprintf(stderr, "  %-26s %llu\n", kind.c_str(), static_cast<unsigned long long>(count));
    }
    if (recorder) {
        recorder->write(o.report, networks);
        std::fprintf(stderr, "navint run: wrote %s\n", o.report.c_str());
    }
    return 0;
}

void add_common_run_options(CLI::App& cmd, RunOptions& o) {
    cmd.add_option("--mode", o.mode,
                   "realtime (wall-clock paced), fast (as fast as possible) or lockstep (each frame once every "
                   "service has finished the one before: the same intentions every run, and as navint eval's)")
        ->check(CLI::IsMember({"realtime", "fast", "lockstep"}))
        ->capture_default_str();
    cmd.add_option("--time-scale", o.time_scale, "realtime mode: simulated seconds per wall second")
        ->check(navint::cli::positive)
        ->capture_default_str();
    cmd.add_option("--save", o.save, "when stopping, save the world as a scenario file here");
    navint::cli::add_profiles_option(cmd, o.profiles);
    cmd.add_option("--policy", o.policy, "controller reaction policy file, e.g. scenarios/policies/evade.json");
    cmd.add_option("--models", o.models, "recognizer model file (default: scenarios/models/default.json)");
    cmd.add_option("--backend", o.backend, "recognizer backend: cpu, serial, cuda or auto")
        ->check(CLI::IsMember({"cpu", "serial", "cuda", "auto"}))
        ->capture_default_str();
    cmd.add_flag("--no-recognizer", o.no_recognizer, "run without the low-level recognizer");
    cmd.add_flag("--no-visibility", o.no_visibility,
                 "run without the visibility service (recognition from global knowledge)");
    cmd.add_flag("--no-planner", o.no_planner, "run without the plan recognizer (plans, threat levels)");
    cmd.add_option("--networks", o.networks, "planner's activation networks (default: scenarios/networks)");
    cmd.add_flag("--quiet-alerts", o.quiet_alerts, "count alerts without printing each one");
    navint::cli::add_log_level_option(cmd, o.log_level);
    cmd.add_option("--secure", o.secure,
                   "DDS-Security on (authentication, access control, encryption) with the files "
                   "deploy/security/make_certs.sh made here (role 'run'; default: $NAVINT_SECURITY_DIR, else off)")
        ->check(CLI::ExistingDirectory);
    cmd.add_option("--report", o.report,
                   "at the end, write one self-contained HTML report here: maps, intentions per pair against the "
                   "truth, activation and threat, the evaluation tables");
    cmd.add_option("--report-at", o.report_at,
                   "simulated times (s) to draw the report's map at (default: a quarter, half and three quarters "
                   "of the scenario; plans' first detections and the end are always drawn)")
        ->delimiter(',')
        ->check(navint::cli::non_negative);
}

}  // namespace

std::filesystem::path scenarios_dir() { return app::scenarios_dir(NAVINT_SOURCE_SCENARIOS_DIR); }

void add_run_commands(CLI::App& app) {
    auto options = std::make_shared<RunOptions>();
    auto* run = app.add_subcommand("run", "run the whole system on a scenario, in one process");
    run->add_option("scenario", options->scenario, "scenario file (JSON)")->required();
    run->add_option("--duration", options->duration_s,
                    "stop after this many simulated seconds (default: the scenario's)")
        ->check(navint::cli::non_negative);
    add_common_run_options(*run, *options);
    run->callback(
        [options] { command_result() = app::guarded_main("navint run", [&] { return run_system(*options); }); });

    auto demo_options = std::make_shared<RunOptions>();
    demo_options->duration_s = 60.0;
    auto* demo = app.add_subcommand("demo", "run the default scenario (scenarios/harbour.json) in real time");
    demo->add_option("--duration", demo_options->duration_s, "simulated seconds to run")
        ->check(navint::cli::non_negative)
        ->capture_default_str();
    add_common_run_options(*demo, *demo_options);
    demo->callback([demo_options] {
        demo_options->scenario = (scenarios_dir() / "harbour.json").string();
        command_result() = app::guarded_main("navint demo", [&] { return run_system(*demo_options); });
    });
}

}  // namespace navint::tools
