#include "navint/dds/participant.hpp"

#include "navint/common/error.hpp"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>
#include <tinyxml2.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <array>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

namespace navint::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

int domain_from_env() {
    const char* env = std::getenv("NAVINT_DOMAIN");
    if (env == nullptr || *env == '\0') return 0;
    const std::string_view text(env);
    int domain = -1;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), domain);
    if (error != std::errc() || end != text.data() + text.size() || domain < 0 || domain > 232) {
        throw ConfigError("NAVINT_DOMAIN='" + std::string(text) + "' is not a DDS domain id (an integer in 0..232)");
    }
    return domain;
}

namespace detail {

namespace {

// Where boost::interprocess's shm_open puts Fast DDS's shared memory on Linux, and its names.
constexpr std::string_view kShmDir = "/dev/shm";
constexpr std::string_view kPortPrefix = "/dev/shm/fastrtps_port";
constexpr std::uint32_t kSharedMemorySegmentBytes = 16U << 20U;  // a participant's data segment
constexpr std::uint64_t kSharedMemoryPortBytes = 64U << 10U;     // a port's file (52 kB in 2.9.1)

std::mutex claimed_ids_mutex;
std::set<std::int32_t> claimed_ids;  // this process's participants' ids, from ParticipantIdClaim

/// Calls `visit` with each entry of `dir`; stops quietly where the directory cannot be read any
/// more (a process's /proc directories vanish with it; a range-for's increment would throw).
template <class Visit>
void for_each_entry(const std::filesystem::path& dir, Visit visit) {
    std::error_code error;
    for (std::filesystem::directory_iterator it(dir, error), end; !error && it != end; it.increment(error)) visit(*it);
}

/// Calls `visit` with the /proc directory of every live process.
template <class Visit>
void for_each_process(Visit visit) {
    for_each_entry("/proc", [&](const std::filesystem::directory_entry& entry) {
        const std::string pid = entry.path().filename().string();
        if (!pid.empty() && pid.find_first_not_of("0123456789") == std::string::npos) visit(entry.path());
    });
}

/// The inodes of Fast DDS's shared-memory ports (/dev/shm/fastrtps_portN: boost::interprocess's
/// shm_open on Linux) that a live process has mapped, as far as this one may read /proc/PID/maps:
/// another user's processes cannot open this user's ports anyway.
std::set<ino_t> mapped_shared_memory_ports() {
    std::set<ino_t> mapped;
    for_each_process([&](const std::filesystem::path& process) {
        std::ifstream maps(process / "maps");
        std::string line;
        while (std::getline(maps, line)) {
            if (line.find(kPortPrefix) == std::string::npos) continue;
            std::istringstream fields(line);
            std::string address, perms, offset, device;
            unsigned long long inode = 0;
            if (fields >> address >> perms >> offset >> device >> inode) mapped.insert(static_cast<ino_t>(inode));
        }
    });
    return mapped;
}

/// The inodes of the shared-memory ports that a live process has open as a file (as far as this one
/// may read /proc/PID/fd): a port's maker holds it so from shm_open until it has mapped it.
std::set<ino_t> opened_shared_memory_ports() {
    std::set<ino_t> opened;
    for_each_process([&](const std::filesystem::path& process) {
        for_each_entry(process / "fd", [&](const std::filesystem::directory_entry& fd) {
            std::error_code link_error;
            const auto target = std::filesystem::read_symlink(fd.path(), link_error);
            if (link_error || target.native().rfind(kPortPrefix, 0) != 0) return;
            struct stat file {};
            if (::stat(fd.path().c_str(), &file) == 0) opened.insert(file.st_ino);
        });
    });
    return opened;
}

/// The inodes of the shared-memory ports a live process holds: open (read first: a maker that
/// closes its file in between has mapped it by then) or mapped.
std::set<ino_t> held_shared_memory_ports() {
    std::set<ino_t> held = opened_shared_memory_ports();
    held.merge(mapped_shared_memory_ports());
    return held;
}

/// Whether a unicast port's shared-memory port is in use: its file exists and a live process maps it
/// (its listener, or a peer that still writes into the port of a listener that died), or it is
/// half made: remove_half_made_shared_memory_ports, run just before, left it to a maker at work. A
/// whole file no one maps is what a killed process left: Fast DDS resets it, safely.
/// The highest participant id of a domain: past it, an id's ports would run into the next domain's
/// (RTPS 9.6.1.1's default gains: 119).
std::int32_t last_participant_id(const eprosima::fastrtps::rtps::PortParameters& ports) {
    return static_cast<std::int32_t>((ports.domainIDGain - ports.offsetd3) / ports.participantIDGain);
}

bool shared_memory_port_in_use(std::uint32_t port, std::optional<std::set<ino_t>>& mapped) {
    const std::string path = std::string(kPortPrefix) + std::to_string(port);
    struct stat file {};
    if (::stat(path.c_str(), &file) != 0) return false;
    if (shared_memory_port_half_made(path)) return true;
    if (!mapped) mapped = mapped_shared_memory_ports();
    return mapped->count(file.st_ino) != 0;
}

}  // namespace

bool shared_memory_port_half_made(const std::filesystem::path& file) {
    std::error_code error;
    const auto size = std::filesystem::file_size(file, error);
    if (error) return false;
    if (size == 0) return true;   // boost waits for the file to grow
    if (size == 1) return false;  // boost calls it corrupt: Fast DDS replaces it
    // boost::interprocess's managed segment begins with its maker's state (a 32-bit word): 0 made,
    // 1 being initialised, 2 ready (anything else: corrupt). Bytes past the end of the file read as 0.
    std::array<unsigned char, 4> word{};
    std::ifstream in(file, std::ios::binary);
    in.read(reinterpret_cast<char*>(word.data()), static_cast<std::streamsize>(word.size()));
    if (in.gcount() == 0) return false;  // unreadable: not ours to judge
    std::uint32_t state = 0;
    std::memcpy(&state, word.data(), word.size());
    return state == 0 || state == 1;
}

std::size_t remove_half_made_shared_memory_ports(std::uint32_t first_port, std::uint32_t end_port) {
    // The half-made ports first, then who holds what: a maker alive now made its file before the
    // look at /proc, so it holds it then (a file made after is not a candidate).
    std::vector<std::pair<std::filesystem::path, ino_t>> candidates;
    for_each_entry(kShmDir, [&](const std::filesystem::directory_entry& entry) {
        const std::string path = entry.path().string();
        if (path.rfind(kPortPrefix, 0) != 0) return;
        const std::string_view digits = std::string_view(path).substr(kPortPrefix.size());
        std::uint32_t port = 0;
        const auto [end, parse_error] = std::from_chars(digits.data(), digits.data() + digits.size(), port);
        if (parse_error != std::errc() || end != digits.data() + digits.size()) return;  // its _el, _sl files
        if (port < first_port || port >= end_port) return;
        struct stat file {};
        if (::stat(path.c_str(), &file) != 0 || !shared_memory_port_half_made(entry.path())) return;
        candidates.emplace_back(entry.path(), file.st_ino);
    });
    if (candidates.empty()) return 0;
    const std::set<ino_t> held = held_shared_memory_ports();
    std::size_t removed = 0;
    for (const auto& [path, inode] : candidates) {
        if (held.count(inode) != 0) continue;  // its maker is at work
        struct stat file {};
        if (::stat(path.c_str(), &file) != 0 || file.st_ino != inode) continue;  // made anew meanwhile
        std::error_code remove_error;
        if (std::filesystem::remove(path, remove_error)) {
            ++removed;
            spdlog::info(
                "DDS: removed the shared-memory port {}, left half made by a process that died while making it: "
                "opening it would wait for ever",
                path.string());
        }
    }
    return removed;
}

std::uint64_t shared_memory_bytes_needed() { return kSharedMemorySegmentBytes + 2 * kSharedMemoryPortBytes; }

bool shared_memory_fits(std::uint64_t free_bytes) { return free_bytes >= shared_memory_bytes_needed(); }

std::size_t remove_dead_shared_memory_segments(std::chrono::seconds older_than) {
    std::size_t removed = 0;
    const auto now = std::filesystem::file_time_type::clock::now();
    for_each_entry(kShmDir, [&](const std::filesystem::directory_entry& entry) {
        // A data segment's lock: "fastrtps_" + 16 hex digits + "_el" (ports, "fastrtps_portN", stay).
        const std::string name = entry.path().filename().string();
        constexpr std::string_view prefix = "fastrtps_", suffix = "_el";
        if (name.size() != prefix.size() + 16 + suffix.size() || name.rfind(prefix, 0) != 0 ||
            name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0 ||
            name.find_first_not_of("0123456789abcdef", prefix.size()) != name.size() - suffix.size()) {
            return;
        }
        std::error_code age_error;
        const auto modified = std::filesystem::last_write_time(entry.path(), age_error);
        if (age_error || now - modified < older_than) return;  // its owner may be about to lock it
        const int fd = ::open(entry.path().c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) return;
        const bool owner_alive = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
        if (!owner_alive) {
            std::error_code error;
            std::filesystem::remove(entry.path().parent_path() / name.substr(0, name.size() - suffix.size()), error);
            std::filesystem::remove(entry.path(), error);
            ++removed;
        }
        ::close(fd);  // releases the lock taken
    });
    if (removed > 0) spdlog::debug("DDS: removed {} shared-memory segment(s) of processes that died", removed);
    return removed;
}

ParticipantIdClaim::ParticipantIdClaim(fdds::DomainParticipantQos& qos, int domain_id) {
    // Once per process: what the dead left does not come back between one participant and the next
    // (navint run makes six in a row).
    static std::once_flag cleaned;
    std::call_once(cleaned, [] { remove_dead_shared_memory_segments(); });
    auto& wire = qos.wire_protocol();
    const auto& ports = wire.port;
    const std::uint32_t base = ports.portBase + ports.domainIDGain * static_cast<std::uint32_t>(domain_id);
    std::lock_guard lock(claimed_ids_mutex);
    // Every participant: any of the domain's ports it opens (its own, or a peer's) must be whole.
    remove_half_made_shared_memory_ports(base, base + ports.domainIDGain);
    if (wire.participant_id >= 0) return;
    const std::int32_t last = last_participant_id(ports);
    std::optional<std::set<ino_t>> mapped;  // read once, when a whole port file is found
    std::int32_t skipped = 0;
    for (std::int32_t id = 0; id <= last; ++id) {
        const std::uint32_t gain = ports.participantIDGain * static_cast<std::uint32_t>(id);
        if (claimed_ids.count(id) != 0) continue;
        if (shared_memory_port_in_use(base + ports.offsetd1 + gain, mapped) ||
            shared_memory_port_in_use(base + ports.offsetd3 + gain, mapped)) {
            ++skipped;
            continue;
        }
        claimed_ids.insert(id);
        id_ = id;
        wire.participant_id = id;
        if (skipped > 0) {
            spdlog::debug(
                "DDS: participant id {} (domain {}): the shared-memory ports of {} lower id(s) are in use, "
                "by a live participant or by peers of one that died",
                id, domain_id, skipped);
        }
        return;
    }
    spdlog::warn(
        "DDS: the shared-memory ports of every participant id of domain {} are in use ({} ids: by live "
        "participants, or by peers of ones that died); Fast DDS chooses the ports, and if they are a dead "
        "participant's, the peers that still write into its old port will not be heard",
        domain_id, skipped);
}

ParticipantIdClaim& ParticipantIdClaim::operator=(ParticipantIdClaim&& other) noexcept {
    if (this != &other) {
        ParticipantIdClaim released(std::move(*this));
        id_ = std::exchange(other.id_, -1);
    }
    return *this;
}

ParticipantIdClaim::~ParticipantIdClaim() {
    if (id_ < 0) return;
    std::lock_guard lock(claimed_ids_mutex);
    claimed_ids.erase(id_);
}

Core::~Core() {
    if (participant == nullptr) return;
    // Readers and writers are gone (they hold this Core); remove what is left.
    const auto rc = participant->delete_contained_entities();
    if (rc != ReturnCode_t::RETCODE_OK) spdlog::warn("DDS: delete_contained_entities: {}", return_code_name(rc));
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
}

fdds::Topic* Core::topic(std::string_view name, fdds::TypeSupport type) {
    const std::string full_name = topic_prefix + std::string(name);
    std::lock_guard lock(mutex);
    if (const auto it = topics.find(full_name); it != topics.end()) return it->second;
    const std::string type_name = type.get_type_name();
    if (participant->find_type(type_name).empty())
        check(type.register_type(participant), "register_type(" + type_name + ")");
    auto* topic = check_created(participant->create_topic(full_name, type_name, fdds::TOPIC_QOS_DEFAULT),
                                "create_topic(" + full_name + ")");
    topics.emplace(full_name, topic);
    return topic;
}

void ReaderWatch::on_subscription_matched(fdds::DataReader* /*reader*/, const fdds::SubscriptionMatchedStatus& status) {
    std::lock_guard lock(mutex_);
    health_.writers = static_cast<std::size_t>(std::max(0, status.current_count));
    if (status.current_count_change > 0) {
        health_.writers_joined += static_cast<std::uint64_t>(status.current_count_change);
        spdlog::debug("DDS: {}: a writer joined ({} matched)", topic_, status.current_count);
    } else if (status.current_count_change < 0) {
        health_.writers_lost += static_cast<std::uint64_t>(-status.current_count_change);
        health_.silent = false;  // a silence with no writer is not a missed deadline
        spdlog::debug("DDS: {}: a writer left or was lost ({} matched)", topic_, status.current_count);
    }
}

void ReaderWatch::on_requested_deadline_missed(fdds::DataReader* reader,
                                               const fdds::RequestedDeadlineMissedStatus& /*status*/) {
    std::lock_guard lock(mutex_);
    if (health_.writers == 0 || health_.silent) return;
    health_.silent = true;
    ++health_.deadlines_missed;
    fdds::DataReaderQos qos;
    reader->get_qos(qos);
    const auto period = std::chrono::nanoseconds(qos.deadline().period.to_ns());
    silent_since_ = std::chrono::steady_clock::now() - period;
    spdlog::warn("DDS: {}: no sample for {:.1f} s while {} writer(s) matched: stopped or stuck?", topic_,
                 std::chrono::duration<double>(period).count(), health_.writers);
}

namespace {
double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

void log_first_write(const Core& core, fdds::DataWriter* writer) {
    spdlog::debug("DDS: {}: first sample written {:.2f} s after start", writer->get_topic()->get_name(),
                  seconds_since(core.created));
}

void ReaderWatch::heard() {
    std::lock_guard lock(mutex_);
    if (!heard_) {
        heard_ = true;
        spdlog::debug("DDS: {}: first sample received {:.2f} s after start", topic_, seconds_since(since_));
    }
    if (!health_.silent) return;
    health_.silent = false;
    spdlog::info("DDS: {}: samples again after {:.1f} s of silence", topic_, seconds_since(silent_since_));
}

ReaderHealth ReaderWatch::health() const {
    std::lock_guard lock(mutex_);
    return health_;
}

}  // namespace detail

namespace {

/// Logs remote participants as they come and go; one not heard within its lease (killed, cut off by
/// the network) is a warning.
class ParticipantWatch : public fdds::DomainParticipantListener {
public:
    explicit ParticipantWatch(detail::Core& core) : core_(core) {}
    void on_participant_discovery(fdds::DomainParticipant* /*participant*/,
                                  eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
        using Info = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
        const std::string name = info.info.m_participantName.to_string();
        switch (info.status) {
            case Info::DISCOVERED_PARTICIPANT:
                spdlog::debug("DDS: participant '{}' discovered", name);
                break;
            case Info::REMOVED_PARTICIPANT:
                spdlog::debug("DDS: participant '{}' left", name);
                break;
            case Info::DROPPED_PARTICIPANT:
                ++core_.participants_lost;
                spdlog::warn("DDS: participant '{}' lost: not heard within its lease ({:.1f} s)", name,
                             static_cast<double>(info.info.m_leaseDuration.to_ns()) * 1e-9);
                break;
            default:
                break;
        }
    }

private:
    detail::Core& core_;
};

template <class Qos>
void apply(const EndpointTweaks& tweaks, Qos& qos) {
    if (tweaks.deadline_ms) qos.deadline().period = deadline_period(*tweaks.deadline_ms);
    if (!tweaks.depth) return;
    qos.history().depth = *tweaks.depth;
    qos.resource_limits().max_samples_per_instance = *tweaks.depth;
    qos.resource_limits().max_samples = *tweaks.depth * qos.resource_limits().max_instances;
}

/// Shared memory with room for a frame's samples in flight to every reader: Fast DDS's default
/// segment (512 kB) is smaller than one frame's views at 200 ships (600 kB), and the fragments that
/// do not fit are lost and repaired by the reliability protocol, a heartbeat round later.
std::shared_ptr<eprosima::fastdds::rtps::SharedMemTransportDescriptor> shared_memory() {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(detail::kSharedMemorySegmentBytes);
    return shm;
}

/// Whether this participant may use shared memory: where /dev/shm has no room for its segment it
/// talks over UDP alone, with a warning, instead of dying of SIGBUS inside Fast DDS. A /dev/shm that
/// cannot be asked about (statvfs fails) is left to Fast DDS, as before this check.
bool shared_memory_has_room(const std::string& participant) {
    struct statvfs fs {};
    if (::statvfs(std::string(detail::kShmDir).c_str(), &fs) != 0) return true;
    const std::uint64_t free_bytes = static_cast<std::uint64_t>(fs.f_bavail) * fs.f_frsize;
    if (detail::shared_memory_fits(free_bytes)) return true;
    spdlog::warn(
        "DDS: {}: {} has {:.1f} MB free, less than the {:.1f} MB of shared memory a participant makes; this one "
        "talks over UDP only (in a container, give it a larger /dev/shm: docker's --shm-size, compose's shm_size)",
        participant, detail::kShmDir, static_cast<double>(free_bytes) / 1048576.0,
        static_cast<double>(detail::shared_memory_bytes_needed()) / 1048576.0);
    return false;
}

void restrict_to_loopback(fdds::DomainParticipantQos& qos, int domain_id) {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    qos.transport().user_transports.push_back(udp);
    if (shared_memory_has_room(qos.name().to_string())) qos.transport().user_transports.push_back(shared_memory());
    qos.transport().use_builtin_transports = false;
    // Unicast discovery on loopback: the well-known metatraffic ports (RTPS 9.6.1.1) of every
    // participant id of the domain, as Fast DDS computes them for a port-less initial peer. Every id,
    // not the first few: dead participants' ports that peers still hold push new ones up
    // (detail::ParticipantIdClaim), and two past the list would never meet. 120 small datagrams an
    // announcement on loopback.
    auto& builtin = qos.wire_protocol().builtin;
    builtin.avoid_builtin_multicast = true;
    const auto& ports = qos.wire_protocol().port;
    const auto last = static_cast<std::uint32_t>(detail::last_participant_id(ports));
    for (std::uint32_t participant_id = 0; participant_id <= last; ++participant_id) {
        eprosima::fastrtps::rtps::Locator_t peer;
        eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
        peer.port = ports.portBase + ports.domainIDGain * static_cast<std::uint32_t>(domain_id) + ports.offsetd1 +
                    ports.participantIDGain * participant_id;
        builtin.initialPeersList.push_back(peer);
    }
}

}  // namespace

std::string discovery_servers_from_env() {
    for (const char* name : {"NAVINT_DISCOVERY_SERVER", "ROS_DISCOVERY_SERVER"}) {
        if (const char* env = std::getenv(name); env != nullptr && *env != '\0') return env;
    }
    return {};
}

std::string security_role_of(const ParticipantOptions& options) {
    if (!options.security_role.empty()) return options.security_role;
    const std::string_view prefix = "navint-";
    return options.name.rfind(prefix, 0) == 0 ? options.name.substr(prefix.size()) : options.name;
}

namespace {

std::string security_dir_of(const ParticipantOptions& options) {
    if (options.security_dir) return *options.security_dir;
    const char* env = std::getenv("NAVINT_SECURITY_DIR");
    return env != nullptr ? env : "";
}

/// Authentication (PKI-DH), access control (signed governance and permissions) and encryption
/// (AES-GCM-GMAC) from the files of make_certs.sh; ConfigError naming the file that is missing.
void enable_security(fdds::DomainParticipantQos& qos, const std::filesystem::path& dir, const std::string& role) {
    const std::filesystem::path mine = dir / role;
    for (const auto& file :
         {dir / "ca.pem", dir / "governance.p7s", mine / "cert.pem", mine / "key.pem", mine / "permissions.p7s"}) {
        if (!std::filesystem::is_regular_file(file)) {
            throw ConfigError("DDS-Security (" + dir.string() + ", role '" + role + "'): " + file.string() +
                              " is missing (deploy/security/make_certs.sh makes every role's files)");
        }
    }
    auto uri = [](const std::filesystem::path& p) { return "file://" + std::filesystem::absolute(p).string(); };
    auto& props = qos.properties().properties();
    props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(dir / "ca.pem"));
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(mine / "cert.pem"));
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(mine / "key.pem"));
    props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(dir / "ca.pem"));
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(dir / "governance.p7s"));
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(mine / "permissions.p7s"));
    props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

