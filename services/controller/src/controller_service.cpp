#include "navint/controller/controller_service.hpp"

#include "navint/behaviours/behaviours.hpp"
#include "navint/dds/lockstep.hpp"
#include "navint/dds/participant.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <mutex>

namespace navint::controller {

namespace {

struct Trigger {
    std::uint32_t vessel = 0;
    std::uint32_t threat = 0;  // the actor, or 0: the nearest other ship
    std::size_t rule = 0;
};

struct Reaction {
    double until_s = 0.0;
    std::uint32_t threat = 0;
    std::size_t rule = 0;
    std::optional<behaviours::Steer> last_sent;
};

}  // namespace

constexpr const char* kSource = "controller";  // of its commands

struct ControllerService::Impl {
    Scenario scenario;
    ControllerOptions options;
    behaviours::Director director;
    dds::Writer<msg::Command> command_writer;
    dds::Writer<msg::GroundTruth> truth_writer;
    dds::FrameAcker acker;  // named as its commands' source: the simulator waits for the commands it names
    std::optional<dds::Reader<msg::WorldState>> state_reader;
    dds::Participant& participant;

    mutable std::mutex mutex;  // the state callback runs on Fast DDS's thread
    ControllerStats stats;
    std::optional<std::uint64_t> last_frame;
    std::vector<behaviours::ShipState> ships;
    msg::Command command_msg;
    msg::GroundTruth truth_msg;
    std::uint64_t sequence = 0;
    std::atomic<bool> running{false};
    std::vector<Trigger> triggers;  // from the recognizers, handled on the next frame
    std::map<std::uint32_t, Reaction> reactions;
    std::optional<dds::Reader<msg::LowLevelIntents>> low_reader;
    std::optional<dds::Reader<msg::HighLevelIntents>> high_reader;

    Impl(dds::Participant& p, Scenario s, ControllerOptions o)
        : scenario(s),
          options(std::move(o)),
          director(std::move(s)),
          command_writer(p.writer(dds::topics::control_commands)),
          truth_writer(p.writer(dds::topics::truth_labels)),
          acker(p, kSource),
          participant(p) {}

    bool rule_applies(const ReactionRule& rule, std::uint32_t vessel) const {
        const AgentSpec* a = scenario.find_agent(vessel);
        return a != nullptr && (!rule.vessel_class || a->agent_class == *rule.vessel_class);
    }

    void on_low(const msg::LowLevelIntents& intents) {
        std::lock_guard lock(mutex);
        for (const auto& pair : intents.pairs()) {
            if (scenario.find_agent(pair.actor()) == nullptr || scenario.find_agent(pair.target()) == nullptr) {
                ++stats.bad_reports;
                continue;
            }
            const int intention = static_cast<int>(pair.intention()) - 1;  // INTENT_NONE is 0
            for (std::size_t r = 0; r < options.policy.rules.size(); ++r) {
                const ReactionRule& rule = options.policy.rules[r];
                if (!rule.when_intention || static_cast<int>(*rule.when_intention) != intention) continue;
                if (!(pair.confidence() >= rule.min_confidence) || !rule_applies(rule, pair.target())) continue;
                triggers.push_back({pair.target(), pair.actor(), r});
            }
        }
    }

    void on_high(const msg::HighLevelIntents& intents) {
        std::lock_guard lock(mutex);
        for (const auto& threat : intents.threats()) {
            if (scenario.find_agent(threat.vessel()) == nullptr) {
                ++stats.bad_reports;
                continue;
            }
            for (std::size_t r = 0; r < options.policy.rules.size(); ++r) {
                const ReactionRule& rule = options.policy.rules[r];
                if (!rule.when_threat_above || !(threat.level() > *rule.when_threat_above)) continue;
                if (rule_applies(rule, threat.vessel())) triggers.push_back({threat.vessel(), 0, r});
            }
        }
    }

    /// Turns triggers into reactions and steers reacting vessels; returns the agents whose
    /// behaviour commands are suppressed this frame.
    void react(double now_s, const behaviours::Situation& situation) {
        for (const Trigger& t : triggers) {
            const ReactionRule& rule = options.policy.rules[t.rule];
            auto [it, fresh] = reactions.try_emplace(t.vessel);
            it->second.until_s = now_s + rule.hold_s;
            it->second.threat = t.threat;
            it->second.rule = t.rule;
            if (fresh) {
                ++stats.reactions;
                spdlog::info("controller: agent {} reacts ({}){}", t.vessel, rule.name,
                             t.threat != 0 ? fmt::format(" to agent {}", t.threat) : std::string());
            }
        }
        triggers.clear();
        for (auto it = reactions.begin(); it != reactions.end();) {
            const std::uint32_t vessel = it->first;
            Reaction& reaction = it->second;
            if (now_s > reaction.until_s) {
                director.resend(vessel);  // back to its behaviour, if it has one
                it = reactions.erase(it);
                continue;
            }
            const behaviours::ShipState* self = situation.find(vessel);
            if (self != nullptr) {
                const ReactionRule& rule = options.policy.rules[reaction.rule];
                const behaviours::ShipState* threat =
                    reaction.threat != 0 ? situation.find(reaction.threat) : nearest_other(*self);
                behaviours::Steer steer;
                if (rule.turn_away && threat != nullptr)
                    steer.heading_rad = bearing_rad(threat->position, self->position);
                steer.speed_mps = rule.speed_mps.value_or(scenario.find_agent(vessel)->max_speed_mps);
                const bool changed = !reaction.last_sent || !steer.heading_rad || !reaction.last_sent->heading_rad ||
                                     std::abs(wrap_pi(*steer.heading_rad - *reaction.last_sent->heading_rad)) > 1e-3 ||
                                     reaction.last_sent->speed_mps != steer.speed_mps;
                if (changed) {
                    reaction.last_sent = steer;
                    send({vessel, steer});
                }
            }
            ++it;
        }
    }

