#pragma once
// Between navint's own types and the IDL-generated ones, where more than one service needs it.

#include "navint/common/intention.hpp"
#include "navint/common/scenario.hpp"

#include "intent.h"
#include "world.h"

#include <optional>
#include <vector>

namespace navint::dds {

/// A low-level intention on the wire; INTENT_NONE for the others.
inline msg::Intention to_msg(Intention i) {
    switch (i) {
        case Intention::approach:
            return msg::INTENT_APPROACH;
        case Intention::pass:
            return msg::INTENT_PASS;
        case Intention::overtake:
            return msg::INTENT_OVERTAKE;
        case Intention::follow:
            return msg::INTENT_FOLLOW;
        case Intention::intercept:
            return msg::INTENT_INTERCEPT;
        default:
            return msg::INTENT_NONE;
    }
}

/// The low-level intention a wire value names; nullopt for INTENT_NONE and values out of range.
inline std::optional<Intention> from_msg(msg::Intention i) {
    switch (i) {
        case msg::INTENT_APPROACH:
            return Intention::approach;
        case msg::INTENT_PASS:
            return Intention::pass;
        case msg::INTENT_OVERTAKE:
            return Intention::overtake;
        case msg::INTENT_FOLLOW:
            return Intention::follow;
        case msg::INTENT_INTERCEPT:
            return Intention::intercept;
        default:
            return std::nullopt;
    }
}

/// The ships of navint/world/agents as the scenario gave them: id, name, class and hull (the
/// handling limits are the simulator's business, left at their defaults).
inline std::vector<AgentSpec> agents_of(const msg::AgentInfoList& list) {
    std::vector<AgentSpec> out;
    out.reserve(list.agents().size());
    for (const auto& a : list.agents()) {
        AgentSpec s;
        s.id = a.id();
        s.name = a.name();
        s.agent_class = static_cast<AgentClass>(a.agent_class());
        s.length_m = a.length_m();
        s.beam_m = a.beam_m();
        out.push_back(std::move(s));
    }
    return out;
}

}  // namespace navint::dds
