#include "navint/dds/frame_worker.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <exception>

namespace navint::dds {

bool valid_frame(const msg::WorldState& s) {
    if (!std::isfinite(s.sim_time_s()) || s.sim_time_s() < 0.0) return false;
    for (const auto& a : s.agents()) {
        if (!std::isfinite(a.x_m()) || !std::isfinite(a.y_m()) || !std::isfinite(a.heading_rad()) ||
            !std::isfinite(a.speed_mps())) {
            return false;
        }
    }
    return true;
}

bool valid_views(const msg::Views& v) {
    if (!std::isfinite(v.sim_time_s()) || v.sim_time_s() < 0.0) return false;
    for (const auto& o : v.views()) {
        for (const auto& c : o.visible()) {
            if (!std::isfinite(c.range_m()) || !std::isfinite(c.bearing_rad())) return false;
        }
        for (const auto& l : o.lost()) {
            if (!std::isfinite(l.projected().x_m()) || !std::isfinite(l.projected().y_m()) ||
                !std::isfinite(l.heading_rad()) || !std::isfinite(l.speed_mps()) ||
                !std::isfinite(l.last_seen_sim_time_s())) {
                return false;
            }
        }
    }
    return true;
}

bool ViewsFilter::accept(const msg::Views& v) {
    if (valid_views(v) && (!newest_ || v.frame() >= *newest_)) {
        newest_ = v.frame();
        return true;
    }
    const auto bad = ++refused_;
    if ((bad & (bad - 1)) == 0) {
        spdlog::warn("{}: ignored views #{} (frame {}): non-finite or older than frame {}", service_, bad, v.frame(),
                     newest_.value_or(0));
    }
    return false;
}

FrameWorker::FrameWorker(std::string name, Process process) : name_(std::move(name)), process_(std::move(process)) {}

FrameWorker::~FrameWorker() { stop(); }

void FrameWorker::start() {
    std::lock_guard lock(mutex_);
    if (thread_.joinable()) return;
    stop_ = false;
    thread_ = std::thread([this] { run(); });
}

void FrameWorker::stop() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void FrameWorker::offer(const msg::WorldState& s) {
    std::lock_guard lock(mutex_);
    ++counts_.received;
    if (!valid_frame(s) || (last_seen_ && s.frame() <= *last_seen_)) {
        const auto bad = ++counts_.bad;
        if ((bad & (bad - 1)) == 0) {
            spdlog::warn("{}: ignored world state #{} (frame {}): non-finite or out of order", name_, bad, s.frame());
        }
        return;
    }
    last_seen_ = s.frame();
    pending_ = s;  // replaces an unprocessed older frame: the worker takes the newest
    wake_.notify_one();
}

FrameCounts FrameWorker::counts() const {
    std::lock_guard lock(mutex_);
    return counts_;
}

void FrameWorker::run() {
    msg::WorldState frame;
    while (true) {
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [this] { return stop_ || pending_.has_value(); });
            if (stop_) return;
            frame = std::move(*pending_);
            pending_.reset();
            // Frames never processed: replaced by a newer one before the worker got to them, or
            // never received at all.
            if (last_done_ && frame.frame() > *last_done_ + 1) counts_.dropped += frame.frame() - *last_done_ - 1;
            last_done_ = frame.frame();
        }
        // A frame the service cannot process (a layout too large for the memory there is, say)
        // is counted and logged, and the worker goes on with the next: it may fit again.
        try {
            process_(frame);
        } catch (const std::exception& e) {
            std::uint64_t failed = 0;
            {
                std::lock_guard lock(mutex_);
                failed = ++counts_.failed;
            }
            if ((failed & (failed - 1)) == 0)
                spdlog::error("{}: could not process frame {} (failure #{}): {}", name_, frame.frame(), failed,
                              e.what());
        }
    }
}

}  // namespace navint::dds
