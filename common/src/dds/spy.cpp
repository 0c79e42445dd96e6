#include "navint/dds/spy.hpp"

#include "navint/dds/sample_json.hpp"

#include <fmt/format.h>

#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <chrono>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

namespace navint::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

std::string to_string(const rtps::GuidPrefix_t& p) {
    std::ostringstream s;
    s << p;
    return s.str();
}
std::string to_string(const rtps::GUID_t& g) {
    std::ostringstream s;
    s << g;
    return s.str();
}

const char* durability_name(fdds::DurabilityQosPolicyKind k) {
    switch (k) {
        case fdds::VOLATILE_DURABILITY_QOS:
            return "volatile";
        case fdds::TRANSIENT_LOCAL_DURABILITY_QOS:
            return "transient_local";
        case fdds::TRANSIENT_DURABILITY_QOS:
            return "transient";
        case fdds::PERSISTENT_DURABILITY_QOS:
            return "persistent";
    }
    return "volatile";
}

int durability_rank(const std::string& d) {
    if (d == "transient_local") return 1;
    if (d == "transient") return 2;
    if (d == "persistent") return 3;
    return 0;
}

struct RawSample {
    std::vector<std::uint8_t> bytes;
};

/// A type support that keeps a sample's serialized bytes as they are, registered under another
/// type's name. Keyed when the writers are: navint's keyed types get their true key, others one key.
class RawType : public fdds::TopicDataType {
public:
    RawType(const std::string& name, bool keyed) {
        setName(name.c_str());
        m_typeSize = 4U << 20;  // the largest sample taken; memory is allocated per sample
        m_isGetKeyDefined = keyed;
    }
    bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
        const auto& s = *static_cast<RawSample*>(data);
        if (s.bytes.size() > payload->max_size) return false;
        std::memcpy(payload->data, s.bytes.data(), s.bytes.size());
        payload->length = static_cast<std::uint32_t>(s.bytes.size());
        return true;
    }
    bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
        auto& s = *static_cast<RawSample*>(data);
        s.bytes.assign(payload->data, payload->data + payload->length);
        return true;
    }
    std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
        return [data] { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
    }
    void* createData() override { return new RawSample(); }
    void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
    bool getKey(void* data, rtps::InstanceHandle_t* handle, bool) override {
        if (!m_isGetKeyDefined) return false;
        const auto& s = *static_cast<RawSample*>(data);
        std::uint8_t key[16] = {};
        instance_key(getName(), s.bytes, key);  // unknown types: all in one instance
        std::memcpy(handle->value, key, 16);
        return true;
    }
};

double now_epoch_s() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

class RawListener : public fdds::DataReaderListener {
public:
    explicit RawListener(Spy::RawCallback cb) : cb_(std::move(cb)), since_s_(now_epoch_s() - 0.05) {}
    void on_data_available(fdds::DataReader* reader) override {
        RawSample s;
        fdds::SampleInfo info;
        while (reader->take_next_sample(&s, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
            if (!info.valid_data) continue;
            Spy::SampleMeta meta;
            meta.source_time_ns = static_cast<std::uint64_t>(info.source_timestamp.to_ns());
            meta.historical = static_cast<double>(meta.source_time_ns) * 1e-9 < since_s_;
            cb_(s.bytes, meta);
        }
    }

private:
    Spy::RawCallback cb_;
    double since_s_;
};

}  // namespace

std::vector<QosMismatch> qos_mismatches(const std::vector<DiscoveredEndpoint>& endpoints) {
    std::vector<QosMismatch> out;
    for (const auto& w : endpoints) {
        if (!w.writer) continue;
        for (const auto& r : endpoints) {
            if (r.writer || r.topic != w.topic) continue;
            auto add = [&](std::string problem) { out.push_back({w.topic, w.guid, r.guid, std::move(problem)}); };
            if (r.type != w.type) add("type names differ: writer " + w.type + ", reader " + r.type);
            if (r.qos.keyed != w.qos.keyed) add("one is keyed, the other not");
            if (r.qos.reliable && !w.qos.reliable) add("reliable reader, best-effort writer");
            if (durability_rank(r.qos.durability) > durability_rank(w.qos.durability))
                add("reader asks " + r.qos.durability + " durability, writer offers " + w.qos.durability);
            if (r.qos.deadline_s > 0 && (w.qos.deadline_s == 0 || w.qos.deadline_s > r.qos.deadline_s)) {
                add(fmt::format("reader asks a deadline of {:g} s, writer offers {}", r.qos.deadline_s,
                                w.qos.deadline_s == 0 ? std::string("none") : fmt::format("{:g} s", w.qos.deadline_s)));
            }
        }
    }
    return out;
}