std::optional<std::string> default_participant_profile(const std::string& file) {
    tinyxml2::XMLDocument doc;
    if (doc.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS) return std::nullopt;
    const tinyxml2::XMLElement* root = doc.RootElement();
    if (root == nullptr) return std::nullopt;
    // <dds><profiles>…</profiles></dds>, or <profiles> alone.
    const tinyxml2::XMLElement* profiles =
        std::string_view(root->Name()) == "profiles" ? root : root->FirstChildElement("profiles");
    if (profiles == nullptr) return std::nullopt;
    for (const auto* p = profiles->FirstChildElement("participant"); p != nullptr;
         p = p->NextSiblingElement("participant")) {
        if (p->BoolAttribute("is_default_profile") && p->Attribute("profile_name") != nullptr)
            return std::string(p->Attribute("profile_name"));
    }
    return std::nullopt;
}

fdds::DomainParticipantQos participant_qos(const ParticipantOptions& options, int domain_id) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    // Fast DDS 2.9 reads FASTRTPS_DEFAULT_PROFILES_FILE when it makes a participant from its default
    // QoS, not before get_default_participant_qos(): load it first, or its participant profile (a
    // role's transports, a lease) would be read and never used.
    check(factory->load_profiles(), "loading FASTRTPS_DEFAULT_PROFILES_FILE");
    fdds::DomainParticipantQos qos;
    check(factory->get_default_participant_qos(qos), "get_default_participant_qos");
    if (!options.profiles_file.empty()) {
        check(factory->load_XML_profiles_file(options.profiles_file),
              "loading XML profiles '" + options.profiles_file + "'");
        // Loading a file does not make its default participant profile the default QoS: ask by name.
        if (const auto name = default_participant_profile(options.profiles_file)) {
            check(factory->get_participant_qos_from_profile(*name, qos),
                  "participant profile '" + *name + "' of '" + options.profiles_file + "'");
        }
    }
    qos.name(options.name);
    // A dead participant noticed within participant_lease_s, unless an XML profile chose a lease.
    auto& discovery_config = qos.wire_protocol().builtin.discovery_config;
    if (discovery_config.leaseDuration == eprosima::fastrtps::rtps::DiscoverySettings().leaseDuration) {
        discovery_config.leaseDuration = eprosima::fastrtps::Duration_t(static_cast<long double>(participant_lease_s));
        discovery_config.leaseDuration_announcementperiod =
            eprosima::fastrtps::Duration_t(static_cast<long double>(participant_announcement_s));
    }
    if (options.loopback_only) {
        restrict_to_loopback(qos, domain_id);
    } else if (qos.transport().use_builtin_transports && qos.transport().user_transports.empty()) {
        // Fast DDS's builtin transports (UDPv4 and shared memory), with a larger shared memory segment.
        qos.transport().user_transports.push_back(
            std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
        if (shared_memory_has_room(options.name)) qos.transport().user_transports.push_back(shared_memory());
        qos.transport().use_builtin_transports = false;
    }
    if (const auto faults = options.faults ? options.faults : faults_from_env()) {
        inject(*faults, qos, options.loopback_only);
        spdlog::warn("DDS: {}: {}", options.name, describe(*faults));
    }
    // A server is never made a client of the servers the environment names.
    const std::string servers =
        options.serve_discovery ? std::string() : options.discovery_servers.value_or(discovery_servers_from_env());
    if (!servers.empty()) {
        namespace rtps = eprosima::fastrtps::rtps;
        auto& discovery = qos.wire_protocol().builtin.discovery_config;
        rtps::RemoteServerList_t list;
        if (!rtps::load_environment_server_info(servers, list) || list.empty()) {
            throw ConfigError("discovery server list '" + servers +
                              "': expected ADDRESS:PORT entries separated by ';' (the n-th entry is server id n)");
        }
        discovery.discoveryProtocol =
            options.super_client ? rtps::DiscoveryProtocol_t::SUPER_CLIENT : rtps::DiscoveryProtocol_t::CLIENT;
        discovery.m_DiscoveryServers = std::move(list);
        // The servers replace the loopback set-up's unicast peers.
        qos.wire_protocol().builtin.initialPeersList.clear();
    }
    if (options.serve_discovery) {
        namespace rtps = eprosima::fastrtps::rtps;
        const auto& [id, address] = *options.serve_discovery;
        const auto colon = address.rfind(':');
        rtps::Locator_t where;
        int port = -1;
        if (colon != std::string::npos) {
            const auto digits = address.substr(colon + 1);
            const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), port);
            if (error != std::errc() || end != digits.data() + digits.size()) port = -1;
        }
        if (port <= 0 || port > 65535 || !rtps::IPLocator::setIPv4(where, address.substr(0, colon))) {
            throw ConfigError("discovery server address '" + address + "': expected IPv4:PORT, e.g. 0.0.0.0:11811");
        }
        where.port = static_cast<std::uint32_t>(port);
        if (id < 0 || id > 255 || !rtps::get_server_client_default_guidPrefix(id, qos.wire_protocol().prefix)) {
            throw ConfigError("discovery server id " + std::to_string(id) + ": expected 0..255");
        }
        auto& builtin = qos.wire_protocol().builtin;
        builtin.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::SERVER;
        builtin.initialPeersList.clear();
        builtin.metatrafficUnicastLocatorList.clear();
        builtin.metatrafficUnicastLocatorList.push_back(where);
    }
    if (const std::string dir = security_dir_of(options); !dir.empty())
        enable_security(qos, dir, security_role_of(options));
    return qos;
}

