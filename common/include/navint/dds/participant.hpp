#pragma once
// The DDS layer's face: a Participant owns one Fast DDS DomainParticipant with one publisher and one
// subscriber, and hands out typed writers and readers for the topics of navint/dds/topics.hpp.
// Entities are torn down in destructors (readers and writers first: they keep the participant alive).

#include "navint/dds/check.hpp"
#include "navint/dds/faults.hpp"
#include "navint/dds/qos.hpp"
#include "navint/dds/safe_type.hpp"
#include "navint/dds/topics.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

namespace navint::dds {

/// Domain id from NAVINT_DOMAIN (default 0); throws ConfigError for anything but an integer in [0, 232].
int domain_from_env();

struct ParticipantOptions {
    std::optional<int> domain_id;  // default: domain_from_env()
    std::string name = "navint";
    std::string topic_prefix;    // prepended to every topic name (tests use a unique one)
    bool loopback_only = false;  // UDP on 127.0.0.1 and shared memory only, unicast discovery
    std::string profiles_file;   // extra Fast DDS XML profiles to load (besides FASTRTPS_DEFAULT_PROFILES_FILE)
    /// Discovery through these servers ("ADDRESS:PORT;ADDRESS:PORT", the n-th entry the server of
    /// id n, as `fastdds discovery -i n` starts it) instead of multicast. Default:
    /// discovery_servers_from_env().
    std::optional<std::string> discovery_servers;
    /// With discovery servers: learn every endpoint of the domain, not only those this participant
    /// matches (what the spy, the recorder and the viewer need).
    bool super_client = false;
    /// Be a discovery server instead (`navint discovery`): its id (0 is the first entry of the
    /// clients' server lists) and the UDPv4 address it listens on, "IP:PORT". (Not with DDS-Security:
    /// Fast DDS 2.9.1's secured servers and clients do not match — see deploy/README.md.)
    std::optional<std::pair<int, std::string>> serve_discovery;
    /// DDS-Security: the directory deploy/security/make_certs.sh made (ca.pem, governance.p7s,
    /// ROLE/{cert,key}.pem, ROLE/permissions.p7s). Default: $NAVINT_SECURITY_DIR; empty: security off.
    std::optional<std::string> security_dir;
    /// The identity to use from security_dir; empty: the name without its "navint-" prefix.
    std::string security_role;
    /// Datagrams to drop (tests of the whole system; faults.hpp). Default: faults_from_env().
    std::optional<Faults> faults;
};

/// With security on (options or $NAVINT_SECURITY_DIR): the role whose identity a participant uses.
std::string security_role_of(const ParticipantOptions& options);

/// $NAVINT_DISCOVERY_SERVER, else $ROS_DISCOVERY_SERVER (the variable Fast DDS and ROS 2 read), else "".
std::string discovery_servers_from_env();

/// The participant QoS every navint participant gets: from the default participant profile of
/// `options.profiles_file` if it has one, else of FASTRTPS_DEFAULT_PROFILES_FILE, else Fast DDS's
/// defaults; then the name, navint's lease (unless a profile chose one), loopback-only transports
/// and discovery when asked, the discovery servers' client when there are any. Loads
/// `options.profiles_file` (its topic profiles then override navint's QoS by name). Throws DdsError
/// for a profiles file Fast DDS refuses, ConfigError for a server list it cannot read.
eprosima::fastdds::dds::DomainParticipantQos participant_qos(const ParticipantOptions& options, int domain_id);

/// The profile_name of the participant profile a Fast DDS XML file marks is_default_profile, if any
/// (nothing for a file that cannot be read: Fast DDS's loader says why).
std::optional<std::string> default_participant_profile(const std::string& file);

namespace detail {

/// Removes the Fast DDS data segments (/dev/shm/fastrtps_<16 hex digits>, up to 16 MB of memory each)
/// of processes that died without closing them (SIGKILL, the OOM killer): a segment's owner holds
/// the lock on its "_el" file while it lives, as `fastdds shm clean` tests. Only locks older than
/// `older_than` (an owner locks its file as it makes it); ports are left alone (ParticipantIdClaim
/// keeps off those in use). The first ParticipantIdClaim of a process runs it. Returns how many were removed.
std::size_t remove_dead_shared_memory_segments(std::chrono::seconds older_than = std::chrono::seconds(10));

/// Whether a Fast DDS shared-memory port file (/dev/shm/fastrtps_portN) is one that a process died
/// in the middle of making (SIGKILL between boost::interprocess's shm_open and the end of its
/// initialisation): empty, or its header's state still "made" or "being initialised". Whoever opens
/// such a port (Fast DDS, as a new listener or as a peer's writer) waits inside boost for the maker
/// to finish, for ever.
bool shared_memory_port_half_made(const std::filesystem::path& file);

/// The bytes a participant's shared-memory transport needs in /dev/shm: Fast DDS writes the whole
/// of its data segment (16 MB here) as it makes it, and its two unicast ports' files besides.
std::uint64_t shared_memory_bytes_needed();

/// Whether a participant's shared memory fits in `free_bytes` of /dev/shm (above). Where it does not,
/// Fast DDS's writing of the segment runs the tmpfs out and the kernel kills the process with SIGBUS:
/// docker gives a container 64 MB, and a participant keeps a departed peer's segment of the same
/// container mapped (its memory held) until it sees the peer gone.
bool shared_memory_fits(std::uint64_t free_bytes);

/// Removes the half-made port files (above) of ports in [first_port, end_port) that no live process
/// holds open or mapped (a maker at work holds its file from shm_open on), so Fast DDS makes them
/// anew. ParticipantIdClaim runs it over the domain's ports before every participant. Returns how
/// many were removed.
std::size_t remove_half_made_shared_memory_ports(std::uint32_t first_port, std::uint32_t end_port);

/// The participant id (RTPS 9.6.1.1: which unicast ports a participant listens on) this process
/// chose for one of its participants, given back to the process's pool when destroyed (after the
/// participant). Constructed from a QoS, it picks the lowest id that no participant of this process
/// holds and whose two unicast ports' Fast DDS shared-memory ports (/dev/shm) no live process maps
/// or is still making, and sets it in the QoS; a QoS that names an id (an XML profile) keeps
/// it. Why: Fast DDS gives every process's first participant id 0 and moves to the next ports when
/// one is taken, so a service restarted after SIGKILL lands on the dead one's ports and resets its
/// shared-memory port there, while the peers that had it open keep writing into the old one (they
/// let go of it only if the dead listener was waiting at its death): the restarted service
/// discovers every participant (discovery goes over UDP too) and never matches an endpoint. A port
/// file no process holds any more is reused (Fast DDS resets it, or makes it anew if it was half
/// made), so ids do not creep up with every crash.
class ParticipantIdClaim {
public:
    ParticipantIdClaim() = default;
    ParticipantIdClaim(eprosima::fastdds::dds::DomainParticipantQos& qos, int domain_id);
    ParticipantIdClaim(ParticipantIdClaim&& other) noexcept : id_(std::exchange(other.id_, -1)) {}
    ParticipantIdClaim& operator=(ParticipantIdClaim&& other) noexcept;
    ParticipantIdClaim(const ParticipantIdClaim&) = delete;
    ParticipantIdClaim& operator=(const ParticipantIdClaim&) = delete;
    ~ParticipantIdClaim();
    /// The id chosen, or -1 (the QoS had one, or every id's ports were taken: Fast DDS chooses).
    std::int32_t id() const { return id_; }

private:
    std::int32_t id_ = -1;
};

/// Shared by the Participant and every endpoint it created, so they can outlive it safely.
struct Core {
    eprosima::fastdds::dds::DomainParticipant* participant = nullptr;
    eprosima::fastdds::dds::Publisher* publisher = nullptr;
    eprosima::fastdds::dds::Subscriber* subscriber = nullptr;
    std::string topic_prefix;
    std::string permissions;  // with DDS-Security on: the permissions file in force
    std::chrono::steady_clock::time_point created = std::chrono::steady_clock::now();
    std::unique_ptr<eprosima::fastdds::dds::DomainParticipantListener> listener;
    std::atomic<std::uint64_t> participants_lost{0};  // not heard within their lease (killed, cut off)
    std::mutex mutex;
    std::map<std::string, eprosima::fastdds::dds::Topic*> topics;
    ParticipantIdClaim participant_id;  // released after the participant is deleted (~Core's body)

