#pragma once
// navint-planner as a component: the plan recognizer (planner.hpp) over DDS. It subscribes to
// navint/world/agents (which ships are naval vessels), navint/world/state (poses), navint/visibility/
// views (hiding), navint/alerts (the simulator's law violations) and navint/intent/low from every
// recognizer shard; a recognition frame is processed once every shard of it has arrived (or a newer
// frame starts, and then with the shards it has, counted as incomplete). It publishes
// navint/intent/high (every node's activation, detected plans with their members, threat per naval
// vessel) and, on navint/alerts, group formed / broken, hiding and plan detected. Intent samples
// that make no sense (non-finite time, shard outside its count, frames going backwards, unknown
// ships) are dropped and counted. Processing runs on the service's own thread, newest frame first.

#include "navint/planner/planner.hpp"

#include <cstdint>
#include <memory>

namespace navint::dds {
class Participant;
}

namespace navint::planner {

struct PlannerStats {
    std::uint64_t intent_samples = 0;        // navint/intent/low samples received
    std::uint64_t frames_processed = 0;      // recognition frames stepped through the networks
    std::uint64_t frames_incomplete = 0;     // processed without every shard (a newer frame came first)
    std::uint64_t frames_dropped = 0;        // never processed: a newer complete frame replaced them
    std::uint64_t frames_before_agents = 0;  // arrived before the agent list (skipped)
    std::uint64_t agent_lists_repeated = 0;  // copies of the agent list in use (the simulator's), ignored
    std::uint64_t bad_samples = 0;           // dropped: non-finite, shard out of range, out of order
    std::uint64_t bad_views = 0;             // views dropped: non-finite, or older than the newest taken
    std::uint64_t unknown_ships = 0;         // pairs naming ships not in the agent list (ignored)
    std::uint64_t publications = 0;
    std::uint64_t alerts = 0;
    // Where a processed frame's time goes, summed over the frames processed (seconds): its inputs
    // (the newest state and views taken, the poses and the intentions made into a PlannerFrame), the
    // planner's step, and publishing navint/intent/high and the alerts.
    double inputs_s = 0.0;
    double step_s = 0.0;
    double publish_s = 0.0;
    PlannerStepTimes step_parts;  // the step's time by part, summed likewise
};

class PlannerService {
public:
    PlannerService(dds::Participant& participant, NetworkSet networks, PlannerOptions options = {});
    PlannerService(const PlannerService&) = delete;
    PlannerService& operator=(const PlannerService&) = delete;
    ~PlannerService();

    void start();
    void stop();
    PlannerStats stats() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace navint::planner
