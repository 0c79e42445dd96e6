#pragma once
// Fault injection for tests of the whole system with real processes, in the way Fast DDS tests
// itself: its public test transport (UDPv4 with a filter on every datagram sent) replaces shared
// memory and plain UDP, so that nothing bypasses the filter. Off unless NAVINT_FAULTS is set.
//
//   NAVINT_FAULTS="loss=10"                  drop 10% of the datagrams this process sends, at random
//   NAVINT_FAULTS="partition=/tmp/cut"       drop every datagram while the file /tmp/cut exists
//   NAVINT_FAULTS="loss=30,partition=FILE"   both

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <optional>
#include <string>
#include <string_view>

namespace navint::dds {

struct Faults {
    int loss_percent = 0;        // 0..100
    std::string partition_file;  // empty: no partition
};

/// Parses a NAVINT_FAULTS value; throws ConfigError naming the entry it cannot read.
Faults parse_faults(std::string_view text);
/// $NAVINT_FAULTS, parsed; nullopt when unset or empty.
std::optional<Faults> faults_from_env();
/// One line for the log: what is being dropped.
std::string describe(const Faults& faults);
/// Replaces the participant's transports with the filtering test transport (UDPv4 only; on
/// 127.0.0.1 alone when `loopback_only`).
void inject(const Faults& faults, eprosima::fastdds::dds::DomainParticipantQos& qos, bool loopback_only);

}  // namespace navint::dds
