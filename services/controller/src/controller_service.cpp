#include "navint/controller/controller_service.hpp"

#include "navint/behaviours/behaviours.hpp"
#include "navint/dds/participant.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <mutex>

namespace navint::controller {

struct ControllerService::Impl {
    behaviours::Director director;
    dds::Writer<msg::Command> command_writer;
    dds::Writer<msg::GroundTruth> truth_writer;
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

    Impl(dds::Participant& p, Scenario scenario)
        : director(std::move(scenario)),
          command_writer(p.writer(dds::topics::control_commands)),
          truth_writer(p.writer(dds::topics::truth_labels)),
          participant(p) {}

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
        for (const auto& command : director.update(state.sim_time_s(), ships)) send(command);
        if (director.labels_changed()) publish_truth(state.frame(), state.sim_time_s());
    }

    void send(const behaviours::AgentCommand& command) {
        command_msg.agent(command.agent);
        command_msg.sequence_number(++sequence);
        command_msg.source("controller");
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

ControllerService::ControllerService(dds::Participant& participant, Scenario scenario)
    : impl_(std::make_unique<Impl>(participant, std::move(scenario))) {}

ControllerService::~ControllerService() { stop(); }

void ControllerService::start() {
    if (impl_->running.exchange(true)) return;
    {
        std::lock_guard lock(impl_->mutex);
        impl_->publish_truth(0, 0.0);
    }
    impl_->state_reader.emplace(
        impl_->participant.reader(dds::topics::world_state, [this](const msg::WorldState& s) { impl_->on_state(s); }));
    spdlog::info("controller: running the behaviours of the scenario{}",
                 impl_->director.has_behaviours() ? "" : " (it has none: commands come only from its plain orders)");
}

void ControllerService::stop() {
    impl_->running = false;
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
