#include "navint/simulator/simulator_service.hpp"

#include "navint/common/error.hpp"
#include "navint/dds/lockstep.hpp"
#include "navint/dds/participant.hpp"
#include "navint/simulator/ais_world.hpp"
#include "navint/simulator/world.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>

namespace navint::sim {

namespace {

msg::AgentClass to_msg(AgentClass c) {
    switch (c) {
        case AgentClass::unknown:
            return msg::AGENT_UNKNOWN;
        case AgentClass::navy:
            return msg::AGENT_NAVY;
        case AgentClass::merchant:
            return msg::AGENT_MERCHANT;
        case AgentClass::tanker:
            return msg::AGENT_TANKER;
        case AgentClass::passenger:
            return msg::AGENT_PASSENGER;
        case AgentClass::fishing:
            return msg::AGENT_FISHING;
        case AgentClass::small_boat:
            return msg::AGENT_SMALL_BOAT;
        case AgentClass::tug:
            return msg::AGENT_TUG;
        case AgentClass::pleasure:
            return msg::AGENT_PLEASURE;
    }
    return msg::AGENT_UNKNOWN;
}

msg::AlertKind to_msg(EventKind k) {
    switch (k) {
        case EventKind::restricted_zone:
            return msg::ALERT_RESTRICTED_ZONE;
        case EventKind::wake_zone:
            return msg::ALERT_WAKE_ZONE;
        case EventKind::collision:
            return msg::ALERT_COLLISION;
        case EventKind::aground:
            return msg::ALERT_AGROUND;
    }
    return msg::ALERT_COLLISION;
}

msg::Vec2 to_msg(Vec2 p) {
    msg::Vec2 m;
    m.x_m(p.x_m);
    m.y_m(p.y_m);
    return m;
}

msg::WorldMap make_map(const Scenario& s) {
    msg::WorldMap map;
    map.scenario(s.name);
    map.bounds_min(to_msg(s.bounds_min));
    map.bounds_max(to_msg(s.bounds_max));
    for (const LandMass& l : s.land) {
        msg::LandMass land;
        land.name(l.name);
        for (Vec2 p : l.outline) land.outline().push_back(to_msg(p));
        map.land().push_back(std::move(land));
    }
    return map;
}

msg::AgentInfoList make_agents(const Scenario& s, const std::vector<AgentSpec>& agents) {
    msg::AgentInfoList list;
    list.scenario(s.name);
    for (const AgentSpec& a : agents) {
        msg::AgentInfo info;
        info.id(a.id);
        info.name(a.name);
        info.agent_class(to_msg(a.agent_class));
        info.length_m(a.length_m);
        info.beam_m(a.beam_m);
        info.max_speed_mps(a.max_speed_mps);
        info.max_accel_mps2(a.max_accel_mps2);
        info.max_turn_rate_radps(deg_to_rad(a.max_turn_rate_deg_s));
        list.agents().push_back(std::move(info));
    }
    return list;
}

std::string describe(const Event& e, const Scenario& s) {
    auto name = [&s](std::uint32_t id) {
        const AgentSpec* a = s.find_agent(id);
        return a != nullptr ? "'" + a->name + "' (" + std::to_string(id) + ")" : std::to_string(id);
    };
    const char* verb = e.active ? "" : "cleared: ";
    switch (e.kind) {
        case EventKind::restricted_zone:
            return fmt::format("{}{} within {:.0f} m of naval vessel {}", verb, name(e.subject), e.distance_m,
                               name(e.other));
        case EventKind::wake_zone:
            return fmt::format("{}{} at {:.1f} m/s within {:.0f} m of naval vessel {}", verb, name(e.subject),
                               e.speed_mps, e.distance_m, name(e.other));
        case EventKind::collision:
            return fmt::format("{}collision between {} and {}", verb, name(e.subject), name(e.other));
        case EventKind::aground:
            return fmt::format("{}{} ran aground", verb, name(e.subject));
    }
    return "alert";
}

}  // namespace

PacingMode pacing_mode_from_string(std::string_view name) {
    if (name == "realtime") return PacingMode::realtime;
    if (name == "fast") return PacingMode::fast;
    if (name == "lockstep") return PacingMode::lockstep;
    throw ConfigError("unknown mode '" + std::string(name) + "' (expected realtime, fast or lockstep)");
}

const char* to_string(PacingMode mode) {
    switch (mode) {
        case PacingMode::realtime:
            return "realtime";
        case PacingMode::fast:
            return "fast";
        case PacingMode::lockstep:
            return "lockstep";
    }
    return "realtime";
}

struct SimulatorService::Impl {
    std::optional<AisWorld> ais;  // a scenario replaying AIS: the ships come from it, the World has none
    World world;
    SimulatorOptions options;
    dds::Writer<msg::WorldMap> map_writer;
    dds::Writer<msg::AgentInfoList> agents_writer;
    msg::WorldMap map_sample;  // as written at the start, written again (republish_world_s)
    msg::AgentInfoList agents_sample;
    dds::Writer<msg::WorldState> state_writer;
    dds::Writer<msg::Alert> alert_writer;
    std::optional<dds::Reader<msg::Command>> command_reader;

