#pragma once
// navint-simulator as a component: steps a World at a fixed rate and publishes map, agent info,
// one state sample per frame and alerts; applies commands from navint/control/commands.

#include "navint/common/scenario.hpp"

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string_view>

namespace navint::dds {
class Participant;
}

namespace navint::sim {

/// realtime: paced by the wall clock; fast: as fast as it can; lockstep: as fast as every service
/// finishes each frame (navint/dds/lockstep.hpp), so that runs across processes are reproducible.
enum class PacingMode : std::uint8_t { realtime, fast, lockstep };

/// Parses "realtime", "fast" or "lockstep"; throws ConfigError otherwise.
PacingMode pacing_mode_from_string(std::string_view name);
const char* to_string(PacingMode mode);

struct SimulatorOptions {
    PacingMode mode = PacingMode::realtime;
    double time_scale = 1.0;                  // realtime only: 2.0 runs twice as fast as the wall clock
    std::optional<double> duration_s;         // stop after this much simulated time (default: the scenario's, if set)
    std::optional<std::uint64_t> max_frames;  // stop after this many frames
    std::optional<std::filesystem::path> save_path;  // write the world as a scenario when stopping
    // Before the first step, wait (up to `match_timeout_s`) for this many world-state readers and
    // command writers, so that a controller started alongside steers from frame 0.
    std::size_t wait_for_state_readers = 0;
    std::size_t wait_for_command_writers = 0;
    double match_timeout_s = 10.0;
    // Lock-step: before frame 0, wait (up to `match_timeout_s`) for this many services to announce
    // themselves; a service that has not finished a frame `lockstep_timeout_s` after it is left out.
    std::size_t lockstep_services = 0;
    double lockstep_timeout_s = 2.0;
    // The map and the ships' list (TRANSIENT_LOCAL) are written again every this many wall-clock
    // seconds while stepping (0: at the start only): Fast DDS 2.9 now and then does not deliver a
    // writer's history to a reader that joins later (eProsima/Fast-DDS#3822). Readers that have
    // them ignore a copy equal to what they have.
    double republish_world_s = 5.0;
};

struct SimulatorStats {
    std::uint64_t frames = 0;
    double sim_time_s = 0.0;
    std::uint64_t alerts = 0;
    std::uint64_t commands_applied = 0;
    std::uint64_t commands_rejected = 0;
    std::uint64_t commands_missed = 0;  // sequence numbers of a source, after its first command, never received
    std::uint64_t late_frames = 0;      // realtime frames that started behind schedule
    std::uint64_t failed_writes = 0;
    std::uint64_t lockstep_releases = 0;  // lock-step frames stepped without a service that had not finished
    std::uint64_t world_republished = 0;  // times the map and ships' list were written again
    bool finished = false;                // reached its duration or frame limit
};

class SimulatorService {
public:
    SimulatorService(dds::Participant& participant, Scenario scenario, SimulatorOptions options = {});
    SimulatorService(const SimulatorService&) = delete;
    SimulatorService& operator=(const SimulatorService&) = delete;
    ~SimulatorService();

    /// Publishes map and agent info, then steps on its own thread.
    void start();
    /// Stops stepping (idempotent); writes the --save file if one was asked for.
    void stop();
    bool finished() const;
    SimulatorStats stats() const;
    /// Deterministic hash of the current world state (see World::state_hash).
    std::uint64_t state_hash() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace navint::sim
