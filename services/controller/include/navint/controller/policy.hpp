#pragma once
// Reaction policies: how ships react to what the recognizers report. A policy file says, e.g., "a
// naval vessel turns away and speeds up when it is being intercepted or when its threat level
// passes 0.7". The format is in scenarios/README.md; scenarios/policies/ holds examples.

#include "navint/common/intention.hpp"
#include "navint/common/scenario.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace navint::controller {

struct ReactionRule {
    std::string name;
    std::optional<AgentClass> vessel_class;   // who reacts (absent: any ship)
    std::optional<Intention> when_intention;  // a recognized low-level intention toward the vessel ...
    double min_confidence = 0.5;              // ... at least this confident
    std::optional<double> when_threat_above;  // or the vessel's threat level above this (0..1)
    bool turn_away = true;                    // steer directly away from the threat
    std::optional<double> speed_mps;          // absent: the vessel's max speed
    double hold_s = 120.0;                    // how long the reaction lasts after the last trigger

    friend bool operator==(const ReactionRule&, const ReactionRule&) = default;
};

struct Policy {
    std::vector<ReactionRule> rules;
};

/// Reads a policy file; throws FileError naming the file, the field and the problem.
Policy load_policy(const std::filesystem::path& path);

}  // namespace navint::controller