    /// The nearest ship that is not a naval vessel: what a vessel under threat turns away from.
    const behaviours::ShipState* nearest_other(const behaviours::ShipState& self) const {
        const behaviours::ShipState* best = nullptr;
        double best_d = 1e300;
        for (const auto& s : ships) {
            if (s.id == self.id) continue;
            const AgentSpec* a = scenario.find_agent(s.id);
            if (a != nullptr && a->agent_class == AgentClass::navy) continue;
            const double d = distance(s.position, self.position);
            if (d < best_d) {
                best_d = d;
                best = &s;
            }
        }
        return best;
    }

    void on_state(const msg::WorldState& state) {
        if (!running) return;
        std::lock_guard lock(mutex);
        if (last_frame && state.frame() <= *last_frame) {
            ++stats.stale_frames;  // a replayed or reordered frame: behaviours only move forward
            return;
        }
        last_frame = state.frame();
        ++stats.frames_seen;
        ships.resize(state.agents().size());
        for (std::size_t i = 0; i < ships.size(); ++i) {
            const auto& a = state.agents()[i];
            ships[i] = {a.id(), {a.x_m(), a.y_m()}, a.heading_rad(), a.speed_mps()};
        }
        const behaviours::Situation situation(state.sim_time_s(), ships);
        react(state.sim_time_s(), situation);
        for (const auto& command : director.update(state.sim_time_s(), ships)) {
            if (reactions.contains(command.agent)) {
                director.resend(command.agent);  // suppressed while reacting; sent again afterwards
                continue;
            }
            send(command);
        }
        if (director.labels_changed()) publish_truth(state.frame(), state.sim_time_s());
        if (state.lockstep()) acker.done(state.frame(), std::nullopt, sequence);
    }

    void send(const behaviours::AgentCommand& command) {
        command_msg.agent(command.agent);
        command_msg.sequence_number(++sequence);
        command_msg.source(kSource);
        command_msg.waypoints().clear();
        for (Vec2 w : command.steer.waypoints) {
            msg::Vec2 v;
            v.x_m(w.x_m);
            v.y_m(w.y_m);
            command_msg.waypoints().push_back(v);
        }
        command_msg.loop(command.steer.loop);
        command_msg.has_heading(command.steer.heading_rad.has_value());
        command_msg.heading_rad(command.steer.heading_rad.value_or(0.0));
        command_msg.has_speed(command.steer.speed_mps.has_value());
        command_msg.speed_mps(command.steer.speed_mps.value_or(0.0));
        command_writer.write(command_msg);
        ++stats.commands_sent;
    }

    void publish_truth(std::uint64_t frame, double sim_time_s) {
        truth_msg.frame(frame);
        truth_msg.sim_time_s(sim_time_s);
        truth_msg.labels().clear();
        for (const TruthLabel& l : director.labels()) {
            msg::TruthLabel m;
            m.actor(l.actor);
            m.target(l.target);
            m.intention(std::string(to_string(l.intention)));
            m.start_sim_time_s(l.start_s);
            m.open(!l.end_s.has_value());
            m.end_sim_time_s(l.end_s.value_or(0.0));
            truth_msg.labels().push_back(std::move(m));
        }
        stats.labels = director.labels().size();
        truth_writer.write(truth_msg);
    }
};

ControllerService::ControllerService(dds::Participant& participant, Scenario scenario, ControllerOptions options)
    : impl_(std::make_unique<Impl>(participant, std::move(scenario), std::move(options))) {}

ControllerService::~ControllerService() { stop(); }

void ControllerService::start() {
    if (impl_->running.exchange(true)) return;
    {
        std::lock_guard lock(impl_->mutex);
        impl_->publish_truth(0, 0.0);
    }
    impl_->acker.announce();
    impl_->state_reader.emplace(
        impl_->participant.reader(dds::topics::world_state, [this](const msg::WorldState& s) { impl_->on_state(s); }));
    if (!impl_->options.policy.rules.empty()) {
        impl_->low_reader.emplace(impl_->participant.reader(
            dds::topics::intent_low, [this](const msg::LowLevelIntents& i) { impl_->on_low(i); }));
        impl_->high_reader.emplace(impl_->participant.reader(
            dds::topics::intent_high, [this](const msg::HighLevelIntents& i) { impl_->on_high(i); }));
        spdlog::info("controller: reacting to recognized intentions with {} policy rules",
                     impl_->options.policy.rules.size());
    }
    spdlog::info("controller: running the behaviours of the scenario{}",
                 impl_->director.has_behaviours() ? "" : " (it has none: commands come only from its plain orders)");
}

void ControllerService::stop() {
    impl_->running = false;
    impl_->low_reader.reset();
    impl_->high_reader.reset();
    impl_->state_reader.reset();  // no callback runs after this
}

bool ControllerService::wait_for_simulator(std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    if (!impl_->command_writer.wait_for_matched(1, timeout)) return false;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    return impl_->state_reader &&
           impl_->state_reader->wait_for_matched(1, std::max(left, std::chrono::milliseconds(0)));
}

ControllerStats ControllerService::stats() const {
    std::lock_guard lock(impl_->mutex);
    return impl_->stats;
}

}  // namespace navint::controller
