#pragma once
// Behaviours ships act out toward each other (approach, pass, overtake, follow, intercept, hide,
// group join, loiter, transit), with no DDS inside. Each behaviour turns the current states into a
// steering command (heading and speed, or a route) and reports the ground-truth label while it runs.
// The Director runs the behaviour orders of a scenario; the controller service and in-process runs
// (generators, evaluation) both use it, so they steer identically.

#include "navint/common/geometry.hpp"
#include "navint/common/intention.hpp"
#include "navint/common/scenario.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace navint::behaviours {

struct ShipState {
    std::uint32_t id = 0;
    Vec2 position;
    double heading_rad = 0.0;
    double speed_mps = 0.0;

    Vec2 velocity() const { return heading_vector(heading_rad) * speed_mps; }
};

/// What a behaviour asks of its ship (the shape of a navint/control/commands sample).
struct Steer {
    std::vector<Vec2> waypoints;  // a route (transit, loiter); otherwise empty
    bool loop = false;
    std::optional<double> heading_rad;
    std::optional<double> speed_mps;

    friend bool operator==(const Steer&, const Steer&) = default;
};

/// The states of every ship this frame, by id.
class Situation {
public:
    Situation(double sim_time_s, std::span<const ShipState> ships);
    double sim_time_s() const { return sim_time_s_; }
    const ShipState* find(std::uint32_t id) const;

private:
    double sim_time_s_;
    std::span<const ShipState> ships_;
    std::vector<std::pair<std::uint32_t, std::size_t>> index_;  // sorted by id
};

class Behaviour {
public:
    virtual ~Behaviour() = default;
    /// The steering for this frame; nullopt: nothing new to say (e.g. a route already given).
    virtual std::optional<Steer> update(const ShipState& self, const Situation& situation) = 0;
    /// True once the behaviour's intention is fulfilled (pass completed, target intercepted...):
    /// its label closes and the ship keeps its last command.
    bool complete() const { return complete_; }

protected:
    void mark_complete() { complete_ = true; }

private:
    bool complete_ = false;
};

/// Makes the behaviour an order describes, for the given actor.
std::unique_ptr<Behaviour> make_behaviour(const BehaviourSpec& spec, const AgentSpec& actor, const Scenario& scenario);

/// The steering command of line-of-sight guidance onto the line through `point` along `direction`:
/// head for the point `lookahead_m` ahead of one's projection on the line.
double line_of_sight_heading(Vec2 self, Vec2 point, Vec2 direction, double lookahead_m);

/// The earliest point where a ship at `self` moving at `speed_mps` meets a target at `target`
/// moving with `target_velocity`, if it can.
std::optional<Vec2> intercept_point(Vec2 self, double speed_mps, Vec2 target, Vec2 target_velocity);

struct AgentCommand {
    std::uint32_t agent = 0;
    Steer steer;
};

/// Runs the behaviour orders of a scenario over time and keeps the ground-truth labels.
class Director {
public:
    explicit Director(Scenario scenario);
    Director(const Director&) = delete;
    Director& operator=(const Director&) = delete;

    /// Call once per frame with that frame's states; returns the commands that changed since the
    /// last call (so sending them over DDS or applying them in-process is the same).
    const std::vector<AgentCommand>& update(double sim_time_s, std::span<const ShipState> ships);

    /// Forgets what was last sent to `agent`, so the next update sends its behaviour's command again
    /// (after something else, e.g. a reaction, steered it for a while).
    void resend(std::uint32_t agent);

    /// Every label so far, in the order they started; open ones have no end yet.
    const std::vector<TruthLabel>& labels() const { return labels_; }
    /// Whether the last update opened or closed a label.
    bool labels_changed() const { return labels_changed_; }
    /// Whether any agent has behaviour orders (if not, the simulator's own orders suffice).
    bool has_behaviours() const { return !agents_.empty(); }

private:
    struct Running {
        const AgentSpec* spec = nullptr;
        const AgentPlan* plan = nullptr;
        std::size_t next_order = 0;
        std::unique_ptr<Behaviour> behaviour;
        std::optional<std::size_t> label;  // index into labels_
        std::optional<Steer> last_sent;
    };

    void close_label(Running& r, double at_s);

    Scenario scenario_;                        // own copy: Running points into it
    std::map<std::uint32_t, Running> agents_;  // only agents whose plan has behaviour orders
    std::vector<TruthLabel> labels_;
    std::vector<AgentCommand> changed_;
    bool labels_changed_ = false;
    double dt_s_;
};

}  // namespace navint::behaviours
