#pragma once
// Ships and open water for tests, so each test states only what matters to it: the hull and limits,
// where the ship starts and how it moves.

#include "navint/common/scenario.hpp"

#include <string>
#include <vector>

namespace navint::test_support {

struct Hull {
    double length_m = 20.0;
    double beam_m = 5.0;
    double max_speed_mps = 10.0;
    double max_accel_mps2 = 0.5;
    double max_turn_rate_deg_s = 6.0;
};

inline AgentSpec test_ship(std::uint32_t id, AgentClass cls, const Hull& hull, Vec2 at, double heading_deg,
                           double speed_mps) {
    AgentSpec a;
    a.id = id;
    a.name = "ship " + std::to_string(id);
    a.agent_class = cls;
    a.length_m = hull.length_m;
    a.beam_m = hull.beam_m;
    a.max_speed_mps = hull.max_speed_mps;
    a.max_accel_mps2 = hull.max_accel_mps2;
    a.max_turn_rate_deg_s = hull.max_turn_rate_deg_s;
    a.start_position = at;
    a.start_heading_deg = heading_deg;
    a.start_speed_mps = speed_mps;
    return a;
}

/// A ship of which a test needs only the class and the hull's size (left 0 where it does not matter), not
/// where it is: planner and visibility tests place it through their own states.
inline AgentSpec test_ship(std::uint32_t id, AgentClass cls, double length_m = 0.0, double beam_m = 0.0) {
    AgentSpec a;
    a.id = id;
    a.name = "ship " + std::to_string(id);
    a.agent_class = cls;
    a.length_m = length_m;
    a.beam_m = beam_m;
    return a;
}

/// A square of open water, `half_size_m` each way from the origin, with these ships.
inline Scenario open_sea(std::vector<AgentSpec> agents, double half_size_m = 20000.0) {
    Scenario s;
    s.name = "open sea";
    s.bounds_min = {-half_size_m, -half_size_m};
    s.bounds_max = {half_size_m, half_size_m};
    s.agents = std::move(agents);
    return s;
}

}  // namespace navint::test_support