    mutable std::mutex stats_mutex;
    SimulatorStats stats;
    std::atomic<bool> stop_requested{false};
    std::atomic<bool> finished{false};
    std::atomic<std::uint64_t> commands_applied{0};
    std::atomic<std::uint64_t> commands_rejected{0};
    std::atomic<std::uint64_t> commands_missed{0};
    struct CommandSequence {
        std::uint64_t last = 0;
        std::set<std::uint64_t> missing;
    };
    std::mutex command_mutex;  // command_sources: written on Fast DDS's thread, read by the barrier
    std::map<std::string, CommandSequence> command_sources;
    bool missing_reported = false;             // report_missing_commands has run (under command_mutex)
    std::optional<dds::FrameBarrier> barrier;  // lock-step only
    std::thread thread;
    bool started = false;
    bool saved = false;
    msg::WorldState state_msg;  // reused every frame: no allocation once warm
    msg::Alert alert_msg;
    std::uint64_t alert_sequence = 0;

    Impl(dds::Participant& p, Scenario scenario, SimulatorOptions opts)
        : ais(scenario.ais ? std::optional<AisWorld>(std::in_place, scenario) : std::nullopt),
          world(std::move(scenario)),
          options(std::move(opts)),
          map_writer(p.writer(dds::topics::world_map)),
          agents_writer(p.writer(dds::topics::world_agents)),
          state_writer(p.writer(dds::topics::world_state)),
          alert_writer(p.writer(dds::topics::alerts)) {
        if (!options.duration_s && world.scenario().duration_s > 0.0) options.duration_s = world.scenario().duration_s;
        if (!options.duration_s && ais) options.duration_s = ais->duration_s();
        if (ais) {
            const auto& read = ais->read_stats();
            spdlog::info(
                "simulator: replaying AIS from {}: {} reports of {} vessels, {} bad rows skipped, {} outliers dropped",
                world.scenario().ais->path.string(), read.reports, ais->agents().size(), read.bad,
                ais->tracks().outliers());
            for (const std::string& e : read.first_errors) spdlog::warn("simulator: {}", e);
        }
        if (options.mode == PacingMode::lockstep) {
            dds::BarrierOptions b;
            b.services = options.lockstep_services;
            b.join_timeout_s = options.match_timeout_s;
            b.timeout_s = options.lockstep_timeout_s;
            barrier.emplace(p, b, [this](const std::string& source, std::uint64_t sequence) {
                return commands_arrived(source, sequence);
            });
        }
        command_reader.emplace(
            p.reader(dds::topics::control_commands, [this](const msg::Command& c) { on_command(c); }));
    }

    /// Every command of `source` up to `sequence` has arrived (and so is queued for the next step).
    bool commands_arrived(const std::string& source, std::uint64_t sequence) {
        std::lock_guard lock(command_mutex);
        const auto it = command_sources.find(source);
        return it != command_sources.end() && it->second.last >= sequence &&
               (it->second.missing.empty() || *it->second.missing.begin() > sequence);
    }