struct Spy::Impl : public fdds::DomainParticipantListener {
    mutable std::mutex mutex;
    fdds::DomainParticipant* participant = nullptr;
    fdds::Subscriber* subscriber = nullptr;
    int domain_id = 0;
    detail::ParticipantIdClaim participant_id;  // released after ~Spy deleted the participant
    std::string own_prefix;
    std::map<std::string, DiscoveredParticipant> participants;
    std::map<std::string, DiscoveredEndpoint> endpoints;  // by guid
    std::mutex entities_mutex;                            // creating topics, readers and writers
    std::set<std::string> registered_types;
    std::map<std::string, fdds::Topic*> topics;
    fdds::Publisher* publisher = nullptr;
    fdds::Topic* topic(const std::string& name, const std::string& type, bool keyed);
    struct Subscription {
        fdds::DataReader* reader = nullptr;
        std::unique_ptr<RawListener> listener;
    };
    std::vector<Subscription> subscriptions;

    void on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
        const std::string prefix = to_string(info.info.m_guid.guidPrefix);
        std::lock_guard lock(mutex);
        if (prefix == own_prefix) return;
        using S = rtps::ParticipantDiscoveryInfo;
        if (info.status == S::DISCOVERED_PARTICIPANT || info.status == S::CHANGED_QOS_PARTICIPANT) {
            participants[prefix] = {prefix, info.info.m_participantName.to_string()};
        } else {
            participants.erase(prefix);
            for (auto it = endpoints.begin(); it != endpoints.end();)
                it = it->second.participant == prefix ? endpoints.erase(it) : std::next(it);
        }
    }

    template <class Info>
    void endpoint(const rtps::GUID_t& guid, bool alive, bool writer, const Info& data) {
        const std::string prefix = to_string(guid.guidPrefix);
        std::lock_guard lock(mutex);
        if (prefix == own_prefix) return;
        const std::string id = to_string(guid);
        if (!alive) {
            endpoints.erase(id);
            return;
        }
        DiscoveredEndpoint e;
        e.writer = writer;
        e.guid = id;
        e.participant = prefix;
        e.topic = data.topicName().to_string();
        e.type = data.typeName().to_string();
        e.qos.reliable = data.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
        e.qos.durability = durability_name(data.m_qos.m_durability.kind);
        e.qos.keyed = data.topicKind() == rtps::WITH_KEY;
        if (const auto& period = data.m_qos.m_deadline.period; period != eprosima::fastrtps::c_TimeInfinite)
            e.qos.deadline_s = static_cast<double>(period.to_ns()) * 1e-9;
        endpoints[id] = std::move(e);
    }

    void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
        using S = rtps::WriterDiscoveryInfo;
        const bool alive = info.status == S::DISCOVERED_WRITER || info.status == S::CHANGED_QOS_WRITER;
        endpoint(info.info.guid(), alive, true, info.info);
    }
    void on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
        using S = rtps::ReaderDiscoveryInfo;
        const bool alive = info.status == S::DISCOVERED_READER || info.status == S::CHANGED_QOS_READER;
        endpoint(info.info.guid(), alive, false, info.info);
    }
};

Spy::Spy(const ParticipantOptions& options) : impl_(std::make_unique<Impl>()) {
    // The same set-up as a Participant (domain, loopback, profiles), with this listener.
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    impl_->domain_id = options.domain_id.value_or(domain_from_env());
    fdds::DomainParticipantQos qos = participant_qos(options, impl_->domain_id);
    impl_->participant_id = detail::ParticipantIdClaim(qos, impl_->domain_id);
    {
        std::lock_guard lock(impl_->mutex);
        impl_->participant = check_created(factory->create_participant(static_cast<fdds::DomainId_t>(impl_->domain_id),
                                                                       qos, impl_.get(), fdds::StatusMask::none()),
                                           "create_participant(domain " + std::to_string(impl_->domain_id) + ")");
        impl_->own_prefix = to_string(impl_->participant->guid().guidPrefix);
    }
    impl_->subscriber =
        check_created(impl_->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT), "create_subscriber");
}

Spy::~Spy() {
    auto& d = *impl_;
    for (auto& s : d.subscriptions) {
        s.reader->set_listener(nullptr);
        d.subscriber->delete_datareader(s.reader);
    }
    d.participant->delete_subscriber(d.subscriber);
    // Writers from advertise() must be gone by now (they are the caller's); then the publisher, topics.
    if (d.publisher != nullptr) d.participant->delete_publisher(d.publisher);
    for (auto& [name, t] : d.topics) d.participant->delete_topic(t);
    d.participant->set_listener(nullptr);
    fdds::DomainParticipantFactory::get_instance()->delete_participant(d.participant);
}

