#include "navint/kernels/frame_recognizer.hpp"

#include <algorithm>
#include <cmath>

namespace navint::kernels {

FrameRecognizer::FrameRecognizer(ModelSet models, BackendKind backend)
    : FrameRecognizer(models, make_backend(backend, models)) {}

FrameRecognizer::FrameRecognizer(ModelSet models, std::unique_ptr<RecognizerBackend> backend)
    : models_(std::move(models)), backend_(std::move(backend)) {}

void FrameRecognizer::rebuild_pairs(std::span<const AgentSample> agents) {
    std::vector<std::uint32_t> ids;
    ids.reserve(agents.size());
    for (const auto& a : agents) ids.push_back(a.id);
    std::sort(ids.begin(), ids.end());
    if (ids == ids_) return;
    // New layout: keep nothing (a new or vanished ship changes the pair set; simplest correct choice).
    ids_ = std::move(ids);
    recognitions_.clear();
    slot_of_.clear();
    for (std::uint32_t actor : ids_) {
        for (std::uint32_t target : ids_) {
            if (actor == target) continue;
            slot_of_.emplace(std::pair{actor, target}, recognitions_.size());
            recognitions_.push_back({actor, target, {}});
        }
    }
    symbols_.assign(recognitions_.size(), -1);
    backend_->resize(recognitions_.size());
}

bool FrameRecognizer::observe(double sim_time_s, std::span<const AgentSample> agents,
                              const std::function<bool(std::uint32_t, std::uint32_t)>& pair_filter) {
    const double period = models_.symbol_period_s;
    if (!next_symbol_s_) {
        rebuild_pairs(agents);
        for (const auto& a : agents) previous_[a.id] = a.kinematics;
        next_symbol_s_ = sim_time_s + period;
        return false;
    }
    // Half a frame of slack: at 30 Hz, frame times are multiples of 1/30 s in floating point.
    if (sim_time_s + 1e-6 < *next_symbol_s_) return false;
    int periods = 0;
    while (*next_symbol_s_ <= sim_time_s + 1e-6) {
        *next_symbol_s_ += period;
        ++periods;
    }
    if (periods > 1) ++stretched_;
    rebuild_pairs(agents);
    std::map<std::uint32_t, const Kinematics*> now;
    for (const auto& a : agents) now[a.id] = &a.kinematics;
    for (std::size_t slot = 0; slot < recognitions_.size(); ++slot) {
        const auto& r = recognitions_[slot];
        const auto pa = previous_.find(r.actor);
        const auto pt = previous_.find(r.target);
        const bool known = pa != previous_.end() && pt != previous_.end();
        const bool in_range = models_.max_range_m <= 0.0 ||
                              distance(now[r.actor]->position, now[r.target]->position) <= models_.max_range_m;
        if (known && !in_range && backend_->symbol_counts()[slot] > 0)
            backend_->reset_pair(slot);  // out of range: forget
        const bool observed = known && in_range && (!pair_filter || pair_filter(r.actor, r.target));
        symbols_[slot] =
            observed ? symbolize(models_.features, pa->second, pt->second, *now[r.actor], *now[r.target]) : -1;
    }
    backend_->step(symbols_);
    const auto ll = backend_->log_likelihoods();
    const auto counts = backend_->symbol_counts();
    const std::size_t nm = models_.models.size();
    for (std::size_t slot = 0; slot < recognitions_.size(); ++slot) {
        recognitions_[slot].result = select(models_, ll.subspan(slot * nm, nm), counts[slot]);
    }
    previous_.clear();
    for (const auto& a : agents) previous_[a.id] = a.kinematics;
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
