#pragma once
// Named QoS profiles, one per topic of ../shared/DESIGN.md's table, defined in code. An XML profile
// file (FASTRTPS_DEFAULT_PROFILES_FILE, or --profiles) overrides a profile by giving a
// <data_writer>/<data_reader> profile of the same name, e.g. profile_name="navint/world/state".

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <cstdint>
#include <span>
#include <string_view>

namespace navint::dds {

struct QosProfile {
    std::string_view name;
    bool reliable = true;
    bool transient_local = false;
    std::int32_t depth = 1;          // KEEP_LAST depth per instance
    std::int32_t max_instances = 1;  // keyed topics raise Fast DDS 2.9's default of 10
};

namespace profiles {
// "Keep the latest samples": every frame topic is KEEP_LAST 1, so a slow reader skips to the newest
// frame and never slows the writer.
inline constexpr QosProfile world_map{"navint/world/map", true, true, 1, 1};
inline constexpr QosProfile world_agents{"navint/world/agents", true, true, 1, 1};
inline constexpr QosProfile world_state{"navint/world/state", true, false, 1, 1};
inline constexpr QosProfile visibility_views{"navint/visibility/views", true, false, 1, 1};
inline constexpr QosProfile intent_low{"navint/intent/low", true, false, 1, 1024};  // keyed by shard
inline constexpr QosProfile intent_high{"navint/intent/high", true, false, 1, 1};
inline constexpr QosProfile alerts{"navint/alerts", true, true, 256, 1};  // late joiners see recent alerts
inline constexpr QosProfile truth_labels{"navint/truth/labels", true, true, 1, 1};
inline constexpr QosProfile control_commands{"navint/control/commands", true, false, 1, 100000};  // keyed by agent
}  // namespace profiles

/// Every profile defined in code, for tools that list them.
std::span<const QosProfile> all_profiles();

eprosima::fastdds::dds::DataWriterQos writer_qos(const QosProfile& profile);
eprosima::fastdds::dds::DataReaderQos reader_qos(const QosProfile& profile);

}  // namespace navint::dds
