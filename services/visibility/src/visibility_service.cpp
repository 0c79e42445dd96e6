#include "navint/visibility/visibility_service.hpp"

#include "navint/dds/convert.hpp"
#include "navint/dds/frame_worker.hpp"
#include "navint/dds/lockstep.hpp"
#include "navint/dds/participant.hpp"
#include "navint/visibility/visibility.hpp"

#include <spdlog/spdlog.h>

#include <condition_variable>
#include <mutex>
#include <optional>

namespace navint::visibility {

namespace {

std::vector<LandMass> land_of(const msg::WorldMap& m) {
    std::vector<LandMass> out;
    for (const auto& l : m.land()) {
        LandMass land;
        land.name = l.name();
        for (const auto& p : l.outline()) land.outline.push_back({p.x_m(), p.y_m()});
        out.push_back(std::move(land));
    }
    return out;
}

}  // namespace

struct VisibilityService::Impl {
    dds::Participant& participant;
    VisibilityOptions options;
    dds::Writer<msg::Views> writer;
    dds::FrameAcker acker;
    std::optional<dds::Reader<msg::WorldMap>> map_reader;
    std::optional<dds::Reader<msg::AgentInfoList>> agents_reader;
    std::optional<dds::Reader<msg::WorldState>> state_reader;
    dds::FrameWorker frames{"visibility", [this](const msg::WorldState& f) { on_frame(f); }};

    mutable std::mutex mutex;
    std::condition_variable world_arrived;
    std::optional<msg::WorldMap> map;              // latest, not yet applied
    std::optional<msg::AgentInfoList> agent_list;  // latest, not yet applied
    bool have_map = false, have_agents = false;
    VisibilityStats stats;  // the service's own counts (the frame counts are the worker's)

    // Worker-only state.
    std::vector<LandMass> land;
    std::vector<AgentSpec> agents;
    std::unique_ptr<Visibility> engine;
    std::vector<ShipState> ships;
    msg::Views out;

    Impl(dds::Participant& p, VisibilityOptions o)
        : participant(p), options(o), writer(p.writer(dds::topics::visibility_views)), acker(p, "visibility") {}

    void on_frame(const msg::WorldState& frame) {
        handle(frame);
        if (frame.lockstep()) acker.done(frame.frame());
    }

    void handle(const msg::WorldState& frame) {
        std::optional<msg::WorldMap> new_map;
        std::optional<msg::AgentInfoList> new_agents;
        {
            std::unique_lock lock(mutex);
            // Lock-step: every frame's views, the first ones included (map and agents are on their way).
            if (frame.lockstep())
                world_arrived.wait_for(lock, dds::lockstep_input_wait, [this] { return have_map && have_agents; });
            if (!have_map || !have_agents) {
                ++stats.frames_before_world;
                return;
            }
            new_map.swap(map);
            new_agents.swap(agent_list);
        }
        if (new_map) land = land_of(*new_map);
        if (new_agents) agents = dds::agents_of(*new_agents);
        if (new_map || new_agents || !engine) engine = std::make_unique<Visibility>(land, agents, options);
        process(frame);
    }

    void process(const msg::WorldState& frame) {
        ships.resize(frame.agents().size());
        for (std::size_t i = 0; i < ships.size(); ++i) {
            const auto& a = frame.agents()[i];
            ships[i] = {a.id(), {a.x_m(), a.y_m()}, a.heading_rad(), a.speed_mps()};
        }
        engine->update(frame.sim_time_s(), ships);
        out.frame(frame.frame());
        out.sim_time_s(frame.sim_time_s());
        out.views().resize(engine->views().size());
        for (std::size_t i = 0; i < engine->views().size(); ++i) {
            const ObserverView& v = engine->views()[i];
            msg::ObserverView& m = out.views()[i];
            m.observer(v.observer);
            m.visible().resize(v.visible.size());
            for (std::size_t k = 0; k < v.visible.size(); ++k) {
                const Contact& c = v.visible[k];
                auto& mc = m.visible()[k];
                mc.id(c.id);
                mc.range_m(static_cast<float>(c.range_m));
                mc.bearing_rad(static_cast<float>(bearing_rad(ships[i].position, c.position)));
            }
            m.lost().resize(v.lost.size());
            for (std::size_t k = 0; k < v.lost.size(); ++k) {
                const LostContact& l = v.lost[k];
                auto& ml = m.lost()[k];
                ml.id(l.id);
                ml.projected().x_m(l.projected.x_m);
                ml.projected().y_m(l.projected.y_m);
                ml.heading_rad(l.heading_rad);
                ml.speed_mps(l.speed_mps);
                ml.last_seen_sim_time_s(l.last_seen_s);
                ml.projection_in_view(l.projection_in_view);
            }
        }
        writer.write(out);
        std::lock_guard lock(mutex);
        ++stats.frames_processed;
        ++stats.publications;
    }
};

VisibilityService::VisibilityService(dds::Participant& participant, VisibilityOptions options)
    : impl_(std::make_unique<Impl>(participant, options)) {}

VisibilityService::~VisibilityService() { stop(); }

void VisibilityService::start() {
    if (impl_->state_reader) return;
    impl_->frames.start();
    // The simulator writes both again for late readers: a copy of what arrived is counted, not taken,
    // so the engine and its tracks are kept.
    const auto repeated = [this] {
        std::lock_guard lock(impl_->mutex);
        ++impl_->stats.world_repeated;
    };
    // A new one is taken into `latest` (applied by the worker at its next frame).
    const auto take_into = [this](auto& latest, bool& have) {
        return [this, &latest, &have](auto& sample) {
            std::lock_guard lock(impl_->mutex);
            latest = std::move(sample);
            have = true;
            impl_->world_arrived.notify_all();
        };
    };
    impl_->map_reader.emplace(impl_->participant.reader(
        dds::topics::world_map, dds::unless_repeated<msg::WorldMap>(take_into(impl_->map, impl_->have_map), repeated)));
    impl_->agents_reader.emplace(impl_->participant.reader(
        dds::topics::world_agents,
        dds::unless_repeated<msg::AgentInfoList>(take_into(impl_->agent_list, impl_->have_agents), repeated)));
    impl_->state_reader.emplace(impl_->participant.reader(
        dds::topics::world_state, [this](const msg::WorldState& s) { impl_->frames.offer(s); }));
    impl_->acker.announce();
    spdlog::info("visibility: line of sight against land and hulls, per-class heights and sensor ranges");
}

void VisibilityService::stop() {
    impl_->state_reader.reset();
    impl_->agents_reader.reset();
    impl_->map_reader.reset();
    impl_->frames.stop();
}

VisibilityStats VisibilityService::stats() const {
    std::lock_guard lock(impl_->mutex);
    VisibilityStats s = impl_->stats;
    dds::set_frame_counts(s, impl_->frames.counts());
    return s;
}

}  // namespace navint::visibility
