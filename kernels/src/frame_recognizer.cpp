#include "navint/kernels/frame_recognizer.hpp"

#include "packed_models.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace navint::kernels {

FrameRecognizer::FrameRecognizer(ModelSet models, CoreKind core) : FrameRecognizer(models, make_core(core, models)) {}

FrameRecognizer::FrameRecognizer(ModelSet models, std::unique_ptr<RecognitionCore> core)
    : models_(std::move(models)), core_(std::move(core)) {}

void IdIndex::assign(std::span<const std::uint32_t> ids) {
    clear();
    if (ids.empty()) return;
    const std::uint32_t largest = *std::max_element(ids.begin(), ids.end());
    // A table while it is at most a few times the ships (a few bytes of table per ship), else a hash.
    if (largest < 8 * ids.size() + 1024) {
        table_.assign(static_cast<std::size_t>(largest) + 1, -1);
        for (std::size_t i = 0; i < ids.size(); ++i) table_[ids[i]] = static_cast<std::int32_t>(i);
    } else {
        hash_.reserve(ids.size());
        for (std::size_t i = 0; i < ids.size(); ++i) hash_.emplace(ids[i], i);
    }
}

void IdIndex::clear() {
    table_.clear();
    hash_.clear();
}

bool FrameRecognizer::rebuild(std::span<const AgentSample> agents) {
    const bool same_order =
        agents.size() == order_.size() && std::equal(agents.begin(), agents.end(), order_.begin(),
                                                     [](const AgentSample& a, std::uint32_t id) { return a.id == id; });
    if (same_order) return false;
    bool same = agents.size() == ids_.size();
    for (std::size_t i = 0; same && i < agents.size(); ++i) same = index_.find(agents[i].id).has_value();
    if (!same) {
        // A ship appeared or vanished: a new layout that keeps every other pair's history (the
        // core's remap), so a ship coming or going costs only its own pairs. A ship new to it has
        // no state at the step before: its pairs get no symbol until the next step (fresh_).
        std::vector<std::uint32_t> ids;
        ids.reserve(agents.size());
        for (const auto& a : agents) ids.push_back(a.id);
        std::sort(ids.begin(), ids.end());
        ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
        std::vector<std::int32_t> from(ids.size(), -1);
        bool kept = false;
        for (std::size_t i = 0; i < ids.size(); ++i) {
            if (const auto old = index_.find(ids[i]); old && have_previous_) {
                from[i] = static_cast<std::int32_t>(*old);
                kept = true;
            }
        }
        std::vector<pair_math::Ship> previous(ids.size());
        fresh_.assign(ids.size(), 1);
        for (std::size_t i = 0; i < ids.size(); ++i) {
            if (from[i] < 0) continue;
            previous[i] = previous_[static_cast<std::size_t>(from[i])];
            fresh_[i] = 0;
        }
        ids_ = std::move(ids);
        index_.assign(ids_);
        previous_ = std::move(previous);
        now_.assign(ids_.size(), {});
        have_previous_ = kept;
        if (!kept) fresh_.clear();
        order_.clear();
        try {
            core_->remap(from);
        } catch (...) {
            ids_.clear();  // no layout: the next frame tries again
            index_.clear();
            fresh_.clear();
            have_previous_ = false;
            throw;
        }
        apply_shard();
        recognitions_.clear();
    }
    order_.resize(agents.size());
    place_.resize(agents.size());
    for (std::size_t i = 0; i < agents.size(); ++i) {
        order_[i] = agents[i].id;
        place_[i] = static_cast<std::uint32_t>(*index_.find(agents[i].id));
    }
    return !same;
}

void FrameRecognizer::apply_shard() {
    if (shard_count_ == 1) {
        core_->set_actors({});
        return;
    }
    std::vector<std::uint8_t> actors(ids_.size());
    for (std::size_t i = 0; i < ids_.size(); ++i) actors[i] = ids_[i] % shard_count_ == shard_index_ ? 1 : 0;
    core_->set_actors(actors);
}

void FrameRecognizer::gather(std::span<const AgentSample> agents) {
    for (std::size_t i = 0; i < agents.size(); ++i) now_[place_[i]] = to_ship(agents[i].kinematics);
    for (std::size_t i = 0; i < fresh_.size(); ++i) {
        if (fresh_[i] != 0) previous_[i] = now_[i];  // (its pairs are not observed this step)
    }
}

void FrameRecognizer::set_symbol_phase(double phase_s) {
    if (next_symbol_s_) throw std::invalid_argument("symbol phase: set before the first frame");
    if (!(phase_s >= 0.0 && phase_s < models_.symbol_period_s)) {
        char what[160];
        std::snprintf(what, sizeof what, "symbol phase %g s: must be at least 0 and less than the symbol period (%g s)",
                      phase_s, models_.symbol_period_s);
        throw std::invalid_argument(what);
    }
    phase_s_ = phase_s;
}