    ~Core();
    eprosima::fastdds::dds::Topic* topic(std::string_view name, eprosima::fastdds::dds::TypeSupport type);
};

/// Waits until `count()` reaches `at_least`; polling keeps it free of listener plumbing.
template <class Count>
bool wait_until(Count count, std::size_t at_least, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (count() < at_least) {
        if (std::chrono::steady_clock::now() >= deadline) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
}

/// Logs (debug) a writer's first sample, with the time since its participant was created.
void log_first_write(const Core& core, eprosima::fastdds::dds::DataWriter* writer);

/// What a reader has noticed about its writers, counted since it was created.
struct ReaderHealth {
    std::uint64_t deadlines_missed = 0;  // silences longer than the topic's deadline, while writers were matched
    std::uint64_t writers_joined = 0;
    std::uint64_t writers_lost = 0;  // unmatched: gone, stopped, or not heard within the participant lease
    std::size_t writers = 0;         // matched now
    bool silent = false;             // in a silence that has not ended yet
};

/// Every reader's listener: logs a writer that joins or is lost, a silence past the topic's deadline
/// (while a writer is matched: a writer that left has said so) and the end of that silence.
class ReaderWatch : public eprosima::fastdds::dds::DataReaderListener {
public:
    ReaderWatch(std::string topic, std::chrono::steady_clock::time_point since)
        : topic_(std::move(topic)), since_(since) {}
    void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                                 const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override;
    void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader* reader,
                                      const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) override;
    /// Polled readers: a sample arrived (it is taken later).
    void on_data_available(eprosima::fastdds::dds::DataReader* /*reader*/) override { heard(); }
    /// A sample arrived: a silence, if any, has ended.
    void heard();
    ReaderHealth health() const;

private:
    std::string topic_;
    std::chrono::steady_clock::time_point since_;  // the participant's creation
    mutable std::mutex mutex_;
    ReaderHealth health_;
    bool heard_ = false;
    std::chrono::steady_clock::time_point silent_since_;
};

}  // namespace detail

/// A typed DataWriter. write() never blocks on slow readers for KEEP_LAST topics.
template <class Sample>
class Writer {
public:
    Writer(std::shared_ptr<detail::Core> core, eprosima::fastdds::dds::DataWriter* writer)
        : core_(std::move(core)), writer_(writer) {}
    Writer(Writer&& other) noexcept
        : core_(std::move(other.core_)),
          writer_(std::exchange(other.writer_, nullptr)),
          failed_writes_(other.failed_writes_),
          written_(other.written_) {}
    Writer& operator=(Writer&& other) noexcept {
        if (this != &other) {
            release();
            core_ = std::move(other.core_);
            writer_ = std::exchange(other.writer_, nullptr);
            failed_writes_ = other.failed_writes_;
            written_ = other.written_;
        }
        return *this;
    }
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;
    ~Writer() { release(); }

