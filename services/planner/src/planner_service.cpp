#include "navint/planner/planner_service.hpp"

#include "navint/dds/convert.hpp"
#include "navint/dds/frame_worker.hpp"
#include "navint/dds/lockstep.hpp"
#include "navint/dds/participant.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

namespace navint::planner {

namespace {

msg::AlertKind alert_kind(PlannerAlert::Kind k) {
    switch (k) {
        case PlannerAlert::Kind::group_formed:
            return msg::ALERT_GROUP_FORMED;
        case PlannerAlert::Kind::group_broken:
            return msg::ALERT_GROUP_BROKEN;
        case PlannerAlert::Kind::hiding:
            return msg::ALERT_HIDING;
        case PlannerAlert::Kind::plan_detected:
            return msg::ALERT_PLAN_DETECTED;
    }
    return msg::ALERT_PLAN_DETECTED;
}

/// One recognition frame being gathered from the shards.
struct Gathering {
    std::uint64_t frame = 0;
    double sim_time_s = 0.0;
    std::uint16_t shard_count = 1;
    std::map<std::uint16_t, msg::LowLevelIntents> shards;
    bool complete() const { return shards.size() >= shard_count; }
};

}  // namespace

struct PlannerService::Impl {
    dds::Participant& participant;
    Planner planner;
    dds::Writer<msg::HighLevelIntents> high_writer;
    dds::Writer<msg::Alert> alert_writer;
    dds::FrameAcker acker;
    std::optional<dds::Reader<msg::AgentInfoList>> agents_reader;
    std::optional<dds::Reader<msg::WorldState>> state_reader;
    std::optional<dds::Reader<msg::Views>> views_reader;
    dds::ViewsFilter views_filter{"planner"};
    std::optional<dds::Reader<msg::Alert>> alerts_reader;
    std::optional<dds::Reader<msg::LowLevelIntents>> intents_reader;

    mutable std::mutex mutex;
    std::condition_variable wake;
    bool stopping = false;
    std::thread worker;
    PlannerStats stats;
    // Latest inputs, from Fast DDS's threads.
    std::optional<msg::AgentInfoList> new_agents;
    bool have_agents = false;

    std::map<std::tuple<int, std::uint32_t, std::uint32_t>, LawViolation> violations;
    std::optional<Gathering> gathering;      // the newest frame, still gathering shards
    std::optional<Gathering> ready;          // a frame to process
    std::optional<std::uint64_t> last_done;  // the newest frame handed over

    // Worker-only. State and views have no callback: they arrive 30 times a second and the planner
    // needs them once a recognition frame, so the worker takes the newest (KEEP_LAST 1) when it steps.
    std::optional<msg::WorldState> state;
    std::optional<msg::Views> views;
    std::vector<std::uint32_t> known;       // sorted agent ids
    std::vector<std::uint8_t> known_by_id;  // known[id] as a flag, while the ids are small enough
    bool is_known(std::uint32_t id) const {
        if (!known_by_id.empty()) return id < known_by_id.size() && known_by_id[id] != 0;
        return std::binary_search(known.begin(), known.end(), id);
    }
    msg::HighLevelIntents out;
    std::uint64_t alert_sequence = 0;

    // The alerts go out from a thread of their own, in order: a frame at thousands of ships can
    // raise hundreds (groups forming and breaking), each a reliable sample of its own (~30 µs to
    // write), and the next frame need not wait for them. In lock-step they go out before the frame
    // is acknowledged, so that they belong to the frame they were raised in.
    std::mutex alert_mutex;
    std::condition_variable alert_wake;
    std::deque<msg::Alert> alert_queue;
    std::size_t alerts_in_flight = 0;  // taken off the queue, not yet written
    static constexpr std::size_t kMaxQueuedAlerts = 20000;
    bool alert_stopping = false;
    std::thread alert_thread;

    void write_alerts() {
        std::unique_lock lock(alert_mutex);
        while (true) {
            alert_wake.wait(lock, [this] { return alert_stopping || !alert_queue.empty(); });
            if (alert_queue.empty()) return;  // stopping, everything written
            std::deque<msg::Alert> batch;
            batch.swap(alert_queue);
            alerts_in_flight = batch.size();
            lock.unlock();
            for (const msg::Alert& a : batch) alert_writer.write(a);
            lock.lock();
            alerts_in_flight = 0;
            alert_wake.notify_all();
        }
    }
    /// Until every alert handed over has been written.
    void wait_for_alerts() {
        std::unique_lock lock(alert_mutex);
        alert_wake.wait(lock, [this] { return alert_queue.empty() && alerts_in_flight == 0; });
    }

