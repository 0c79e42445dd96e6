#include "navint/kernels/frame_recognizer.hpp"

#include <algorithm>
#include <cmath>

namespace navint::kernels {

FrameRecognizer::FrameRecognizer(ModelSet models, BackendKind backend)
    : FrameRecognizer(models, make_backend(backend, models)) {}

FrameRecognizer::FrameRecognizer(ModelSet models, std::unique_ptr<RecognizerBackend> backend)
    : models_(std::move(models)), backend_(std::move(backend)) {}

bool FrameRecognizer::rebuild_pairs(std::span<const AgentSample> agents) {
    bool same = agents.size() == ids_.size();
    for (std::size_t i = 0; same && i < agents.size(); ++i) {
        same = std::binary_search(ids_.begin(), ids_.end(), agents[i].id);
    }
    if (same) return false;
    // A ship appeared or vanished: new slots, all histories reset (the simplest correct choice; it
    // costs every pair one symbol step).
    ids_.clear();
    for (const auto& a : agents) ids_.push_back(a.id);
    std::sort(ids_.begin(), ids_.end());
    ids_.erase(std::unique(ids_.begin(), ids_.end()), ids_.end());
    recognitions_.clear();
    slot_agents_.clear();
    slot_of_.clear();
    for (std::size_t ai = 0; ai < ids_.size(); ++ai) {
        for (std::size_t ti = 0; ti < ids_.size(); ++ti) {
            if (ai == ti) continue;
            slot_of_.emplace(std::pair{ids_[ai], ids_[ti]}, recognitions_.size());
            recognitions_.push_back({ids_[ai], ids_[ti], {}});
            slot_agents_.emplace_back(ai, ti);
        }
    }
    symbols_.assign(recognitions_.size(), -1);
    previous_.assign(ids_.size(), {});
    now_.assign(ids_.size(), {});
    have_previous_ = false;
    backend_->resize(recognitions_.size());
    return true;
}

void FrameRecognizer::gather(std::span<const AgentSample> agents) {
    for (const auto& a : agents) {
        const auto it = std::lower_bound(ids_.begin(), ids_.end(), a.id);
        now_[static_cast<std::size_t>(it - ids_.begin())] = a.kinematics;
    }
}

bool FrameRecognizer::observe(double sim_time_s, std::span<const AgentSample> agents,
                              const std::function<bool(std::uint32_t, std::uint32_t)>& pair_filter) {
    const double period = models_.symbol_period_s;
    if (!next_symbol_s_) {
        rebuild_pairs(agents);
        gather(agents);
        previous_ = now_;
        have_previous_ = true;
        next_symbol_s_ = sim_time_s + period;
        return false;
    }
    // Frame times are multiples of the physics step in floating point: allow a hair of slack.
    if (sim_time_s + 1e-6 < *next_symbol_s_) return false;
    int periods = 0;
    while (*next_symbol_s_ <= sim_time_s + 1e-6) {
        *next_symbol_s_ += period;
        ++periods;
    }
    if (periods > 1) ++stretched_;
    rebuild_pairs(agents);
    gather(agents);
    for (std::size_t slot = 0; slot < recognitions_.size(); ++slot) {
        const auto& r = recognitions_[slot];
        const auto [ai, ti] = slot_agents_[slot];
        const Kinematics& actor = now_[ai];
        const Kinematics& target = now_[ti];
        const bool in_range =
            models_.max_range_m <= 0.0 || distance(actor.position, target.position) <= models_.max_range_m;
        if (!in_range && backend_->symbol_counts()[slot] > 0) backend_->reset_pair(slot);  // out of range: forget
        const bool moving = actor.speed_mps >= models_.min_actor_speed_mps;
        const bool observed = have_previous_ && in_range && moving && (!pair_filter || pair_filter(r.actor, r.target));
        symbols_[slot] = observed ? symbolize(models_.features, previous_[ai], previous_[ti], actor, target) : -1;
    }
    backend_->step(symbols_);
    const auto ll = backend_->log_likelihoods();
    const auto counts = backend_->symbol_counts();
    const std::size_t nm = models_.models.size();
    for (std::size_t slot = 0; slot < recognitions_.size(); ++slot) {
        recognitions_[slot].result = select(models_, ll.subspan(slot * nm, nm), counts[slot]);
    }
    previous_.swap(now_);
    have_previous_ = true;
    ++steps_;
    return true;
}

std::optional<PairResult> FrameRecognizer::result(std::uint32_t actor, std::uint32_t target) const {
    const auto it = slot_of_.find({actor, target});
    if (it == slot_of_.end()) return std::nullopt;
    return recognitions_[it->second].result;
}

std::span<const double> FrameRecognizer::log_likelihoods(std::uint32_t actor, std::uint32_t target) const {
    const auto it = slot_of_.find({actor, target});
    if (it == slot_of_.end()) return {};
    const std::size_t nm = models_.models.size();
    return backend_->log_likelihoods().subspan(it->second * nm, nm);
}

}  // namespace navint::kernels