bool FrameRecognizer::steps_at(double sim_time_s) const {
    return next_symbol_s_ && sim_time_s + 1e-6 >= *next_symbol_s_;
}

FrameRecognizer::Due FrameRecognizer::begin_step(double sim_time_s, std::span<const AgentSample> agents) {
    const double period = models_.symbol_period_s;
    if (!next_symbol_s_) {
        rebuild(agents);
        gather(agents);
        previous_ = now_;
        have_previous_ = true;
        // Symbol steps fall on multiples of the period (plus the phase) in simulation time, wherever
        // the first frame falls: a recognizer that starts late, restarts, or sees a replay is in step
        // with the others.
        next_symbol_s_ = (std::floor((sim_time_s - phase_s_) / period + 1e-9) + 1.0) * period + phase_s_;
        return Due::no;
    }
    // Frame times are multiples of the physics step in floating point: allow a hair of slack.
    if (!steps_at(sim_time_s)) return Due::no;
    int periods = 0;
    while (*next_symbol_s_ <= sim_time_s + 1e-6) {
        *next_symbol_s_ += period;
        ++periods;
    }
    if (periods > 1) ++stretched_;
    rebuild(agents);
    gather(agents);
    if (!have_previous_) {
        // A new layout: this frame becomes the previous state of the next step.
        previous_ = now_;
        have_previous_ = true;
        ++steps_;
        return Due::new_layout;
    }
    return Due::recognize;
}

namespace {

/// Lists this long or longer are made over on cpu_threads() threads (at 10,000 ships seeing 150
/// each, 1.5 million pairs in view and 3.4 million intentions a step: kernels/PERF.md, 2026-12-24,
/// seventh session); shorter ones on the caller's.
constexpr std::size_t kParallelFrom = std::size_t{1} << 16;

/// body(lo, hi) over [0, count) in one piece per thread, or in one piece below kParallelFrom.
template <class Body>
void in_pieces(std::size_t count, Body&& body) {
    const int threads = count < kParallelFrom ? 1 : std::max(1, std::min(cpu_threads(), static_cast<int>(count >> 15)));
    if (threads == 1) {
        body(std::size_t{0}, count);
        return;
    }
#pragma omp parallel num_threads(threads)
    {
        const auto k = static_cast<std::size_t>(omp_get_thread_num());
        const auto of = static_cast<std::size_t>(omp_get_num_threads());
        body(count * k / of, count * (k + 1) / of);
    }
}

}  // namespace

bool FrameRecognizer::finish(std::span<const RecognizedPair> intents) {
    const std::size_t n = ids_.size();
    // Resized, not cleared and refilled: a step's list as long as the last one's costs no writes
    // before its own.
    recognitions_.resize(intents.size());
    in_pieces(intents.size(), [&](std::size_t lo, std::size_t hi) {
        for (std::size_t k = lo; k < hi; ++k) {
            const auto [ai, ti] = pair_agents(n, intents[k].pair);
            recognitions_[k] = {ids_[ai], ids_[ti], intents[k].result()};
        }
    });
    previous_.swap(now_);
    fresh_.clear();
    ++steps_;
    return true;
}

bool FrameRecognizer::observe(double sim_time_s, std::span<const AgentSample> agents,
                              const std::function<bool(std::uint32_t, std::uint32_t)>& pair_filter) {
    if (const Due due = begin_step(sim_time_s, agents); due != Due::recognize) return due == Due::new_layout;
    const std::size_t n = ids_.size();
    // The shard's actors are the core's already (apply_shard): a mask only for a pair filter, and
    // only over the shard's rows (the core does not observe the others').
    // (And for a step after ships arrived: their pairs have no state at the step before.)
    const bool masked = static_cast<bool>(pair_filter) || !fresh_.empty();
    if (masked && n > 1) {
        // Actor-major: row ai is the N−1 pairs of actor ai.
        mask_.resize(core_->pairs());
        for (std::size_t ai = 0; ai < n; ++ai) {
            std::uint8_t* row = mask_.data() + ai * (n - 1);
            if (ids_[ai] % shard_count_ != shard_index_) continue;
            const bool actor_fresh = !fresh_.empty() && fresh_[ai] != 0;
            for (std::size_t ti = 0; ti < n; ++ti) {
                if (ti == ai) continue;
                const bool fresh = actor_fresh || (!fresh_.empty() && fresh_[ti] != 0);
                row[ti > ai ? ti - 1 : ti] = !fresh && (!pair_filter || pair_filter(ids_[ai], ids_[ti])) ? 1 : 0;
            }
        }
    }
    return finish(core_->step(
        previous_, now_, masked && n > 1 ? std::span<const std::uint8_t>(mask_) : std::span<const std::uint8_t>()));
}

