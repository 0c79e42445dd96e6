#pragma once
// World-state frames taken on Fast DDS's thread and processed on a worker thread of their own,
// newest first: a frame still waiting when a newer one arrives is replaced (counted as dropped), so
// a slow service skips frames and never slows the simulator. Frames with non-finite poses or going
// backwards are refused and counted. The services that consume navint/world/state share this.

#include "world.h"

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace navint::dds {

/// Whether a frame's time and every pose in it are finite (and the time not negative).
bool valid_frame(const msg::WorldState& frame);

struct FrameCounts {
    std::uint64_t received = 0;
    std::uint64_t dropped = 0;  // never processed: replaced by a newer one, or never received
    std::uint64_t bad = 0;      // non-finite, or out of order (ignored)
    std::uint64_t failed = 0;   // processing threw (logged: the first, then at powers of two); the service goes on
};

/// A service's statistics (frames_received, frames_dropped, bad_samples) from its worker's counts.
template <class Stats>
void set_frame_counts(Stats& stats, const FrameCounts& counts) {
    stats.frames_received = counts.received;
    stats.frames_dropped = counts.dropped;
    stats.bad_samples = counts.bad;
    stats.frames_failed = counts.failed;
}

class FrameWorker {
public:
    using Process = std::function<void(const msg::WorldState&)>;
    /// `name` prefixes the warnings; `process` runs on the worker thread, one frame at a time.
    FrameWorker(std::string name, Process process);
    FrameWorker(const FrameWorker&) = delete;
    FrameWorker& operator=(const FrameWorker&) = delete;
    ~FrameWorker();

    void start();
    /// Stops the worker after the frame in hand; frames offered later are counted and dropped.
    void stop();
    /// From the reader's callback.
    void offer(const msg::WorldState& frame);
    FrameCounts counts() const;

private:
    void run();

    std::string name_;
    Process process_;
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::optional<msg::WorldState> pending_;
    std::optional<std::uint64_t> last_seen_, last_done_;
    FrameCounts counts_;
    bool stop_ = false;
    std::thread thread_;
};

}  // namespace navint::dds
