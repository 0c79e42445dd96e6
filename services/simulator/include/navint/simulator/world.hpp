#pragma once
// The simulation engine (no DDS): ECSLENT-like ship kinematics at a fixed step, waypoint
// navigation, scripted orders, Bullet collision detection against ships and land, and the
// maritime-law checks. Deterministic: the same scenario gives the same trajectories bit for bit.

#include "navint/common/geometry.hpp"
#include "navint/common/scenario.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace navint::sim {

struct AgentState {
    Vec2 position;
    double heading_rad = 0.0;
    double speed_mps = 0.0;
    double turn_rate_radps = 0.0;  // applied in the last step
    bool aground = false;
};

/// What an agent is told to do: follow a route, or hold a heading; optionally at a new speed.
struct Command {
    std::vector<Vec2> waypoints;
    bool loop = false;
    std::optional<double> heading_rad;
    std::optional<double> speed_mps;
};

enum class EventKind : std::uint8_t { restricted_zone, wake_zone, collision, aground };

/// Edge-triggered: raised when a condition starts (active) and when it ends (!active).
struct Event {
    EventKind kind = EventKind::collision;
    bool active = true;
    std::uint32_t subject = 0;  // the non-navy ship, or the lower id of two hulls, or the grounded ship
    std::uint32_t other = 0;    // the naval vessel, or the other hull (0 for land)
    double distance_m = 0.0;
    double speed_mps = 0.0;
};

const char* to_string(EventKind kind);

class World {
public:
    /// Builds the world; throws Error when the scenario cannot be simulated.
    explicit World(Scenario scenario);
    World(World&&) noexcept;
    World& operator=(World&&) noexcept;
    ~World();

    /// Queues a command for the agent with this id, applied at the start of the next step.
    /// Returns false (and ignores it) for an unknown agent or a non-finite value.
    bool command(std::uint32_t agent_id, const Command& command);

    /// Advances one fixed step: orders and commands, navigation, kinematics, collisions, law checks.
    void step();

    std::uint64_t frame() const;
    double sim_time_s() const;
    double time_step_s() const;
    const Scenario& scenario() const;
    /// Per agent, in the scenario's agent order.
    std::span<const AgentState> states() const;
    /// Events raised by the last step.
    std::span<const Event> events() const;
    /// Index of an agent in states(), if it exists.
    std::optional<std::size_t> index_of(std::uint32_t agent_id) const;
    /// FNV-1a hash of every agent's state bits, to compare runs.
    std::uint64_t state_hash() const;
    /// The current world as a scenario that starts here: current poses as start states, the
    /// remaining routes and the orders still to come (times relative to now).
    Scenario snapshot() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace navint::sim