bool FrameRecognizer::observe(double sim_time_s, std::span<const AgentSample> agents,
                              std::span<const std::pair<std::uint32_t, std::uint32_t>> observed) {
    if (const Due due = begin_step(sim_time_s, agents); due != Due::recognize) return due == Due::new_layout;
    const std::size_t n = ids_.size();
    // The pairs in view as the core's pair indices: no N(N−1) mask here (the core marks its own, on
    // the card for CUDA), so a step's cost on the host is linear in the list.
    // Each listed pair at its own place (or kNotListed: another shard's actor, a ship not in the
    // layout, a ship and itself), then those left out taken out.
    constexpr std::uint32_t kNotListed = std::numeric_limits<std::uint32_t>::max();
    listed_.resize(observed.size());
    in_pieces(observed.size(), [&](std::size_t lo, std::size_t hi) {
        for (std::size_t k = lo; k < hi; ++k) {
            const auto& [actor, target] = observed[k];
            listed_[k] = kNotListed;
            if (shard_count_ > 1 && actor % shard_count_ != shard_index_) continue;
            const auto ai = index_of(actor), ti = index_of(target);
            if (!ai || !ti || *ai == *ti) continue;
            if (!fresh_.empty() && (fresh_[*ai] != 0 || fresh_[*ti] != 0)) continue;  // arrived this step
            listed_[k] = static_cast<std::uint32_t>(pair_index(n, *ai, *ti));
        }
    });
    std::erase(listed_, kNotListed);
    return finish(core_->step_listed(previous_, now_, listed_));
}

std::vector<Recognition> FrameRecognizer::all_pairs() const {
    std::vector<Recognition> out;
    if (core_->pairs() == 0) return out;
    const auto results = core_->all_results();
    out.reserve(results.size());
    for (const PairIntent& i : results) {
        const auto [ai, ti] = pair_agents(ids_.size(), i.pair);
        if (ids_[ai] % shard_count_ != shard_index_) continue;
        // As a step hands them out (the confidence to 1/65535), so that both views agree.
        out.push_back({ids_[ai], ids_[ti], i.model >= 0 ? recognized(i).result() : PairResult{}});
    }
    return out;
}

void FrameRecognizer::set_shard(std::uint32_t index, std::uint32_t count) {
    if (count == 0 || index >= count) {
        throw std::invalid_argument("shard " + std::to_string(index) + "/" + std::to_string(count) +
                                    ": the index must be below the count");
    }
    shard_index_ = index;
    shard_count_ = count;
    if (!ids_.empty()) apply_shard();
}

std::optional<std::size_t> FrameRecognizer::index_of(std::uint32_t id) const { return index_.find(id); }

std::optional<std::size_t> FrameRecognizer::pair_of(std::uint32_t actor, std::uint32_t target) const {
    const auto a = index_of(actor), t = index_of(target);
    if (actor == target || !a || !t || core_->pairs() == 0) return std::nullopt;
    return pair_index(ids_.size(), *a, *t);
}

std::optional<PairResult> FrameRecognizer::result(std::uint32_t actor, std::uint32_t target) const {
    if (!pair_of(actor, target)) return std::nullopt;
    const auto it = std::lower_bound(recognitions_.begin(), recognitions_.end(), std::pair{actor, target},
                                     [](const Recognition& r, const std::pair<std::uint32_t, std::uint32_t>& key) {
                                         return std::pair{r.actor, r.target} < key;
                                     });
    if (it != recognitions_.end() && it->actor == actor && it->target == target) return it->result;
    return PairResult{};
}

std::vector<double> FrameRecognizer::log_likelihoods(std::uint32_t actor, std::uint32_t target) const {
    const auto p = pair_of(actor, target);
    return p ? core_->log_likelihoods(*p) : std::vector<double>{};
}

int FrameRecognizer::last_symbol(std::uint32_t actor, std::uint32_t target) const {
    const auto p = pair_of(actor, target);
    return p ? core_->symbol(*p) : -1;
}

bool FrameRecognizer::manoeuvre_margin_bound(std::uint32_t actor, std::uint32_t target) const {
    const FilterConfig& f = models_.filter;
    if (f.mode != FilterConfig::Mode::forgetting || f.manoeuvre_margin <= 0.0) return false;
    const auto p = pair_of(actor, target);
    if (!p || core_->symbol(*p) < 0 || core_->symbol_count(*p) - 1 < f.manoeuvre_min_symbols) return false;
    const std::size_t a = *index_of(actor);  // pair_of found it
    if (a >= previous_.size() || a >= now_.size()) return false;
    // After the step: previous_ holds its states, now_ those of the step before (recognize()).
    return pair_math::manoeuvred(now_[a], previous_[a], manoeuvre_cos_turn(f), f.manoeuvre_speed_mps);
}

}  // namespace navint::kernels
