#include "navint/dds/lockstep.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace navint::dds {

FrameAcker::FrameAcker(Participant& participant, std::string service, bool follows_intents,
                       std::chrono::milliseconds reannounce_every)
    : writer_(participant.writer(topics::lockstep_acks)), reannounce_every_(reannounce_every) {
    ack_.service(std::move(service));
    ack_.frame(-1);
    ack_.intents_frame(-1);
    ack_.follows_intents(follows_intents);
    ack_.commands(0);
}

FrameAcker::~FrameAcker() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void FrameAcker::announce() {
    std::lock_guard lock(mutex_);
    writer_.write(ack_);
    ++announcements_;
    announcing_ = true;
    if (!thread_.joinable() && reannounce_every_.count() > 0) thread_ = std::thread([this] { reannounce(); });
}

void FrameAcker::reannounce() {
    std::unique_lock lock(mutex_);
    while (!stopping_) {
        wake_.wait_for(lock, reannounce_every_, [this] { return stopping_; });
        if (stopping_) return;
        if (!announcing_) continue;
        writer_.write(ack_);
        ++announcements_;
    }
}

void FrameAcker::done(std::uint64_t frame, std::optional<std::uint64_t> intents_frame, std::uint64_t commands) {
    std::lock_guard lock(mutex_);
    announcing_ = false;
    ack_.frame(static_cast<std::int64_t>(frame));
    if (intents_frame) ack_.intents_frame(static_cast<std::int64_t>(*intents_frame));
    ack_.commands(commands);
    writer_.write(ack_);
}

std::uint64_t FrameAcker::announcements() const {
    std::lock_guard lock(mutex_);
    return announcements_;
}

FrameBarrier::FrameBarrier(Participant& participant, BarrierOptions options, CommandsArrived commands_arrived)
    : options_(options),
      commands_arrived_(std::move(commands_arrived)),
      reader_(participant.reader(topics::lockstep_acks, [this](const msg::FrameAck& a) { on_ack(a); })) {}

void FrameBarrier::on_ack(const msg::FrameAck& ack) {
    {
        std::lock_guard lock(mutex_);
        auto [it, fresh] = members_.try_emplace(ack.service());
        Member& m = it->second;
        // The same announcement again (written again for a late simulator): nothing changes, so a
        // service still on its way to frame 0 is waited for, and one left out stays out.
        if (!fresh && ack.frame() < 0 && m.ack.frame() < 0) return;
        if (fresh) {
            spdlog::info("lockstep: '{}' takes part{}", ack.service(),
                         started_ ? " (joined during the run: from the first frame it finishes)" : "");
        } else if (!m.live) {
            spdlog::info("lockstep: '{}' acknowledges again (frame {}); it takes part again", ack.service(),
                         ack.frame());
            m.live = true;
        }
        m.ack = ack;
        // A service (re)started during the run has not seen the frame the barrier is on: it takes
        // part from the first frame it finishes.
        if (started_ && ack.frame() < 0) m.from_start = false;
    }
    changed_.notify_all();
}

void FrameBarrier::notify() {
    { std::lock_guard lock(mutex_); }  // a waiter between its check and its wait sees the change
    changed_.notify_all();
}

bool FrameBarrier::wait_for_services() {
    std::unique_lock lock(mutex_);
    const auto timeout = std::chrono::duration<double>(options_.join_timeout_s);
    const bool all = changed_.wait_for(lock, timeout, [this] { return members_.size() >= options_.services; });
    if (!all) {
        spdlog::warn("lockstep: only {} of {} services announced themselves within {:.0f} s; starting anyway",
                     members_.size(), options_.services, options_.join_timeout_s);
    }
    return all;
}

std::vector<std::string> FrameBarrier::pending(std::uint64_t frame) const {
    const auto k = static_cast<std::int64_t>(frame);
    std::int64_t newest_intents = -1;
    for (const auto& [name, m] : members_) {
        if (m.live && !m.ack.follows_intents()) newest_intents = std::max(newest_intents, m.ack.intents_frame());
    }
    std::vector<std::string> out;
    for (const auto& [name, m] : members_) {
        if (!m.live || (m.ack.frame() < 0 && !m.from_start)) continue;  // joined mid-run: from its first frame
        const bool done = m.ack.follows_intents() ? m.ack.frame() >= newest_intents
                                                  : m.ack.frame() >= k && (m.ack.commands() == 0 ||
                                                                           commands_arrived_(name, m.ack.commands()));
        if (!done) out.push_back(name);
    }
    return out;
}

void FrameBarrier::wait(std::uint64_t frame) {
    std::unique_lock lock(mutex_);
    if (!started_) {
        started_ = true;
        for (auto& [name, m] : members_) m.from_start = true;
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                                 std::chrono::duration<double>(options_.timeout_s));
    std::vector<std::string> left = pending(frame);
    while (!left.empty()) {
        if (changed_.wait_until(lock, deadline) == std::cv_status::timeout) {
            left = pending(frame);
            if (left.empty()) return;
            std::string names;
            for (const std::string& name : left) {
                members_[name].live = false;
                names += (names.empty() ? "'" : ", '") + name + "'";
            }
            ++releases_;
            spdlog::warn(
                "lockstep: frame {}: {} did not finish it within {:.1f} s; stepping on without {} (it takes part "
                "again when it acknowledges a frame)",
                frame, names, options_.timeout_s, left.size() == 1 ? "it" : "them");
            return;
        }
        left = pending(frame);
    }
}

std::uint64_t FrameBarrier::releases() const {
    std::lock_guard lock(mutex_);
    return releases_;
}

std::vector<FrameBarrier::Service> FrameBarrier::services() const {
    std::lock_guard lock(mutex_);
    std::vector<Service> out;
    for (const auto& [name, m] : members_) out.push_back({name, m.ack.frame(), m.live});
    return out;
}

}  // namespace navint::dds
