#pragma once
// navint-visibility as a component: each ship's local view, from navint/world/map, navint/world/agents
// and navint/world/state to navint/visibility/views, one sample per frame processed. Frames are
// taken on Fast DDS's thread and processed on the service's own, newest first: a slow service skips
// frames (counted) and never slows the simulator. Frames that arrive before the map and the agent
// list are counted and skipped.

#include "navint/visibility/visibility.hpp"

#include <cstdint>
#include <memory>

namespace navint::dds {
class Participant;
}

namespace navint::visibility {

struct VisibilityStats {
    std::uint64_t frames_received = 0;
    std::uint64_t frames_processed = 0;
    std::uint64_t frames_dropped = 0;       // skipped to a newer one, or lost
    std::uint64_t frames_before_world = 0;  // arrived before the map and agent list
    std::uint64_t world_repeated = 0;       // copies of the map or agent list in use (the simulator's), ignored
    std::uint64_t bad_samples = 0;          // non-finite poses, frames going backwards
    std::uint64_t frames_failed = 0;        // processing threw (logged); the service went on
    std::uint64_t publications = 0;
};

class VisibilityService {
public:
    explicit VisibilityService(dds::Participant& participant, VisibilityOptions options = {});
    VisibilityService(const VisibilityService&) = delete;
    VisibilityService& operator=(const VisibilityService&) = delete;
    ~VisibilityService();

    void start();
    void stop();
    VisibilityStats stats() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace navint::visibility