    void on_command(const msg::Command& c) {
        count_sequence(c);
        apply(c);
        if (barrier) barrier->notify();
    }

    void count_sequence(const msg::Command& c) {
        // Sequence numbers of one source that have not arrived: lost, or replaced in the writer's
        // history before they were delivered (those sent before the writer matched are not counted).
        // One writer delivers in order; writers sharing a source name may interleave: a late one fills its gap.
        std::lock_guard lock(command_mutex);
        auto [it, first] = command_sources.try_emplace(c.source());
        CommandSequence& seq = it->second;
        const std::uint64_t n = c.sequence_number();
        if (first) {
            seq.last = n;
        } else if (n > seq.last) {
            for (std::uint64_t k = seq.last + 1; k < n && seq.missing.size() < 100000; ++k) {
                seq.missing.insert(k);
                ++commands_missed;
            }
            seq.last = n;
        } else if (seq.missing.erase(n) > 0) {
            --commands_missed;
        }
    }

    /// Once, at the stop: which sequence numbers never arrived, so a loss can be told from one in flight.
    void report_missing_commands() {
        std::lock_guard lock(command_mutex);
        if (missing_reported) return;
        missing_reported = true;
        for (const auto& [source, seq] : command_sources) {
            if (seq.missing.empty()) continue;
            std::string first;
            int n = 0;
            for (std::uint64_t k : seq.missing) {
                if (n++ == 8) break;
                first += fmt::format("{}{}", first.empty() ? "" : ", ", k);
            }
            spdlog::warn("simulator: {} command(s) of '{}' never arrived (sequence numbers {}{}; last arrived {})",
                         seq.missing.size(), source, first, seq.missing.size() > 8 ? ", ..." : "", seq.last);
        }
    }

    void apply(const msg::Command& c) {
        Command cmd;
        for (const auto& w : c.waypoints()) cmd.waypoints.push_back({w.x_m(), w.y_m()});
        cmd.loop = c.loop();
        if (c.has_heading()) cmd.heading_rad = c.heading_rad();
        if (c.has_speed()) cmd.speed_mps = c.speed_mps();
        if (world.command(c.agent(), cmd)) {
            ++commands_applied;
        } else {
            const auto rejected = ++commands_rejected;
            // Bad input from the network is dropped and counted, with a warning that cannot flood the log.
            if ((rejected & (rejected - 1)) == 0) {
                spdlog::warn(
                    "simulator: dropped command #{} for agent {} from '{}' (unknown agent or non-finite value)",
                    rejected, c.agent(), c.source());
            }
        }
    }

    std::uint64_t frame() const { return ais ? ais->frame() : world.frame(); }
    double sim_time_s() const { return ais ? ais->sim_time_s() : world.sim_time_s(); }
    const std::vector<AgentSpec>& agents() const { return ais ? ais->agents() : world.scenario().agents; }

    void publish_state() {
        state_msg.frame(frame());
        state_msg.sim_time_s(sim_time_s());
        state_msg.lockstep(barrier.has_value());
        if (ais) {
            fill_ais_agents();
        } else {
            fill_agents();
        }
        state_writer.write(state_msg);
    }

    void fill_agents() {
        const auto states = world.states();
        const auto& agents = world.scenario().agents;
        auto& out = state_msg.agents();
        out.resize(states.size());
        for (std::size_t i = 0; i < states.size(); ++i) {
            const AgentState& s = states[i];
            out[i].id(agents[i].id);
            out[i].x_m(s.position.x_m);
            out[i].y_m(s.position.y_m);
            out[i].heading_rad(s.heading_rad);
            out[i].speed_mps(s.speed_mps);
            out[i].turn_rate_radps(s.turn_rate_radps);
            out[i].aground(s.aground);
        }
    }