    Impl(dds::Participant& p, NetworkSet n, PlannerOptions o)
        : participant(p),
          planner(std::move(n), o),
          high_writer(p.writer(dds::topics::intent_high)),
          alert_writer(p.writer(dds::topics::alerts)),
          acker(p, "planner", true) {}

    /// Moves from `s` (the reader's: a sample of hundreds of thousands of pairs is not copied).
    void on_intents(msg::LowLevelIntents& s) {
        std::lock_guard lock(mutex);
        ++stats.intent_samples;
        const bool sane = std::isfinite(s.sim_time_s()) && s.shard_count() >= 1 && s.shard() < s.shard_count();
        if (!sane || (last_done && s.frame() < *last_done)) {
            const auto bad = ++stats.bad_samples;
            if ((bad & (bad - 1)) == 0)
                spdlog::warn(
                    "planner: dropped intent sample #{} (frame {}, shard {}/{}): non-finite, shard out of "
                    "range or out of order",
                    bad, s.frame(), s.shard(), s.shard_count());
            return;
        }
        // The shards of one symbol step need not report the same frame: a busy shard that skipped the
        // step's first frame steps on a later one. A gathering closes when every shard has reported,
        // or, incomplete, when one shard reports again (its next step) before the others did.
        if (gathering && gathering->shards.contains(s.shard())) {
            ++stats.frames_incomplete;
            hand_over(std::move(*gathering));
            gathering.reset();
        }
        if (!gathering) gathering = Gathering{s.frame(), s.sim_time_s(), s.shard_count(), {}};
        gathering->frame = std::max(gathering->frame, s.frame());
        gathering->sim_time_s = std::max(gathering->sim_time_s, s.sim_time_s());
        gathering->shard_count = std::max(gathering->shard_count, s.shard_count());
        gathering->shards[s.shard()] = std::move(s);
        if (gathering->complete()) {
            hand_over(std::move(*gathering));
            gathering.reset();
        }
    }

    /// Under the lock.
    void hand_over(Gathering g) {
        if (ready) ++stats.frames_dropped;
        last_done = g.frame;
        ready = std::move(g);
        wake.notify_one();
    }

    /// The newest state (worker thread), that of `frame` or newer: it may still be on its way
    /// (waited for, briefly, while its writer is there); a state that is not valid leaves the last
    /// one. The newest views: in lock-step those of `frame` (waited for as the state is: a run gives
    /// the same plans every time); in real time those there are, as the recognizer takes them (the
    /// frame before's, while the visibility service is still on this one): waiting would add the
    /// visibility's time to every plan's latency (bench pipeline, 200 ships: p50 18.7 ms end to end
    /// waiting, 7–8 ms not).
    void take_newest(std::uint64_t frame) {
        dds::take_newest_of_frame(*state_reader, state, frame, dds::lockstep_input_wait, [](const msg::WorldState& s) {
            return dds::valid_frame(s);
        });  // recognizers count bad ones
        dds::take_newest_of_frame(*views_reader, views, frame,
                                  state && state->lockstep() ? dds::lockstep_input_wait : std::chrono::milliseconds(0),
                                  [this](const msg::Views& v) { return views_filter.accept(v); });
    }

    PoseBook poses;  // worker-only: the last frame's poses, written over by the next

    /// The views of the naval vessels (the planner reads no other observer's).
    std::vector<VesselView> vessel_views_of(const msg::Views& v) const {
        const std::vector<std::uint32_t> vessels = planner.vessels();
        std::vector<VesselView> views_out;
        for (const auto& o : v.views()) {
            if (!std::binary_search(vessels.begin(), vessels.end(), o.observer())) continue;
            VesselView view;
            view.observer = o.observer();
            for (const auto& c : o.visible()) view.visible.push_back(c.id());
            for (const auto& l : o.lost())
                view.lost.push_back({l.id(), {l.projected().x_m(), l.projected().y_m()}, l.projection_in_view()});
            views_out.push_back(std::move(view));
        }
        return views_out;
    }

    void on_alert(const msg::Alert& a) {
        if (a.kind() != msg::ALERT_RESTRICTED_ZONE && a.kind() != msg::ALERT_WAKE_ZONE) return;
        const auto key = std::tuple(static_cast<int>(a.kind()), a.subject(), a.other());
        std::lock_guard lock(mutex);
        if (a.active()) {
            violations[key] = {a.kind() == msg::ALERT_RESTRICTED_ZONE ? "restricted_zone" : "wake_zone", a.subject(),
                               a.other()};
        } else {
            violations.erase(key);
        }
    }

