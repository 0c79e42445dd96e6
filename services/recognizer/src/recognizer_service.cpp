#include "navint/recognizer/recognizer_service.hpp"

#include "navint/common/error.hpp"
#include "navint/dds/convert.hpp"
#include "navint/dds/frame_worker.hpp"
#include "navint/dds/lockstep.hpp"
#include "navint/dds/participant.hpp"
#include "navint/kernels/frame_recognizer.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <unordered_map>

namespace navint::recognizer {

kernels::CoreKind resolve_backend(const std::string& requested) {
    if (requested == "auto") return kernels::cuda_available() ? kernels::CoreKind::cuda : kernels::CoreKind::cpu;
    if (const auto kind = kernels::core_kind_from_string(requested)) return *kind;
    throw ConfigError("--backend: unknown backend '" + requested + "' (expected cpu, serial, cuda or auto)");
}

std::pair<std::uint32_t, std::uint32_t> parse_shard(const std::string& text) {
    const auto slash = text.find('/');
    unsigned long k = 0, n = 0;
    bool ok = slash != std::string::npos && slash > 0 && slash + 1 < text.size() &&
              text.find_first_not_of("0123456789/") == std::string::npos &&
              text.find('/', slash + 1) == std::string::npos;
    if (ok) {
        k = std::stoul(text.substr(0, slash));
        n = std::stoul(text.substr(slash + 1));
        ok = n >= 1 && n <= 65535 && k < n;
    }
    if (!ok) {
        throw ConfigError("--shard '" + text +
                          "': expected K/N, this recognizer's index K and the number of shards N, 0 <= K < N <= 65535");
    }
    return {static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(n)};
}

struct RecognizerService::Impl {
    ModelSet models;
    RecognizerOptions options;
    kernels::FrameRecognizer recognizer;
    std::string backend;  // the implementation in use (cuda falls back to cpu without a device)
    dds::Participant& participant;
    dds::Writer<msg::LowLevelIntents> writer;
    dds::FrameAcker acker;
    std::optional<std::uint64_t> published_frame;  // worker-only: the frame of the newest intentions
    std::optional<dds::Reader<msg::WorldState>> reader;
    std::optional<dds::Reader<msg::Views>> views_reader;
    dds::ViewsFilter views_filter{"recognizer"};
    dds::FrameWorker frames{"recognizer", [this](const msg::WorldState& f) {
                                process(f);
                                if (f.lockstep()) acker.done(f.frame(), published_frame);
                            }};

    mutable std::mutex mutex;
    // Worker-only: who sees whom in the latest views ((actor, target): the target sees the actor) and when.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> in_view;
    std::optional<double> views_time_s;
    RecognizerStats stats;  // the service's own counts (the frame counts are the worker's)
    std::vector<kernels::AgentSample> agents;
    msg::LowLevelIntents out;
    std::vector<kernels::Recognition> all;  // every pair, when pairs with no intention are published too

    Impl(dds::Participant& p, ModelSet m, RecognizerOptions o)
        : models(std::move(m)),
          options(std::move(o)),
          recognizer(models, resolve_backend(options.backend)),
          backend(recognizer.core_name()),
          participant(p),
          writer(p.writer(dds::topics::intent_low)),
          acker(p, options.shard_count > 1 ? fmt::format("recognizer {}/{}", options.shard_index, options.shard_count)
                                           : std::string("recognizer")) {
        recognizer.set_shard(options.shard_index, options.shard_count);
    }

