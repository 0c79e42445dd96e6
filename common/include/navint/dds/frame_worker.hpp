#pragma once
// World-state frames taken on Fast DDS's thread and processed on a worker thread of their own,
// newest first: a frame still waiting when a newer one arrives is replaced (counted as dropped), so
// a slow service skips frames and never slows the simulator. Frames with non-finite poses or going
// backwards are refused and counted. The services that consume navint/world/state share this, and
// those that read navint/visibility/views the filter of views.

#include "visibility.h"
#include "world.h"

#include <atomic>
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

/// Whether the views' time and every number in them are finite (and the time not negative).
bool valid_views(const msg::Views& views);

/// The views a service takes: refuses (counts, and warns at the 1st, 2nd, 4th … refusal) views that
/// are not valid or older than the newest it accepted. For take_newest_of_frame's `valid`.
class ViewsFilter {
public:
    explicit ViewsFilter(std::string service) : service_(std::move(service)) {}
    /// True: the views may be used (and are the newest accepted now).
    bool accept(const msg::Views& views);
    std::uint64_t refused() const { return refused_.load(); }

private:
    std::string service_;
    std::optional<std::uint64_t> newest_;  // the caller's thread only
    std::atomic<std::uint64_t> refused_{0};
};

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