    /// The vessels reporting now; heading and speed over ground as they reported them.
    void fill_ais_agents() {
        auto& out = state_msg.agents();
        out.resize(ais->present().size());
        for (std::size_t i = 0; i < out.size(); ++i) {
            const ais::Sample& v = ais->present()[i];
            out[i].id(v.mmsi);
            out[i].x_m(v.position.x_m);
            out[i].y_m(v.position.y_m);
            out[i].heading_rad(v.heading_rad);
            out[i].speed_mps(v.speed_mps);
            out[i].turn_rate_radps(0.0);
            out[i].aground(false);
        }
    }

    void publish_events() {
        for (const Event& e : world.events()) {
            alert_msg.sequence_number(++alert_sequence);
            alert_msg.frame(world.frame());
            alert_msg.sim_time_s(world.sim_time_s());
            alert_msg.kind(to_msg(e.kind));
            alert_msg.active(e.active);
            alert_msg.subject(e.subject);
            alert_msg.other(e.other);
            alert_msg.distance_m(e.distance_m);
            alert_msg.speed_mps(e.speed_mps);
            alert_msg.text(describe(e, world.scenario()));
            alert_writer.write(alert_msg);
            spdlog::debug("alert: {}", alert_msg.text());
        }
    }

    bool limit_reached() const {
        if (options.max_frames && frame() >= *options.max_frames) return true;
        // Compare in frames so that a duration that is a multiple of the step ends exactly there.
        if (options.duration_s &&
            static_cast<double>(frame()) >= std::round(*options.duration_s / world.time_step_s())) {
            return true;
        }
        return false;
    }

    std::chrono::milliseconds match_timeout() const {
        return std::chrono::milliseconds(static_cast<std::int64_t>(options.match_timeout_s * 1000.0));
    }

    void wait_for_peers() {
        const auto timeout = match_timeout();
        if (options.wait_for_state_readers > 0 &&
            !state_writer.wait_for_matched(options.wait_for_state_readers, timeout)) {
            spdlog::warn("simulator: only {} of {} world-state readers matched after {:.0f} s; starting anyway",
                         state_writer.matched(), options.wait_for_state_readers, options.match_timeout_s);
        }
        if (options.wait_for_command_writers > 0 &&
            !command_reader->wait_for_matched(options.wait_for_command_writers, timeout)) {
            spdlog::warn("simulator: only {} of {} command writers matched after {:.0f} s; starting anyway",
                         command_reader->matched(), options.wait_for_command_writers, options.match_timeout_s);
        }
    }

