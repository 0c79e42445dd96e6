#pragma once
// What is on the wire, for `navint spy`: a participant of its own that records what discovery tells
// it (participants, writers and readers with their topic, type and QoS) and subscribes to any topic
// with a raw-bytes type support registered under the writers' type name, so it sees topics of
// programs that are not navint too. navint's own types decode to JSON (sample_json.hpp).

#include "navint/dds/participant.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace navint::dds {

struct EndpointQosInfo {
    bool reliable = false;
    std::string durability;  // volatile, transient_local, transient, persistent
    bool keyed = false;
    double deadline_s = 0;  // DDS DEADLINE period; 0: none
};

struct DiscoveredParticipant {
    std::string guid_prefix;
    std::string name;
};

struct DiscoveredEndpoint {
    bool writer = false;
    std::string guid;
    std::string participant;  // guid prefix of its participant
    std::string topic;
    std::string type;
    EndpointQosInfo qos;
};

/// A problem between endpoints of one topic that keeps them from talking.
struct QosMismatch {
    std::string topic;
    std::string writer;  // guid
    std::string reader;  // guid
    std::string problem;
};

/// The mismatches among discovered endpoints: a reliable reader and a best-effort writer, a reader
/// asking for more durability than the writer offers, different type names, keyed and unkeyed.
std::vector<QosMismatch> qos_mismatches(const std::vector<DiscoveredEndpoint>& endpoints);

class Spy {
public:
    /// `options.name` names the spy's participant; domain, loopback and profiles as for Participant.
    explicit Spy(const ParticipantOptions& options);
    ~Spy();
    Spy(const Spy&) = delete;
    Spy& operator=(const Spy&) = delete;

    int domain_id() const;
    /// Alive participants other than the spy itself.
    std::vector<DiscoveredParticipant> participants() const;
    /// Alive endpoints of other participants.
    std::vector<DiscoveredEndpoint> endpoints() const;

    struct SampleMeta {
        bool historical = false;           // written before the subscription (a transient local writer's
                                           // history: by its source timestamp, > 50 ms before subscribing)
        std::uint64_t source_time_ns = 0;  // when the writer wrote it (its clock), ns since the epoch
    };
    /// A sample's serialized bytes, as on the wire.
    using RawCallback = std::function<void(std::span<const std::uint8_t> cdr, const SampleMeta& meta)>;
    /// Subscribes to `topic` as its writers offer it (type name, key, reliability, durability up to
    /// transient local); `on_sample` runs on Fast DDS's thread with each sample.
    /// False when no writer of the topic has been discovered.
    bool subscribe(const std::string& topic, RawCallback on_sample);

    /// A writer of serialized samples under any type name (replay): QoS as given.
    class RawWriter {
    public:
        virtual ~RawWriter() = default;
        virtual bool write(std::span<const std::uint8_t> cdr) = 0;
        /// Readers matched so far.
        virtual std::size_t matched() const = 0;
    };
    std::unique_ptr<RawWriter> advertise(const std::string& topic, const std::string& type, const EndpointQosInfo& qos,
                                         int depth = 64);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace navint::dds
