#pragma once
// The typed topics of navint: a name, its IDL type and its QoS profile. The IDL is the truth for the
// content; this table is the truth for names and QoS.

#include "navint/dds/qos.hpp"

#include "alerts.h"
#include "alertsPubSubTypes.h"
#include "control.h"
#include "controlPubSubTypes.h"
#include "intent.h"
#include "intentPubSubTypes.h"
#include "truth.h"
#include "truthPubSubTypes.h"
#include "visibility.h"
#include "visibilityPubSubTypes.h"
#include "world.h"
#include "worldPubSubTypes.h"

#include <string_view>

namespace navint::dds {

template <class Sample, class TypeSupport>
struct TopicDef {
    using sample_type = Sample;
    using type_support = TypeSupport;
    std::string_view name;
    const QosProfile& qos;
};

namespace topics {
namespace m = ::navint::msg;
inline constexpr TopicDef<m::WorldMap, m::WorldMapPubSubType> world_map{"navint/world/map", profiles::world_map};
inline constexpr TopicDef<m::AgentInfoList, m::AgentInfoListPubSubType> world_agents{"navint/world/agents",
                                                                                     profiles::world_agents};
inline constexpr TopicDef<m::WorldState, m::WorldStatePubSubType> world_state{"navint/world/state",
                                                                              profiles::world_state};
inline constexpr TopicDef<m::Views, m::ViewsPubSubType> visibility_views{"navint/visibility/views",
                                                                         profiles::visibility_views};
inline constexpr TopicDef<m::LowLevelIntents, m::LowLevelIntentsPubSubType> intent_low{"navint/intent/low",
                                                                                       profiles::intent_low};
inline constexpr TopicDef<m::HighLevelIntents, m::HighLevelIntentsPubSubType> intent_high{"navint/intent/high",
                                                                                          profiles::intent_high};
inline constexpr TopicDef<m::Alert, m::AlertPubSubType> alerts{"navint/alerts", profiles::alerts};
inline constexpr TopicDef<m::GroundTruth, m::GroundTruthPubSubType> truth_labels{"navint/truth/labels",
                                                                                 profiles::truth_labels};
inline constexpr TopicDef<m::Command, m::CommandPubSubType> control_commands{"navint/control/commands",
                                                                             profiles::control_commands};
inline constexpr TopicDef<m::FrameAck, m::FrameAckPubSubType> lockstep_acks{"navint/control/acks",
                                                                            profiles::lockstep_acks};
}  // namespace topics

}  // namespace navint::dds