    void run() {
        while (true) {
            Gathering g;
            PlannerFrame frame;
            std::optional<msg::AgentInfoList> agents;
            std::uint64_t skipped = 0;  // frames skipped so far without the ships' list, this one among them
            {
                std::unique_lock lock(mutex);
                wake.wait(lock, [this] { return stopping || ready.has_value(); });
                if (stopping) return;
                g = std::move(*ready);
                ready.reset();
                // The ships (TRANSIENT_LOCAL) may still be on their way when the first intentions come.
                wake.wait_for(lock, dds::lockstep_input_wait, [this] { return stopping || have_agents; });
                if (stopping) return;
                if (!have_agents) {
                    skipped = ++stats.frames_before_agents;
                } else {
                    agents.swap(new_agents);
                }
            }
            if (skipped > 0) {
                // Said at the 1st, 2nd, 4th, … such frame: intentions flowing without the ships' list
                // (a TRANSIENT_LOCAL sample that never arrived) is a planner that says nothing. Out of
                // the lock: a reader's status is read under Fast DDS's lock, which its callbacks hold.
                if ((skipped & (skipped - 1)) == 0) {
                    const std::size_t writers = agents_reader->matched();
                    spdlog::warn(
                        "planner: recognition frame {} skipped: the ships' list ({}, the simulator's) has not arrived "
                        "({} skipped so far; its reader has {} writer{} matched, the state's {})",
                        g.frame, dds::topics::world_agents.name, skipped, writers, writers == 1 ? "" : "s",
                        state_reader->matched());
                }
                continue;
            }
            const auto taking = std::chrono::steady_clock::now();
            take_newest(g.frame);
            {
                // After the state of the frame: the simulator writes a frame's alerts before its state.
                std::lock_guard lock(mutex);
                for (const auto& [key, v] : violations) frame.violations.push_back(v);
            }
            if (agents) apply_agents(*agents);  // first: the views kept are those of its vessels
            if (state) {
                frame.poses = poses.write(
                    state->agents(), [](const msg::AgentState& a) { return a.id(); },
                    [](const msg::AgentState& a) {
                        return Pose{{a.x_m(), a.y_m()}, a.heading_rad(), a.speed_mps()};
                    });
            }
            if (views) frame.views = vessel_views_of(*views);
            frame.frame = g.frame;
            frame.sim_time_s = g.sim_time_s;
            std::uint64_t unknown = 0;
            std::size_t pairs = 0;
            for (const auto& [shard, sample] : g.shards) pairs += sample.pairs().size();
            frame.recognized.reserve(pairs);
            for (const auto& [shard, sample] : g.shards) {
                for (const auto& p : sample.pairs()) {
                    const auto intention = dds::from_msg(p.intention());
                    if (!intention) continue;
                    if (!is_known(p.actor()) || !is_known(p.target())) {
                        ++unknown;
                        continue;
                    }
                    frame.recognized.push_back({p.actor(), p.target(), *intention});
                }
            }
            const auto stepping = std::chrono::steady_clock::now();
            const PlannerOutput& result = planner.step(frame);
            poses.keep(std::move(frame.poses));
            const auto publishing = std::chrono::steady_clock::now();
            publish(result);
            const bool lockstep = state && state->lockstep();
            if (lockstep) wait_for_alerts();
            const auto done = std::chrono::steady_clock::now();
            if (lockstep) acker.done(g.frame);
            std::lock_guard lock(mutex);
            const auto seconds = [](auto from, auto to) { return std::chrono::duration<double>(to - from).count(); };
            stats.inputs_s += seconds(taking, stepping);
            stats.step_s += seconds(stepping, publishing);
            stats.step_parts += planner.last_step_times();
            stats.publish_s += seconds(publishing, done);
            ++stats.frames_processed;
            ++stats.publications;
            stats.unknown_ships += unknown;
            stats.alerts += result.alerts.size();
        }
    }

    void apply_agents(const msg::AgentInfoList& list) {
        const std::vector<AgentSpec> specs = dds::agents_of(list);  // with their hulls: cover for hiding
        known.clear();
        for (const AgentSpec& a : specs) known.push_back(a.id);
        std::sort(known.begin(), known.end());
        known_by_id.clear();
        if (!known.empty() && known.back() < (1U << 24)) {  // at most 16 MB of flags
            known_by_id.assign(known.back() + 1, 0);
            for (const std::uint32_t id : known) known_by_id[id] = 1;
        }
        planner.set_agents(specs);
        spdlog::info("planner: {} ships, {} naval vessels with {} networks each", specs.size(),
                     planner.vessels().size(), planner.networks().plans.size() + (planner.networks().threat ? 1 : 0));
    }

