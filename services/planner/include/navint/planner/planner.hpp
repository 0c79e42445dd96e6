#pragma once
// The plan recognizer's whole step, no DDS: one recognition frame in (ship poses, the low-level
// intentions recognized, each naval vessel's view, the law violations in force), the activation of
// every network instance, the detected plans with their member ships, the threat level of each
// naval vessel and the alerts that started or ended out. The service (navint-planner) and the
// in-process evaluation (`navint eval complex|highlevel`) both run this class.
//
// Abnormal behaviours it derives itself:
// - hiding (HidingTracker): a naval vessel has lost a ship whose projected position is in its view
//   (the thesis's test), or a ship makes for the cover of another's hull as the vessel sees it;
//   the ship hides from that vessel until the vessel sees it again, not making for cover;
// - group formed / broken: disjoint sets over the recognized "follow" intentions (GroupTracker); the
//   evidence goes to every naval vessel within `group_radius_m` of a member;
// - law violations (restricted zone, wake zone) arrive from the simulator and are evidence while in
//   force.

#include "navint/common/scenario.hpp"
#include "navint/planner/activation.hpp"
#include "navint/planner/evidence.hpp"
#include "navint/planner/groups.hpp"
#include "navint/planner/hiding.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace navint::planner {

struct LawViolation {
    std::string kind;  // "restricted_zone" or "wake_zone"
    std::uint32_t subject = 0;
    std::uint32_t vessel = 0;
};

struct PlannerFrame {
    std::uint64_t frame = 0;
    double sim_time_s = 0.0;
    Poses poses;                                   // every ship in the world this frame
    std::vector<Recognized> recognized;            // low-level intentions of this recognition step, all shards
    std::optional<std::vector<VesselView>> views;  // nullopt: no visibility service (no hiding evidence)
    std::vector<LawViolation> violations;          // in force this frame
};

struct PlannerAlert {
    enum class Kind { group_formed, group_broken, hiding, plan_detected };
    Kind kind = Kind::plan_detected;
    bool active = true;
    std::uint32_t subject = 0;  // the hiding ship, the first ship that joined or left, the first member
    std::uint32_t other = 0;    // the vessel (hiding, plan), 0 for groups
    std::vector<std::uint32_t> members;
    std::string text;
};

struct NodeLevel {
    std::string node;  // "network/node"
    std::uint32_t target = 0;
    double activation = 0.0;
};

struct PlanDetection {
    std::string plan;  // the node's id where it names its network ("blockade"), else "network/node"
    std::uint32_t target = 0;
    std::vector<std::uint32_t> members;  // ships whose evidence fed the plan recently, sorted
    double activation = 0.0;
};

struct ThreatLevel {
    std::uint32_t vessel = 0;
    double level = 0.0;
};

struct PlannerOutput {
    std::uint64_t frame = 0;
    double sim_time_s = 0.0;
    std::vector<NodeLevel> nodes;      // every node of every instance
    std::vector<PlanDetection> plans;  // detected now
    std::vector<ThreatLevel> threats;  // per naval vessel
    std::vector<PlannerAlert> alerts;  // started or ended this frame
};

struct PlannerOptions {
    double group_radius_m = 5000.0;  // group events count as evidence for vessels this close to a member
    double member_memory_s = 60.0;   // a ship stays a plan member this long after its last evidence
    /// Threads stepping the vessels' network instances (0: one per core, at most 8), where there are
    /// kParallelVessels naval vessels or more; the output is the same, in the same order, at any count.
    int threads = 0;
};

/// From this many naval vessels on, their network instances are stepped on several threads.
inline constexpr std::size_t kParallelVessels = 64;

/// Where a step's time went, in seconds.
struct PlannerStepTimes {
    double intentions_s = 0.0;  // the frame's intentions in key order and their streaks counted
    double hiding_s = 0.0;      // the hiding tracker
    double groups_s = 0.0;      // the follow groups, their alerts, the abnormal behaviours gathered
    double networks_s = 0.0;    // every vessel's network instances: evidence, activation, plans, alerts
    int networks_threads = 1;   // the threads those ran on (summed: the most)
    /// The groups were found beside the networks, on one of their threads (no network reads them and
    /// the networks ran on several): networks_s is the time of both, groups_s the groups' own.
    bool groups_beside_networks = false;  // (summed: whether any step's were)
    std::uint64_t follows = 0;            // the step's "follow" intentions, which the groups are made of (summed)
    std::uint64_t group_events = 0;       // groups formed and broken up at the step (summed)
    /// What a report of these times adds when the groups were beside the networks (the planner's exit
    /// log ends its line with it, and bench pipeline looks for it there).
    static constexpr std::string_view kGroupsBesideNote = " (the groups beside the networks, within their time)";
    PlannerStepTimes& operator+=(const PlannerStepTimes& o) {
        intentions_s += o.intentions_s;
        hiding_s += o.hiding_s;
        groups_s += o.groups_s;
        networks_s += o.networks_s;
        networks_threads = std::max(networks_threads, o.networks_threads);
        groups_beside_networks = groups_beside_networks || o.groups_beside_networks;
        follows += o.follows;
        group_events += o.group_events;
        return *this;
    }
};

/// The plan networks (any file with nodes) and the threat network (a file with "hostile") in a
/// directory, sorted by file name; errors name the file.
struct NetworkSet {
    std::vector<NetworkSpec> plans;
    std::optional<NetworkSpec> threat;
};
NetworkSet load_networks(const std::filesystem::path& dir);

class Planner {
public:
    Planner(NetworkSet networks, PlannerOptions options = {});
    ~Planner();
    Planner(const Planner&) = delete;
    Planner& operator=(const Planner&) = delete;

    /// The ships and their classes: each naval vessel gets one instance of every network. Instances
    /// of vessels still listed keep their activation.
    void set_agents(std::span<const AgentSpec> agents);

    /// One recognition frame.
    const PlannerOutput& step(const PlannerFrame& frame);

    const NetworkSet& networks() const;
    /// The naval vessels with network instances, sorted.
    std::vector<std::uint32_t> vessels() const;
    const PlannerOutput& latest() const;
    /// Where the latest step's time went.
    const PlannerStepTimes& last_step_times() const;
    /// The threads the networks are stepped on where there are kParallelVessels vessels or more
    /// (PlannerOptions::threads, or the cores' count up to 8).
    int threads() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

const char* to_string(PlannerAlert::Kind kind);

}  // namespace navint::planner