    /// Publishes one sample; false when Fast DDS refused it (counted in failed_writes()).
    bool write(const Sample& sample) {
        // Fast DDS takes a non-const pointer but does not modify the sample.
        const bool ok = writer_->write(const_cast<Sample*>(&sample));
        if (!ok) ++failed_writes_;
        if (ok && !written_) {
            written_ = true;
            detail::log_first_write(*core_, writer_);
        }
        return ok;
    }
    std::size_t matched() const {
        eprosima::fastdds::dds::PublicationMatchedStatus status;
        writer_->get_publication_matched_status(status);
        return static_cast<std::size_t>(status.current_count);
    }
    bool wait_for_matched(std::size_t at_least, std::chrono::milliseconds timeout) const {
        return detail::wait_until([this] { return matched(); }, at_least, timeout);
    }
    /// Blocks until every matched reader has acknowledged every sample written (reliable topics), or
    /// the timeout passes; false on timeout.
    bool wait_for_acknowledgments(std::chrono::milliseconds timeout) const {
        const auto seconds = std::chrono::duration<double>(timeout).count();
        return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(seconds)) ==
               eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
    }
    std::uint64_t failed_writes() const { return failed_writes_; }
    eprosima::fastdds::dds::DataWriter* raw() const { return writer_; }

private:
    void release() {
        if (writer_ != nullptr) core_->publisher->delete_datawriter(std::exchange(writer_, nullptr));
    }