    void process(const msg::WorldState& frame) {
        const auto started = std::chrono::steady_clock::now();
        agents.resize(frame.agents().size());
        for (std::size_t i = 0; i < agents.size(); ++i) {
            const auto& a = frame.agents()[i];
            agents[i] = {a.id(), {{a.x_m(), a.y_m()}, a.heading_rad(), a.speed_mps()}};
        }
        // The views are needed on symbol steps only: the newest then (KEEP_LAST 1, taken, not
        // copied out of every sample in Fast DDS's callback).
        // In a lock-step frame, those of this very frame (waited for while the visibility service is there).
        std::optional<msg::Views> views;
        if (recognizer.steps_at(frame.sim_time_s())) {
            dds::take_newest_of_frame(*views_reader, views, frame.frame(),
                                      frame.lockstep() ? dds::lockstep_input_wait : std::chrono::milliseconds(0),
                                      [this](const msg::Views& v) { return views_filter.accept(v); });
        }
        if (views) {
            in_view.clear();
            for (const auto& v : views->views()) {
                for (const auto& c : v.visible()) in_view.emplace_back(c.id(), v.observer());
            }
            views_time_s = views->sim_time_s();
        }
        // Local views when the visibility service is running (views no older than two symbol
        // periods): a pair is recognized only while the target sees the actor. Otherwise every pair.
        const bool local = views_time_s && frame.sim_time_s() - *views_time_s <= 2.0 * models.symbol_period_s;
        const bool stepped = local ? recognizer.observe(frame.sim_time_s(), agents, in_view)
                                   : recognizer.observe(frame.sim_time_s(), agents);
        std::lock_guard lock(mutex);
        ++stats.frames_processed;
        if (!stepped) return;
        ++stats.symbol_steps;
        if (local) ++stats.steps_with_views;
        out.shard(static_cast<std::uint16_t>(options.shard_index));
        out.shard_count(static_cast<std::uint16_t>(options.shard_count));
        out.frame(frame.frame());
        out.sim_time_s(frame.sim_time_s());
        out.dropped_frames(frames.counts().dropped);
        out.pairs().clear();
        const auto& pairs = options.only_recognized ? recognizer.recognitions() : (all = recognizer.all_pairs());
        for (const auto& r : pairs) {
            msg::PairIntent p;
            p.actor(r.actor);
            p.target(r.target);
            p.intention(r.result.model >= 0
                            ? dds::to_msg(models.models[static_cast<std::size_t>(r.result.model)].intention)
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
        published_frame = frame.frame();
        ++stats.publications;
        // The step's time, from the frame's arrival at the worker to its intentions written.
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
        stats.step_ms_total += ms;
        if (stats.symbol_steps == 1) {
            stats.first_step_ms = ms;
            spdlog::info("recognizer: the first symbol step ({} ships, frame {}) took {:.1f} ms", agents.size(),
                         frame.frame(), ms);
        } else {
            stats.slowest_step_ms = std::max(stats.slowest_step_ms, ms);
        }
    }
};

RecognizerService::RecognizerService(dds::Participant& participant, ModelSet models, RecognizerOptions options)
    : impl_(std::make_unique<Impl>(participant, std::move(models), std::move(options))) {}

RecognizerService::~RecognizerService() { stop(); }

void RecognizerService::start() {
    if (impl_->reader) return;
    impl_->acker.announce();
    impl_->frames.start();
    impl_->views_reader.emplace(impl_->participant.reader(dds::topics::visibility_views));
    impl_->reader.emplace(impl_->participant.reader(dds::topics::world_state,
                                                    [this](const msg::WorldState& s) { impl_->frames.offer(s); }));
    std::string device;  // which card, where several are (bench pipeline --gpus reads it from the log)
    if (impl_->backend == "cuda") {
        if (const auto d = kernels::cuda_device_summary()) device = " on " + *d;
    }
    spdlog::info("recognizer: {} models over {} symbols, {} backend{}, symbol period {:.1f} s{}",
                 impl_->models.models.size(), impl_->models.symbols(), impl_->backend, device,
                 impl_->models.symbol_period_s,
                 impl_->options.shard_count > 1
                     ? fmt::format(", shard {}/{} (actors whose id is {} mod {})", impl_->options.shard_index,
                                   impl_->options.shard_count, impl_->options.shard_index, impl_->options.shard_count)
                     : std::string());
}

void RecognizerService::stop() {
    impl_->reader.reset();
    impl_->frames.stop();  // before the views reader: the worker takes from it
    impl_->views_reader.reset();
}

RecognizerStats RecognizerService::stats() const {
    std::lock_guard lock(impl_->mutex);
    RecognizerStats s = impl_->stats;
    dds::set_frame_counts(s, impl_->frames.counts());
    s.bad_views = impl_->views_filter.refused();
    return s;
}

const std::string& RecognizerService::backend() const { return impl_->backend; }

}  // namespace navint::recognizer
