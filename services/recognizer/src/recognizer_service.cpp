#include "navint/recognizer/recognizer_service.hpp"

#include "navint/common/error.hpp"
#include "navint/dds/participant.hpp"
#include "navint/kernels/frame_recognizer.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <unordered_map>

namespace navint::recognizer {

kernels::CoreKind resolve_backend(const std::string& requested) {
    if (requested == "auto") return kernels::cuda_available() ? kernels::CoreKind::cuda : kernels::CoreKind::cpu;
    if (const auto kind = kernels::core_kind_from_string(requested)) return *kind;
    throw ConfigError("--backend: unknown backend '" + requested + "' (expected cpu, serial, cuda or auto)");
}

namespace {

msg::Intention to_msg(Intention i) {
    switch (i) {
        case Intention::approach:
            return msg::INTENT_APPROACH;
        case Intention::pass:
            return msg::INTENT_PASS;
        case Intention::overtake:
            return msg::INTENT_OVERTAKE;
        case Intention::follow:
            return msg::INTENT_FOLLOW;
        case Intention::intercept:
            return msg::INTENT_INTERCEPT;
        default:
            return msg::INTENT_NONE;
    }
}

bool valid(const msg::WorldState& s) {
    if (!std::isfinite(s.sim_time_s()) || s.sim_time_s() < 0.0) return false;
    for (const auto& a : s.agents()) {
        if (!std::isfinite(a.x_m()) || !std::isfinite(a.y_m()) || !std::isfinite(a.heading_rad()) ||
            !std::isfinite(a.speed_mps())) {
            return false;
        }
    }
    return true;
}

}  // namespace

struct RecognizerService::Impl {
    ModelSet models;
    RecognizerOptions options;
    kernels::FrameRecognizer recognizer;
    std::string backend;  // the implementation in use (cuda falls back to cpu without a device)
    dds::Participant& participant;
    dds::Writer<msg::LowLevelIntents> writer;
    std::optional<dds::Reader<msg::WorldState>> reader;
    std::optional<dds::Reader<msg::Views>> views_reader;

    std::mutex mutex;
    std::condition_variable wake;
    std::optional<msg::WorldState> pending;   // the newest frame not yet processed
    std::optional<msg::Views> pending_views;  // the newest views not yet taken by the worker
    // Worker-only: who sees whom in the latest views (observer → sorted visible ids) and when.
    std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> seen_by;
    std::optional<double> views_time_s;
    std::optional<std::uint64_t> last_frame_seen;
    std::optional<std::uint64_t> last_frame_done;
    RecognizerStats stats;
    std::atomic<bool> stop{false};
    std::thread worker;
    std::vector<kernels::AgentSample> agents;
    msg::LowLevelIntents out;
    std::vector<kernels::Recognition> all;  // every pair, when pairs with no intention are published too

    Impl(dds::Participant& p, ModelSet m, RecognizerOptions o)
        : models(std::move(m)),
          options(std::move(o)),
          recognizer(models, resolve_backend(options.backend)),
          backend(recognizer.core_name()),
          participant(p),
          writer(p.writer(dds::topics::intent_low)) {}

    void on_state(const msg::WorldState& s) {
        std::lock_guard lock(mutex);
        ++stats.frames_received;
        if (!valid(s) || (last_frame_seen && s.frame() <= *last_frame_seen)) {
            const auto bad = ++stats.bad_samples;
            if ((bad & (bad - 1)) == 0)
                spdlog::warn("recognizer: ignored world state #{} (frame {}): non-finite or out of order", bad,
                             s.frame());
            return;
        }
        last_frame_seen = s.frame();
        pending = s;  // replaces an unprocessed older frame: the worker takes the newest
        wake.notify_one();
    }

    void run() {
        msg::WorldState frame;
        while (true) {
            {
                std::unique_lock lock(mutex);
                wake.wait(lock, [this] { return stop.load() || pending.has_value(); });
                if (stop) return;
                frame = std::move(*pending);
                pending.reset();
                if (last_frame_done && frame.frame() > *last_frame_done + 1) {
                    // Frames never processed: replaced by a newer one before the worker got to them,
                    // or never received at all.
                    stats.frames_dropped += frame.frame() - *last_frame_done - 1;
                }
                last_frame_done = frame.frame();
            }
            process(frame);
        }
    }