    std::shared_ptr<detail::Core> core_;
    eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
    std::uint64_t failed_writes_ = 0;
    bool written_ = false;
};

/// A typed DataReader, polled (take_latest / take_all) or driven by a callback on Fast DDS's thread.
template <class Sample>
class Reader {
public:
    /// The sample is the reader's, reused for the next one: a callback may move from it.
    using Callback = std::function<void(Sample&)>;

    Reader(std::shared_ptr<detail::Core> core, eprosima::fastdds::dds::DataReader* reader,
           std::unique_ptr<detail::ReaderWatch> listener)
        : core_(std::move(core)), reader_(reader), listener_(std::move(listener)) {}
    Reader(Reader&& other) noexcept
        : core_(std::move(other.core_)),
          reader_(std::exchange(other.reader_, nullptr)),
          listener_(std::move(other.listener_)) {}
    Reader& operator=(Reader&& other) noexcept {
        if (this != &other) {
            release();
            core_ = std::move(other.core_);
            reader_ = std::exchange(other.reader_, nullptr);
            listener_ = std::move(other.listener_);
        }
        return *this;
    }
    Reader(const Reader&) = delete;
    Reader& operator=(const Reader&) = delete;
    ~Reader() { release(); }

    /// Takes every available sample, calling `on_sample` for each valid one; returns how many.
    template <class Fn>
    std::size_t take_all(Fn&& on_sample) {
        return take_all_from(reader_, std::forward<Fn>(on_sample));
    }
    /// Takes everything available and keeps only the newest sample; false when there was none.
    bool take_latest(Sample& out) {
        return take_all([&out](Sample& s) { out = std::move(s); }) > 0;
    }
    /// Blocks until unread data arrives or the timeout passes.
    bool wait_for_data(std::chrono::milliseconds timeout) {
        const auto seconds = std::chrono::duration<double>(timeout).count();
        return reader_->wait_for_unread_message(eprosima::fastrtps::Duration_t(seconds));
    }
    std::size_t matched() const {
        eprosima::fastdds::dds::SubscriptionMatchedStatus status;
        reader_->get_subscription_matched_status(status);
        return static_cast<std::size_t>(status.current_count);
    }
    bool wait_for_matched(std::size_t at_least, std::chrono::milliseconds timeout) const {
        return detail::wait_until([this] { return matched(); }, at_least, timeout);
    }
    /// Deadlines missed and writers joined or lost so far (each is also logged as it happens).
    detail::ReaderHealth health() const { return listener_->health(); }
    eprosima::fastdds::dds::DataReader* raw() const { return reader_; }

    template <class Fn>
    static std::size_t take_all_from(eprosima::fastdds::dds::DataReader* reader, Fn&& on_sample) {
        std::size_t taken = 0;
        Sample sample;
        eprosima::fastdds::dds::SampleInfo info;
        while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
            if (!info.valid_data) continue;
            on_sample(sample);
            ++taken;
        }
        return taken;
    }

private:
    void release() {
        if (reader_ == nullptr) return;
        reader_->set_listener(nullptr);
        core_->subscriber->delete_datareader(std::exchange(reader_, nullptr));
    }

    std::shared_ptr<detail::Core> core_;
    eprosima::fastdds::dds::DataReader* reader_ = nullptr;
    std::unique_ptr<detail::ReaderWatch> listener_;
};

/// A reader callback for a topic whose writer writes the same sample again (the simulator's map and
/// ships' list, for a late reader that missed the TRANSIENT_LOCAL history: eProsima/Fast-DDS#3822):
/// passes a sample to `on_new` only when it differs from the last one passed (the first always),
/// and calls `on_repeat` for a copy equal to it. The last sample is kept in the callback itself: a
/// reader's callbacks run one after another. `on_new` may move from the sample.
template <class Sample, class OnNew, class OnRepeat>
typename Reader<Sample>::Callback unless_repeated(OnNew on_new, OnRepeat on_repeat) {
    return [last = std::optional<Sample>{}, on_new = std::move(on_new),
            on_repeat = std::move(on_repeat)](Sample& sample) mutable {
        if (last && *last == sample) {
            on_repeat();
            return;
        }
        last = sample;
        on_new(sample);
    };
}