    void run() {
        if (barrier) {
            barrier->wait_for_services();
            // Every service taking part reads the state: frame 0 must reach each of them.
            options.wait_for_state_readers = std::max(options.wait_for_state_readers, options.lockstep_services);
        }
        wait_for_peers();
        publish_state();  // frame 0: the start states, so behaviours steer from the first step
        if (options.wait_for_state_readers > 0) {
            // The readers awaited have the map, the agents and frame 0 before frame 1 comes: a reader
            // matched on the writer's side may not yet have matched the writer on its own, and would
            // miss the first frames (a VOLATILE KEEP_LAST 1 topic repairs only the newest).
            const auto timeout = match_timeout();
            if (!map_writer.wait_for_acknowledgments(timeout) || !agents_writer.wait_for_acknowledgments(timeout) ||
                !state_writer.wait_for_acknowledgments(timeout)) {
                spdlog::warn(
                    "simulator: not every reader acknowledged the map, agents and first state after {:.0f} s; "
                    "starting anyway",
                    options.match_timeout_s);
            }
        }
        using clock = std::chrono::steady_clock;
        const auto step = std::chrono::duration_cast<clock::duration>(
            std::chrono::duration<double>(world.time_step_s() / options.time_scale));
        auto next = clock::now();
        const auto republish_every = std::chrono::duration_cast<clock::duration>(
            std::chrono::duration<double>(std::max(0.0, options.republish_world_s)));
        auto republish_at = clock::now() + republish_every;
        std::uint64_t republished = 0;
        std::uint64_t alerts = 0;
        std::uint64_t late = 0;
        while (!stop_requested.load(std::memory_order_relaxed)) {
            if (barrier) barrier->wait(frame());  // the last frame too: finished means handled by all
            if (limit_reached()) {
                finished = true;
                break;
            }
            if (options.mode == PacingMode::realtime) {
                const auto now = clock::now();
                if (now < next) {
                    std::this_thread::sleep_until(next);
                } else if (now - next > std::chrono::seconds(1)) {
                    next = now;  // far behind (suspended, overloaded): resume the pace from here
                    ++late;
                } else if (now > next + step) {
                    ++late;
                }
                next += step;
            }
            if (ais) {
                ais->step();
            } else {
                world.step();
            }
            // The frame's alerts before its state: a service that handles the state has them.
            publish_events();
            publish_state();
            if (options.republish_world_s > 0.0 && clock::now() >= republish_at) {
                map_writer.write(map_sample);
                agents_writer.write(agents_sample);
                republish_at = clock::now() + republish_every;
                ++republished;
            }
            alerts += world.events().size();
            std::lock_guard lock(stats_mutex);
            stats.frames = frame();
            stats.sim_time_s = sim_time_s();
            stats.alerts = alerts;
            stats.late_frames = late;
            stats.world_republished = republished;
            stats.failed_writes = state_writer.failed_writes() + alert_writer.failed_writes() +
                                  map_writer.failed_writes() + agents_writer.failed_writes();
            if (barrier) stats.lockstep_releases = barrier->releases();
        }
        std::lock_guard lock(stats_mutex);
        stats.finished = finished;
        if (barrier) stats.lockstep_releases = barrier->releases();
    }
};

SimulatorService::SimulatorService(dds::Participant& participant, Scenario scenario, SimulatorOptions options)
    : impl_(std::make_unique<Impl>(participant, std::move(scenario), std::move(options))) {}

SimulatorService::~SimulatorService() {
    stop();
    impl_->command_reader.reset();  // no callback may run while the rest of Impl goes away
}

void SimulatorService::start() {
    if (impl_->started) return;
    impl_->started = true;
    impl_->map_sample = make_map(impl_->world.scenario());
    impl_->agents_sample = make_agents(impl_->world.scenario(), impl_->agents());
    impl_->map_writer.write(impl_->map_sample);
    impl_->agents_writer.write(impl_->agents_sample);
    spdlog::info("simulator: '{}' with {} agents, {} land masses, {:.0f} Hz, {} mode", impl_->world.scenario().name,
                 impl_->agents().size(), impl_->world.scenario().land.size(), 1.0 / impl_->world.time_step_s(),
                 to_string(impl_->options.mode));
    impl_->thread = std::thread([this] { impl_->run(); });
}

void SimulatorService::stop() {
    impl_->stop_requested = true;
    if (impl_->thread.joinable()) impl_->thread.join();
    impl_->report_missing_commands();
    if (impl_->options.save_path && impl_->ais && !impl_->saved) {
        impl_->saved = true;
        spdlog::warn("simulator: --save: a replayed AIS recording is not saved as a scenario (it is one already)");
    }
    if (impl_->options.save_path && impl_->started && !impl_->saved) {
        impl_->saved = true;
        save_scenario(impl_->world.snapshot(), *impl_->options.save_path);
        spdlog::info("simulator: saved the world at t={:.1f}s to {}", impl_->world.sim_time_s(),
                     impl_->options.save_path->string());
    }
}

bool SimulatorService::finished() const { return impl_->finished.load(); }

SimulatorStats SimulatorService::stats() const {
    std::lock_guard lock(impl_->stats_mutex);
    SimulatorStats s = impl_->stats;
    s.commands_applied = impl_->commands_applied.load();
    s.commands_rejected = impl_->commands_rejected.load();
    s.commands_missed = impl_->commands_missed.load();
    return s;
}

std::uint64_t SimulatorService::state_hash() const {
    // Only meaningful once stopped or finished: the world belongs to the stepping thread.
    return impl_->world.state_hash();
}

}  // namespace navint::sim
