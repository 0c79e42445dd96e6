#include "navint/dds/qos.hpp"

#include <array>

namespace navint::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

constexpr std::array<QosProfile, 10> kProfiles{
    profiles::truth_labels,     profiles::world_map,    profiles::world_agents, profiles::world_state,
    profiles::visibility_views, profiles::intent_low,   profiles::intent_high,  profiles::alerts,
    profiles::control_commands, profiles::lockstep_acks};

template <class Qos>
void apply(const QosProfile& profile, Qos& qos) {
    qos.reliability().kind = profile.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
    qos.durability().kind =
        profile.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = profile.depth;
    // Fast DDS 2.9 limits keyed topics to 10 instances by default; size the limits from the profile.
    qos.resource_limits().max_instances = profile.max_instances;
    qos.resource_limits().max_samples_per_instance = profile.depth;
    qos.resource_limits().max_samples = profile.max_instances * profile.depth;
    qos.resource_limits().allocated_samples = std::min(profile.depth, 16);
    // Frame samples grow with the number of ships: let the history reallocate instead of failing.
    qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    qos.deadline().period = deadline_period(profile.deadline_ms);
}

}  // namespace

std::span<const QosProfile> all_profiles() { return kProfiles; }

eprosima::fastrtps::Duration_t deadline_period(std::int32_t deadline_ms) {
    return deadline_ms > 0 ? eprosima::fastrtps::Duration_t(deadline_ms / 1000.0L) : eprosima::fastrtps::c_TimeInfinite;
}

const QosProfile* profile_of_topic(std::string_view topic) {
    for (const auto& profile : kProfiles) {
        if (topic == profile.name ||
            (topic.ends_with(profile.name) && topic[topic.size() - profile.name.size() - 1] == '/'))
            return &profile;
    }
    return nullptr;
}

fdds::DataWriterQos writer_qos(const QosProfile& profile) {
    fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
    apply(profile, qos);
    if (profile.reliable) {
        // A KEEP_LAST writer replaces unacknowledged samples instead of blocking, but keep any
        // blocking bounded in case a profile file chooses KEEP_ALL.
        qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 100'000'000);
        qos.reliable_writer_qos().times.heartbeatPeriod =
            eprosima::fastrtps::Duration_t(static_cast<long double>(heartbeat_period_s));
    }
    return qos;
}

fdds::DataReaderQos reader_qos(const QosProfile& profile) {
    fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
    apply(profile, qos);
    return qos;
}

}  // namespace navint::dds