Participant::Participant(const ParticipantOptions& options) : core_(std::make_shared<detail::Core>()) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    domain_id_ = options.domain_id.value_or(domain_from_env());
    fdds::DomainParticipantQos qos = participant_qos(options, domain_id_);
    core_->participant_id = detail::ParticipantIdClaim(qos, domain_id_);
    core_->topic_prefix = options.topic_prefix;
    const std::string security = security_dir_of(options);
    if (!security.empty())
        core_->permissions = (std::filesystem::path(security) / security_role_of(options) / "permissions.p7s").string();
    core_->listener = std::make_unique<ParticipantWatch>(*core_);
    core_->participant = factory->create_participant(static_cast<fdds::DomainId_t>(domain_id_), qos,
                                                     core_->listener.get(), fdds::StatusMask::none());
    if (core_->participant == nullptr && !security.empty()) {
        throw DdsError("create_participant(domain " + std::to_string(domain_id_) + "): refused with DDS-Security on (" +
                       security + ", role '" + security_role_of(options) +
                       "'): a certificate, key, governance or permissions file that Fast DDS would not accept (see its "
                       "log above)");
    }
    check_created(core_->participant, "create_participant(domain " + std::to_string(domain_id_) + ")");
    core_->publisher =
        check_created(core_->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT), "create_publisher");
    core_->subscriber =
        check_created(core_->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT), "create_subscriber");
}

Participant::~Participant() = default;

fdds::DataWriterQos Participant::resolve_writer_qos(const QosProfile& profile, const EndpointTweaks& tweaks) const {
    fdds::DataWriterQos qos;
    if (core_->publisher->get_datawriter_qos_from_profile(std::string(profile.name), qos) == ReturnCode_t::RETCODE_OK) {
        spdlog::debug("DDS: writer QoS for {} from XML profile", profile.name);
    } else {
        qos = writer_qos(profile);
    }
    apply(tweaks, qos);
    return qos;
}

fdds::DataReaderQos Participant::resolve_reader_qos(const QosProfile& profile, const EndpointTweaks& tweaks) const {
    fdds::DataReaderQos qos;
    if (core_->subscriber->get_datareader_qos_from_profile(std::string(profile.name), qos) ==
        ReturnCode_t::RETCODE_OK) {
        spdlog::debug("DDS: reader QoS for {} from XML profile", profile.name);
    } else {
        qos = reader_qos(profile);
    }
    apply(tweaks, qos);
    return qos;
}

}  // namespace navint::dds