    void process(const msg::WorldState& frame) {
        agents.resize(frame.agents().size());
        for (std::size_t i = 0; i < agents.size(); ++i) {
            const auto& a = frame.agents()[i];
            agents[i] = {a.id(), {{a.x_m(), a.y_m()}, a.heading_rad(), a.speed_mps()}};
        }
        std::optional<msg::Views> views;
        {
            std::lock_guard lock(mutex);
            views.swap(pending_views);
        }
        if (views) {
            seen_by.clear();
            for (const auto& v : views->views()) {
                auto& ids = seen_by[v.observer()];
                for (const auto& c : v.visible()) ids.push_back(c.id());
                std::sort(ids.begin(), ids.end());
            }
            views_time_s = views->sim_time_s();
        }
        // Local views when the visibility service is running (views no older than two symbol
        // periods): a pair is recognized only while the target sees the actor. Otherwise every pair.
        const bool local = views_time_s && frame.sim_time_s() - *views_time_s <= 2.0 * models.symbol_period_s;
        const auto target_sees_actor = [this](std::uint32_t actor, std::uint32_t target) {
            const auto it = seen_by.find(target);
            return it != seen_by.end() && std::binary_search(it->second.begin(), it->second.end(), actor);
        };
        const bool stepped = local ? recognizer.observe(frame.sim_time_s(), agents, target_sees_actor)
                                   : recognizer.observe(frame.sim_time_s(), agents);
        std::lock_guard lock(mutex);
        ++stats.frames_processed;
        if (!stepped) return;
        ++stats.symbol_steps;
        if (local) ++stats.steps_with_views;
        out.shard(0);
        out.shard_count(1);
        out.frame(frame.frame());
        out.sim_time_s(frame.sim_time_s());
        out.dropped_frames(stats.frames_dropped);
        out.pairs().clear();
        const auto& pairs = options.only_recognized ? recognizer.recognitions() : (all = recognizer.all_pairs());
        for (const auto& r : pairs) {
            msg::PairIntent p;
            p.actor(r.actor);
            p.target(r.target);
            p.intention(r.result.model >= 0 ? to_msg(models.models[static_cast<std::size_t>(r.result.model)].intention)
                                            : msg::INTENT_NONE);
            p.confidence(r.result.confidence);
            if (options.log_likelihoods) {
                // In Intention order from APPROACH, whatever order the model file lists them in.
                std::vector<float> ll(kLowLevelIntentionCount, -INFINITY);
                const auto values = recognizer.log_likelihoods(r.actor, r.target);
                for (std::size_t m = 0; m < values.size(); ++m) {
                    if (models.models[m].background) continue;
                    ll[static_cast<std::size_t>(models.models[m].intention)] = static_cast<float>(values[m]);
                }
                p.log_likelihood(std::move(ll));
            }
            out.pairs().push_back(std::move(p));
        }
        writer.write(out);
        ++stats.publications;
    }
};

RecognizerService::RecognizerService(dds::Participant& participant, ModelSet models, RecognizerOptions options)
    : impl_(std::make_unique<Impl>(participant, std::move(models), std::move(options))) {}

RecognizerService::~RecognizerService() { stop(); }

void RecognizerService::start() {
    if (impl_->worker.joinable()) return;
    impl_->worker = std::thread([this] { impl_->run(); });
    impl_->views_reader.emplace(impl_->participant.reader(dds::topics::visibility_views, [this](const msg::Views& v) {
        std::lock_guard lock(impl_->mutex);
        impl_->pending_views = v;
    }));
    impl_->reader.emplace(
        impl_->participant.reader(dds::topics::world_state, [this](const msg::WorldState& s) { impl_->on_state(s); }));
    spdlog::info("recognizer: {} models over {} symbols, {} backend, symbol period {:.1f} s",
                 impl_->models.models.size(), impl_->models.symbols(), impl_->backend, impl_->models.symbol_period_s);
}

void RecognizerService::stop() {
    impl_->reader.reset();
    impl_->views_reader.reset();
    {
        std::lock_guard lock(impl_->mutex);
        impl_->stop = true;
    }
    impl_->wake.notify_all();
    if (impl_->worker.joinable()) impl_->worker.join();
}

RecognizerStats RecognizerService::stats() const {
    std::lock_guard lock(impl_->mutex);
    return impl_->stats;
}

const std::string& RecognizerService::backend() const { return impl_->backend; }

}  // namespace navint::recognizer