namespace detail {
template <class Sample>
class CallbackListener : public ReaderWatch {
public:
    CallbackListener(std::string topic, std::chrono::steady_clock::time_point since,
                     typename Reader<Sample>::Callback callback)
        : ReaderWatch(std::move(topic), since), callback_(std::move(callback)) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
        if (Reader<Sample>::take_all_from(reader, [this](Sample& s) { callback_(s); }) > 0) heard();
    }

private:
    typename Reader<Sample>::Callback callback_;
};
}  // namespace detail

/// QoS adjustments a caller may make on top of a named profile (tests, tools).
struct EndpointTweaks {
    std::optional<std::int32_t> depth;        // a deeper KEEP_LAST history, e.g. to check that no frame is lost
    std::optional<std::int32_t> deadline_ms;  // another deadline (0: none)
};

class Participant {
public:
    explicit Participant(const ParticipantOptions& options = {});
    Participant(const Participant&) = delete;
    Participant& operator=(const Participant&) = delete;
    ~Participant();

    int domain_id() const { return domain_id_; }
    /// The RTPS participant id navint chose (detail::ParticipantIdClaim), or -1 where Fast DDS chose.
    std::int32_t participant_id() const { return core_->participant_id.id(); }
    /// Remote participants dropped because they were not heard within their lease (each logged).
    std::uint64_t participants_lost() const { return core_->participants_lost.load(); }
    const std::string& topic_prefix() const { return core_->topic_prefix; }

    template <class Sample, class TypeSupport>
    Writer<Sample> writer(const TopicDef<Sample, TypeSupport>& topic, const EndpointTweaks& tweaks = {}) {
        auto* t = core_->topic(topic.name, eprosima::fastdds::dds::TypeSupport(new SafeType<TypeSupport>()));
        auto qos = resolve_writer_qos(topic.qos, tweaks);
        auto* w = core_->publisher->create_datawriter(t, qos);
        if (w == nullptr && !core_->permissions.empty()) {
            throw DdsError("create_datawriter(" + t->get_name() + "): refused with DDS-Security on: the permissions " +
                           core_->permissions + " do not let this participant publish it");
        }
        check_created(w, "create_datawriter(" + t->get_name() + ")");
        return Writer<Sample>(core_, w);
    }

    /// A reader; with a callback, every sample is delivered on Fast DDS's thread as it arrives.
    template <class Sample, class TypeSupport>
    Reader<Sample> reader(const TopicDef<Sample, TypeSupport>& topic, typename Reader<Sample>::Callback callback = {},
                          const EndpointTweaks& tweaks = {}) {
        auto* t = core_->topic(topic.name, eprosima::fastdds::dds::TypeSupport(new SafeType<TypeSupport>()));
        auto qos = resolve_reader_qos(topic.qos, tweaks);
        std::unique_ptr<detail::ReaderWatch> listener;
        if (callback) {
            listener =
                std::make_unique<detail::CallbackListener<Sample>>(t->get_name(), core_->created, std::move(callback));
        } else {
            listener = std::make_unique<detail::ReaderWatch>(t->get_name(), core_->created);
        }
        auto* r = check_created(core_->subscriber->create_datareader(t, qos, listener.get()),
                                "create_datareader(" + t->get_name() + ")");
        return Reader<Sample>(core_, r, std::move(listener));
    }

private:
    eprosima::fastdds::dds::DataWriterQos resolve_writer_qos(const QosProfile& profile,
                                                             const EndpointTweaks& tweaks) const;
    eprosima::fastdds::dds::DataReaderQos resolve_reader_qos(const QosProfile& profile,
                                                             const EndpointTweaks& tweaks) const;

    std::shared_ptr<detail::Core> core_;
    int domain_id_ = 0;
};

}  // namespace navint::dds