    void publish(const PlannerOutput& r) {
        out.frame(r.frame);
        out.sim_time_s(r.sim_time_s);
        out.nodes().resize(r.nodes.size());
        for (std::size_t i = 0; i < r.nodes.size(); ++i) {
            out.nodes()[i].node(r.nodes[i].node);
            out.nodes()[i].target(r.nodes[i].target);
            out.nodes()[i].activation(static_cast<float>(r.nodes[i].activation));
        }
        out.plans().resize(r.plans.size());
        for (std::size_t i = 0; i < r.plans.size(); ++i) {
            out.plans()[i].plan(r.plans[i].plan);
            out.plans()[i].target(r.plans[i].target);
            out.plans()[i].members(r.plans[i].members);
            out.plans()[i].activation(static_cast<float>(r.plans[i].activation));
        }
        out.threats().resize(r.threats.size());
        for (std::size_t i = 0; i < r.threats.size(); ++i) {
            out.threats()[i].vessel(r.threats[i].vessel);
            out.threats()[i].level(static_cast<float>(r.threats[i].level));
        }
        high_writer.write(out);
        if (r.alerts.empty()) return;
        std::deque<msg::Alert> alerts;
        for (const PlannerAlert& a : r.alerts) {
            msg::Alert& m = alerts.emplace_back();
            m.sequence_number(++alert_sequence);
            m.frame(r.frame);
            m.sim_time_s(r.sim_time_s);
            m.kind(alert_kind(a.kind));
            m.active(a.active);
            m.subject(a.subject);
            m.other(a.other);
            m.members(a.members);
            m.distance_m(0.0);
            m.speed_mps(0.0);
            m.text(a.text);
            spdlog::debug("planner alert: {}", a.text);
        }
        // A burst waits in the queue; a flood that outruns the writer holds the planner back instead
        // of growing the queue without end.
        std::unique_lock lock(alert_mutex);
        alert_wake.wait(lock, [this] { return alert_queue.size() < kMaxQueuedAlerts; });
        for (msg::Alert& a : alerts) alert_queue.push_back(std::move(a));
        alert_wake.notify_all();
    }
};

PlannerService::PlannerService(dds::Participant& participant, NetworkSet networks, PlannerOptions options)
    : impl_(std::make_unique<Impl>(participant, std::move(networks), options)) {}

PlannerService::~PlannerService() { stop(); }

void PlannerService::start() {
    auto& d = *impl_;
    if (d.worker.joinable()) return;
    {
        std::lock_guard lock(d.mutex);
        d.stopping = false;
    }
    d.acker.announce();
    {
        std::lock_guard lock(d.alert_mutex);
        d.alert_stopping = false;
    }
    // The readers the worker takes from before the worker, the intentions that wake it last.
    d.agents_reader.emplace(
        d.participant.reader(dds::topics::world_agents, dds::unless_repeated<msg::AgentInfoList>(
                                                            [&d](msg::AgentInfoList& a) {
                                                                std::lock_guard lock(d.mutex);
                                                                d.new_agents = std::move(a);
                                                                d.have_agents = true;
                                                                d.wake.notify_all();
                                                            },
                                                            [&d] {  // the simulator's copy for late readers
                                                                std::lock_guard lock(d.mutex);
                                                                ++d.stats.agent_lists_repeated;
                                                            })));
    d.state_reader.emplace(d.participant.reader(dds::topics::world_state));
    d.views_reader.emplace(d.participant.reader(dds::topics::visibility_views));
    d.alerts_reader.emplace(d.participant.reader(dds::topics::alerts, [&d](const msg::Alert& a) { d.on_alert(a); }));
    d.alert_thread = std::thread([&d] { d.write_alerts(); });
    d.worker = std::thread([&d] { d.run(); });
    d.intents_reader.emplace(
        d.participant.reader(dds::topics::intent_low, [&d](msg::LowLevelIntents& s) { d.on_intents(s); }));
    spdlog::info("planner: {} plan networks{}", d.planner.networks().plans.size(),
                 d.planner.networks().threat ? " and a threat network" : "");
}

void PlannerService::stop() {
    auto& d = *impl_;
    // The worker first: it takes from the state and views readers.
    {
        std::lock_guard lock(d.mutex);
        d.stopping = true;
    }
    d.wake.notify_all();
    if (d.worker.joinable()) d.worker.join();
    {
        std::lock_guard lock(d.alert_mutex);  // then the alerts it raised, all written
        d.alert_stopping = true;
    }
    d.alert_wake.notify_all();
    if (d.alert_thread.joinable()) d.alert_thread.join();
    d.intents_reader.reset();
    d.alerts_reader.reset();
    d.views_reader.reset();
    d.state_reader.reset();
    d.agents_reader.reset();
}

PlannerStats PlannerService::stats() const {
    std::lock_guard lock(impl_->mutex);
    PlannerStats s = impl_->stats;
    s.bad_views = impl_->views_filter.refused();
    return s;
}

}  // namespace navint::planner
