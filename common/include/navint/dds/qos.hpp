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
    /// Periodic topics: the longest silence (per instance) before readers warn that the writer has
    /// stopped or is stuck (DDS DEADLINE, offered by writers and requested by readers); 0: none.
    std::int32_t deadline_ms = 0;
};

namespace profiles {
// "Keep the latest samples": every frame topic is KEEP_LAST 1, so a slow reader skips to the newest
// frame and never slows the writer.
inline constexpr QosProfile world_map{"navint/world/map", true, true, 1, 1};
inline constexpr QosProfile world_agents{"navint/world/agents", true, true, 1, 1};
// Frames come at 30 Hz (3 Hz at a tenth of real time); intents every symbol step (2 s of the scenario).
inline constexpr QosProfile world_state{"navint/world/state", true, false, 1, 1, 1000};
inline constexpr QosProfile visibility_views{"navint/visibility/views", true, false, 1, 1, 1000};
inline constexpr QosProfile intent_low{"navint/intent/low", true, false, 1, 1024, 5000};  // keyed by shard
inline constexpr QosProfile intent_high{"navint/intent/high", true, false, 1, 1, 5000};
inline constexpr QosProfile alerts{"navint/alerts", true, true, 256, 1};  // late joiners see recent alerts
inline constexpr QosProfile truth_labels{"navint/truth/labels", true, true, 1, 1};
// Not keyed: one stream per controller, delivered in the order sent (a keyed topic lost about one
// command in a thousand under 30% loss in Fast DDS 2.9.1, samples of different instances taken out of
// order while one was being repaired: README, "Topics"). 1024 deep, so that under loss a command
// waiting for its repair is not replaced (a minute of a controller's commands). TRANSIENT_LOCAL:
// commands written before the simulator's reader matched (the controller can hear frames before its
// writer has matched) reach it when it does.
inline constexpr QosProfile control_commands{"navint/control/commands", true, true, 1024, 1};
// Lock-step acknowledgements, keyed by service: the newest per service is all a simulator needs;
// TRANSIENT_LOCAL, so a service's announcement reaches a simulator that starts after it.
inline constexpr QosProfile lockstep_acks{"navint/control/acks", true, true, 1, 4096};
}  // namespace profiles

/// Every profile defined in code, for tools that list them.
std::span<const QosProfile> all_profiles();
/// The profile of a topic name, with or without a prefix ("test1/navint/world/state"); nullptr for
/// a topic that is not navint's.
const QosProfile* profile_of_topic(std::string_view topic);

/// How long a participant that stops announcing itself is still believed alive (DDS participant
/// lease), and how often each participant announces itself: a killed service is noticed within
/// the lease (Fast DDS 2.9's default, 20 s, was too slow to notice anything).
inline constexpr double participant_lease_s = 2.0;
inline constexpr double participant_announcement_s = 0.5;
/// Reliable writers' heartbeat period: how soon a lost sample is asked for again (2.9's default: 3 s).
inline constexpr double heartbeat_period_s = 0.25;

/// A deadline in milliseconds as Fast DDS's period; 0 (none) is infinite.
eprosima::fastrtps::Duration_t deadline_period(std::int32_t deadline_ms);

eprosima::fastdds::dds::DataWriterQos writer_qos(const QosProfile& profile);
eprosima::fastdds::dds::DataReaderQos reader_qos(const QosProfile& profile);

}  // namespace navint::dds