int Spy::domain_id() const { return impl_->domain_id; }

std::vector<DiscoveredParticipant> Spy::participants() const {
    std::lock_guard lock(impl_->mutex);
    std::vector<DiscoveredParticipant> out;
    for (const auto& [k, p] : impl_->participants) out.push_back(p);
    return out;
}

std::vector<DiscoveredEndpoint> Spy::endpoints() const {
    std::lock_guard lock(impl_->mutex);
    std::vector<DiscoveredEndpoint> out;
    for (const auto& [k, e] : impl_->endpoints) out.push_back(e);
    return out;
}

namespace {

class FastRawWriter : public Spy::RawWriter {
public:
    FastRawWriter(fdds::Publisher* publisher, fdds::DataWriter* writer) : publisher_(publisher), writer_(writer) {}
    ~FastRawWriter() override { publisher_->delete_datawriter(writer_); }
    bool write(std::span<const std::uint8_t> cdr) override {
        RawSample s;
        s.bytes.assign(cdr.begin(), cdr.end());
        return writer_->write(&s);
    }
    std::size_t matched() const override {
        fdds::PublicationMatchedStatus status;
        writer_->get_publication_matched_status(status);
        return static_cast<std::size_t>(status.current_count);
    }

private:
    fdds::Publisher* publisher_;
    fdds::DataWriter* writer_;
};

}  // namespace

fdds::Topic* Spy::Impl::topic(const std::string& name, const std::string& type, bool keyed) {
    if (!registered_types.count(type)) {
        fdds::TypeSupport support(new RawType(type, keyed));
        check(support.register_type(participant), "register_type(" + type + ")");
        registered_types.insert(type);
    }
    if (const auto it = topics.find(name); it != topics.end()) return it->second;
    auto* t =
        check_created(participant->create_topic(name, type, fdds::TOPIC_QOS_DEFAULT), "create_topic(" + name + ")");
    topics[name] = t;
    return t;
}

std::unique_ptr<Spy::RawWriter> Spy::advertise(const std::string& topic_name, const std::string& type,
                                               const EndpointQosInfo& qos, int depth) {
    auto& d = *impl_;
    std::lock_guard lock(d.entities_mutex);
    if (d.publisher == nullptr)
        d.publisher = check_created(d.participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT), "create_publisher");
    auto* t = d.topic(topic_name, type, qos.keyed);
    fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
    wq.reliability().kind = qos.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
    wq.durability().kind =
        durability_rank(qos.durability) > 0 ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    wq.history().depth = depth;
    wq.resource_limits().max_instances = 4096;
    wq.resource_limits().max_samples_per_instance = depth;
    wq.resource_limits().max_samples = 4096 * depth;
    wq.endpoint().history_memory_policy = rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
    // Readers that request a deadline match only writers that offer one as short.
    if (qos.deadline_s > 0)
        wq.deadline().period = eprosima::fastrtps::Duration_t(static_cast<long double>(qos.deadline_s));
    auto* w = check_created(d.publisher->create_datawriter(t, wq), "create_datawriter(" + topic_name + ")");
    return std::make_unique<FastRawWriter>(d.publisher, w);
}

bool Spy::subscribe(const std::string& topic, RawCallback on_sample) {
    auto& d = *impl_;
    std::optional<DiscoveredEndpoint> writer;
    bool reliable = true;
    int durability = 1;
    for (const auto& e : endpoints()) {
        if (!e.writer || e.topic != topic) continue;
        if (!writer) writer = e;
        reliable = reliable && e.qos.reliable;
        durability = std::min(durability, durability_rank(e.qos.durability));
    }
    if (!writer) return false;
    std::lock_guard lock(d.entities_mutex);
    auto* t = d.topic(topic, writer->type, writer->qos.keyed);
    fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
    qos.reliability().kind = reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
    qos.durability().kind = durability > 0 ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 64;
    qos.resource_limits().max_instances = 4096;
    qos.resource_limits().max_samples_per_instance = 64;
    qos.resource_limits().max_samples = 4096 * 64;
    qos.endpoint().history_memory_policy = rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
    auto listener = std::make_unique<RawListener>(std::move(on_sample));
    auto* r =
        check_created(d.subscriber->create_datareader(t, qos, listener.get()), "create_datareader(" + topic + ")");
    d.subscriptions.push_back({r, std::move(listener)});
    return true;
}

}  // namespace navint::dds
