#pragma once
// Lock-step runs (`navint run --mode lockstep`, `navint-simulator --mode lockstep`): every service
// acknowledges the frames it finishes on navint/control/acks (those whose state says `lockstep`:
// the simulator waits for them), and the simulator steps frame k+1
// only once every service taking part has finished frame k. Nothing is skipped, every input of a
// frame is there before the frame is handled, so a run across processes gives the same intentions
// every time, and the same as the in-process evaluation (navint eval). A service that stops
// acknowledging (killed, stuck) releases the barrier after a timeout, with a warning, and takes
// part again once it acknowledges again.
//
// Who waits for what, frame k:
//   visibility  done when it has published the views of k;
//   recognizer  done when it has handled k (with the views of k on a symbol step); says the frame
//               of its newest intentions;
//   planner     follows the intentions: done when it has handled the newest intentions every
//               recognizer reported (with the state and views of their frame);
//   controller  done when it has handled k; says the sequence number of its last command, and the
//               simulator also waits until that command has arrived.

#include "navint/dds/participant.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace navint::dds {

/// How long a service in a lock-step run waits for another input of the frame it is on (the views
/// of a frame, the state of the planner's frame) before going on without it.
inline constexpr std::chrono::milliseconds lockstep_input_wait{1000};

/// Takes the newest valid sample of `reader` into `latest` (kept when none newer comes), waiting up
/// to `wait` for one of `frame` or later while the reader has a writer: a frame's other inputs may
/// still be on their way when a service starts on it.
template <class Sample, class Valid>
void take_newest_of_frame(Reader<Sample>& reader, std::optional<Sample>& latest, std::uint64_t frame,
                          std::chrono::milliseconds wait, Valid valid) {
    const auto until = std::chrono::steady_clock::now() + wait;
    while (true) {
        if (Sample s; reader.take_latest(s) && valid(s)) latest = std::move(s);
        if ((latest && latest->frame() >= frame) || reader.matched() == 0) return;
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
        if (left.count() <= 0) return;
        reader.wait_for_data(left);
    }
}

/// How often a service writes its announcement again until it finishes its first lock-step frame.
inline constexpr std::chrono::milliseconds lockstep_reannounce_every{5000};

/// A service's side.
class FrameAcker {
public:
    /// `reannounce_every`: the announcement is written again this often until the first done(), for
    /// a simulator that started later and missed the TRANSIENT_LOCAL history (Fast DDS 2.9 now and
    /// then does not deliver it to a late joiner: eProsima/Fast-DDS#3822, as with the world's map).
    FrameAcker(Participant& participant, std::string service, bool follows_intents = false,
               std::chrono::milliseconds reannounce_every = lockstep_reannounce_every);
    FrameAcker(const FrameAcker&) = delete;
    FrameAcker& operator=(const FrameAcker&) = delete;
    ~FrameAcker();

    /// Announces the service (frame -1); call when it starts.
    void announce();
    /// Frame `frame` is finished (call for the frames whose state says `lockstep`); `intents_frame`:
    /// a recognizer's newest intentions; `commands`: a controller's last command.
    void done(std::uint64_t frame, std::optional<std::uint64_t> intents_frame = std::nullopt,
              std::uint64_t commands = 0);
    /// Announcements written, the first and those written again.
    std::uint64_t announcements() const;

private:
    void reannounce();

    Writer<msg::FrameAck> writer_;
    std::chrono::milliseconds reannounce_every_;
    mutable std::mutex mutex_;  // writes of ack_ one at a time: no announcement after a frame's ack
    std::condition_variable wake_;
    msg::FrameAck ack_;
    bool announcing_ = false;  // announced, no frame finished since
    bool stopping_ = false;
    std::uint64_t announcements_ = 0;
    std::thread thread_;  // started by the first announce()
};

struct BarrierOptions {
    std::size_t services = 0;  // before frame 0, wait for this many services to announce themselves
    double join_timeout_s = 60.0;
    double timeout_s = 2.0;  // a service that has not finished a frame this long after it is left out
};

/// The simulator's side.
class FrameBarrier {
public:
    /// Whether every command of `source` up to `sequence` has arrived (the controller's acknowledgement
    /// names its last command).
    using CommandsArrived = std::function<bool(const std::string& source, std::uint64_t sequence)>;

    FrameBarrier(Participant& participant, BarrierOptions options, CommandsArrived commands_arrived);
    FrameBarrier(const FrameBarrier&) = delete;
    FrameBarrier& operator=(const FrameBarrier&) = delete;

    /// Before frame 0: waits for `services` announcements; false (and a warning) on timeout.
    bool wait_for_services();
    /// Blocks until every service taking part has finished `frame`; after the timeout, leaves out
    /// those that have not (warned, counted in releases()).
    void wait(std::uint64_t frame);
    /// Wakes wait() to look again (a command arrived).
    void notify();

    std::uint64_t releases() const;
    struct Service {
        std::string name;
        std::int64_t frame = -1;  // the newest it finished (-1: none yet)
        bool live = true;         // false while left out
        bool operator==(const Service&) const = default;
    };
    /// The services heard so far, by name.
    std::vector<Service> services() const;

private:
    struct Member {
        msg::FrameAck ack;
        bool live = true;         // false once left out, until it acknowledges again
        bool from_start = false;  // announced before frame 0: takes part in frame 0
    };
    void on_ack(const msg::FrameAck& ack);
    /// Under the lock: the services that have not finished `frame`.
    std::vector<std::string> pending(std::uint64_t frame) const;

    BarrierOptions options_;
    CommandsArrived commands_arrived_;
    mutable std::mutex mutex_;
    std::condition_variable changed_;
    std::map<std::string, Member> members_;
    bool started_ = false;
    std::uint64_t releases_ = 0;
    Reader<msg::FrameAck> reader_;  // last: its callback uses everything above
};

}  // namespace navint::dds
