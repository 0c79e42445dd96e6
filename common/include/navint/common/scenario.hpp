#pragma once
// The scenario file format (JSON): world bounds, land masses, agents with their limits and start
// states, scripted plans and the maritime-law rules. See scenarios/README.md for the full format.

#include "navint/common/geometry.hpp"
#include "navint/common/intention.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace navint {

enum class AgentClass : std::uint8_t { unknown, navy, merchant, tanker, passenger, fishing, small_boat, tug, pleasure };

std::string_view to_string(AgentClass agent_class);
std::optional<AgentClass> agent_class_from_string(std::string_view name);
/// Every class name accepted in files, comma separated (for error messages).
std::string agent_class_names();

struct AgentSpec {
    std::uint32_t id = 0;
    std::string name;
    AgentClass agent_class = AgentClass::unknown;
    double length_m = 0.0;
    double beam_m = 0.0;
    double max_speed_mps = 0.0;
    double max_accel_mps2 = 0.0;
    double max_turn_rate_deg_s = 0.0;  // degrees as in the file, so files round-trip exactly
    Vec2 start_position;
    double start_heading_deg = 0.0;  // nautical: clockwise from north
    double start_speed_mps = 0.0;

    friend bool operator==(const AgentSpec&, const AgentSpec&) = default;
};

/// A behaviour an agent acts out toward others (run by the controller, see navint/behaviours/).
/// Which fields matter depends on the kind; scenarios/README.md lists them.
struct BehaviourSpec {
    Intention kind = Intention::transit;
    std::uint32_t target = 0;         // the ship acted upon (hide: the watcher; group_join: the leader)
    std::uint32_t shield = 0;         // hide: the larger ship to keep between oneself and the watcher
    std::optional<double> speed_mps;  // cruise speed (default per behaviour)
    double offset_m = 0.0;            // pass, overtake, group_join: lateral offset, + to the target's starboard
    double distance_m = 0.0;          // follow, group_join: distance astern; approach: range to stop at
    Vec2 centre;                      // loiter
    double radius_m = 0.0;            // loiter
    std::vector<Vec2> waypoints;      // transit
    bool loop = false;                // transit

    friend bool operator==(const BehaviourSpec&, const BehaviourSpec&) = default;
};

/// One scripted order: at `at_s` the agent takes a new route and/or speed and/or heading, or starts a
/// behaviour.
struct Order {
    double at_s = 0.0;
    std::vector<Vec2> waypoints;             // empty: keep the current route
    bool loop = false;                       // restart the route after its last waypoint
    std::optional<double> speed_mps;         // new desired speed
    std::optional<double> heading_deg;       // hold a heading (only when no waypoints are given)
    std::optional<BehaviourSpec> behaviour;  // exclusive with waypoints, heading and speed

    friend bool operator==(const Order&, const Order&) = default;
};

struct AgentPlan {
    std::uint32_t agent = 0;
    std::vector<Order> orders;  // sorted by at_s

    friend bool operator==(const AgentPlan&, const AgentPlan&) = default;
};

struct LandMass {
    std::string name;
    Polygon outline;

    friend bool operator==(const LandMass&, const LandMass&) = default;
};

/// The maritime-law rules the simulator checks (defaults from the reference thesis).
struct Rules {
    double restricted_range_m = 100.0;  // no non-navy ship this close to a naval vessel
    double wake_range_m = 500.0;        // within this range of a naval vessel ...
    double wake_speed_mps = 2.572;      // ... no faster than this (5 knots)

    friend bool operator==(const Rules&, const Rules&) = default;
};

/// A scenario whose ships are recorded AIS traffic (navint/common/ais.hpp) rather than simulated.
struct AisSource {
    std::string file;                      // as written: relative to the scenario file's folder, or absolute
    std::filesystem::path path;            // resolved
    std::optional<double> origin_lat_deg;  // the local frame's origin (default: the recording's centre)
    std::optional<double> origin_lon_deg;
    double start_s = 0.0;  // skip this much of the recording

    friend bool operator==(const AisSource&, const AisSource&) = default;
};

struct Scenario {
    std::string name;
    std::string description;
    double physics_hz = 30.0;
    double duration_s = 0.0;  // 0: no set end
    std::uint64_t seed = 0;
    Vec2 bounds_min;
    Vec2 bounds_max;
    Rules rules;
    std::vector<LandMass> land;
    std::vector<AgentSpec> agents;
    std::vector<AgentPlan> plans;
    /// Ground truth that the file states: for generated scenarios the labels the behaviours produced,
    /// for the complex scenarios the key intentions of the story, with the interval they must cover.
    std::vector<TruthLabel> truth;
    /// Recorded traffic: the ships are the recording's vessels (no agents or plans in the file).
    std::optional<AisSource> ais;

    double time_step_s() const { return 1.0 / physics_hz; }
    const AgentSpec* find_agent(std::uint32_t id) const;

    friend bool operator==(const Scenario&, const Scenario&) = default;
};

/// Reads and validates a scenario file. Throws FileError naming the file, the field (as a JSON
/// pointer, or line:column for syntax errors) and the problem.
Scenario load_scenario(const std::filesystem::path& path);
/// Validates an already parsed document; `source` names it in errors.
Scenario scenario_from_json(const nlohmann::json& document, const std::string& source);
nlohmann::json scenario_to_json(const Scenario& scenario);
/// Writes the scenario as formatted JSON; throws FileError when the file cannot be written.
void save_scenario(const Scenario& scenario, const std::filesystem::path& path);

}  // namespace navint
