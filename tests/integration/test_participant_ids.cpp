// Participant ids and the shared-memory ports a killed process leaves (detail::ParticipantIdClaim):
// a new participant keeps off a dead one's port that live peers still hold, reuses one that no one
// holds, still meets its peers, and two participants of one process never share an id.
#include "dds_test.hpp"
#include "navint/dds/participant.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

extern char** environ;

namespace navint {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

/// Fast DDS's shared-memory port file of a participant id's unicast port on `domain` (RTPS 9.6.1.1,
/// Fast DDS's default port parameters): `offset` 10 (d1) for metatraffic, 11 (d3) for user traffic.
fs::path unicast_port_file(int domain, std::int32_t id, int offset) {
    const int port = 7400 + 250 * domain + offset + 2 * id;
    return fs::path("/dev/shm") / ("fastrtps_port" + std::to_string(port));
}
fs::path metatraffic_port_file(int domain, std::int32_t id) { return unicast_port_file(domain, id, 10); }
fs::path user_port_file(int domain, std::int32_t id) { return unicast_port_file(domain, id, 11); }

/// The lowest id with no port file on `domain`: the one Fast DDS would give a new process's participant.
std::int32_t lowest_free_id(int domain) {
    std::int32_t id = 0;
    while (fs::exists(metatraffic_port_file(domain, id))) ++id;
    return id;
}

/// A port file with `header` as its first bytes, `size` long (0: header only), removed at the end.
class PortFile {
public:
    PortFile(fs::path path, const std::string& header, std::size_t size = 0) : path_(std::move(path)) {
        std::string bytes = header;
        if (bytes.size() < size) bytes.resize(size, '\0');
        std::ofstream(path_, std::ios::binary) << bytes;
    }
    PortFile(const PortFile&) = delete;
    PortFile& operator=(const PortFile&) = delete;
    ~PortFile() {
        std::error_code error;
        if (dds::detail::shared_memory_port_half_made(path_)) fs::remove(path_, error);
    }
    const fs::path& path() const { return path_; }

private:
    fs::path path_;
};

// boost::interprocess's state word at the head of a managed segment: made, being initialised, ready.
const std::string made("\0\0\0\0", 4), initialising("\1\0\0\0", 4), ready("\2\0\0\0", 4);

/// What a process killed with SIGKILL leaves behind, in a form Fast DDS cannot read (were it opened,
/// Fast DDS would replace it with a port of its own); `held`: mapped by this process, as a live peer
/// of the dead one holds the port it kept writing into.
class LeftOverPort {
public:
    LeftOverPort(fs::path path, bool held) : path_(std::move(path)) {
        std::ofstream(path_) << "left by a killed process";
        if (!held) return;
        const int fd = ::open(path_.c_str(), O_RDWR);
        map_ = ::mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
        ::close(fd);
    }
    ~LeftOverPort() {
        if (map_ != nullptr && map_ != MAP_FAILED) ::munmap(map_, 4096);
        std::error_code error;
        fs::remove(path_, error);
    }
    bool held() const { return map_ != nullptr && map_ != MAP_FAILED; }
    std::uintmax_t size() const { return fs::file_size(path_); }

private:
    fs::path path_;
    void* map_ = nullptr;
};

/// A's alerts reach b: the two discover each other, match, and a sample flows.
void expect_to_meet(dds::Participant& a, dds::Participant& b, const std::string& who) {
    auto reader = b.reader(dds::topics::alerts);
    auto writer = a.writer(dds::topics::alerts);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s)) << who << ": discover each other and match";
    msg::Alert alert;
    alert.sequence_number(7);
    writer.write(alert);
    msg::Alert got;
    ASSERT_TRUE(test::eventually([&] { return reader.take_latest(got); }, 10s)) << who << ": samples flow";
    EXPECT_EQ(got.sequence_number(), 7U);
}

TEST(ParticipantIds, ANewParticipantKeepsOffADeadOnesPortThatPeersStillHoldAndStillMeetsItsPeers) {
    if (!fs::is_directory("/dev/shm")) GTEST_SKIP() << "no /dev/shm: Fast DDS's shared memory lives elsewhere";
    const int domain = test::private_domain();
    const std::int32_t free_id = lowest_free_id(domain);
    const LeftOverPort dead(metatraffic_port_file(domain, free_id), /*held=*/true);
    ASSERT_TRUE(dead.held());
    const auto left_size = dead.size();

    dds::Participant a(test::participant_options("a"));
    EXPECT_GT(a.participant_id(), free_id) << "the dead participant's ports, still held by a peer, are not reused";
    EXPECT_TRUE(fs::exists(metatraffic_port_file(domain, a.participant_id())))
        << "the participant listens on its own id's ports";
    EXPECT_EQ(dead.size(), left_size) << "the dead participant's port was not opened (Fast DDS would have reset it)";

    dds::Participant b(test::participant_options("b"));
    EXPECT_NE(b.participant_id(), a.participant_id()) << "two participants of one process, two ids";
    EXPECT_GT(b.participant_id(), free_id);

    expect_to_meet(a, b, "participants past the dead one's id");
}

// Loopback participants find each other through the well-known ports of every id of the domain: two
// pushed past the first sixteen by dead participants' ports that peers still hold (a long run of
// crashes and restarts) still discover each other.
TEST(ParticipantIds, TwoParticipantsPastTheFirstSixteenIdsStillMeet) {
    if (!fs::is_directory("/dev/shm")) GTEST_SKIP() << "no /dev/shm";
    const int domain = test::private_domain();
    std::vector<std::unique_ptr<LeftOverPort>> dead;
    for (std::int32_t id = 0; id < 17; ++id) {
        if (!fs::exists(metatraffic_port_file(domain, id)))
            dead.push_back(std::make_unique<LeftOverPort>(metatraffic_port_file(domain, id), /*held=*/true));
    }
    dds::Participant a(test::participant_options("a"));
    dds::Participant b(test::participant_options("b"));
    ASSERT_GE(a.participant_id(), 17);
    ASSERT_GE(b.participant_id(), 17);
    expect_to_meet(a, b, "ids " + std::to_string(a.participant_id()) + " and " + std::to_string(b.participant_id()));
}

TEST(ParticipantIds, TheIdOfAKilledProcessIsReusedOnceNoOneHoldsItsPorts) {
    if (!fs::is_directory("/dev/shm")) GTEST_SKIP() << "no /dev/shm";
    const int domain = test::private_domain();
    const std::int32_t free_id = lowest_free_id(domain);
    const fs::path port = metatraffic_port_file(domain, free_id);
    // A service of its own process takes the id, and is killed with it.
    std::vector<std::string> env_strings{"NAVINT_DOMAIN=" + std::to_string(domain)};
    for (char** e = environ; *e != nullptr; ++e) {
        if (std::string_view(*e).rfind("NAVINT_DOMAIN=", 0) != 0) env_strings.emplace_back(*e);
    }
    std::vector<char*> env;
    for (auto& e : env_strings) env.push_back(e.data());
    env.push_back(nullptr);
    std::string program = NAVINT_PLANNER_BIN;
    char* argv[] = {program.data(), nullptr};
    posix_spawn_file_actions_t quiet;
    posix_spawn_file_actions_init(&quiet);
    posix_spawn_file_actions_addopen(&quiet, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&quiet, 1, 2);
    pid_t service = 0;
    ASSERT_EQ(posix_spawn(&service, program.c_str(), &quiet, nullptr, argv, env.data()), 0) << program;
    posix_spawn_file_actions_destroy(&quiet);
    // Killed as soon as its port's file exists: often before boost has made the port whole, which
    // the new participant below must then make anew (it waited for ever on it, ~1 run in 30, before).
    const bool listening = test::eventually([&] { return fs::exists(port); }, 20s);
    struct stat before {};
    ::stat(port.c_str(), &before);
    ::kill(service, SIGKILL);
    ::waitpid(service, nullptr, 0);
    ASSERT_TRUE(listening) << "the service never opened " << port;
    ASSERT_TRUE(fs::exists(port)) << "a killed process leaves its port behind";

    dds::Participant a(test::participant_options("a"));
    EXPECT_EQ(a.participant_id(), free_id) << "no live process holds the dead one's ports: ids do not creep up";
    struct stat after {};
    ASSERT_EQ(::stat(port.c_str(), &after), 0);
    EXPECT_NE(after.st_ino, before.st_ino) << "Fast DDS replaced the dead one's port with a new one";
}

TEST(ParticipantIds, APortAProcessDiedMakingIsToldFromAWholeOrACorruptOne) {
    const fs::path dir = fs::temp_directory_path() / fmt::format("navint_ports_{}", ::getpid());
    fs::create_directories(dir);
    const auto half_made = [&](const std::string& header, std::size_t size = 0) {
        const PortFile file(dir / "fastrtps_port1", header, size);
        return dds::detail::shared_memory_port_half_made(file.path());
    };
    EXPECT_TRUE(half_made("")) << "empty: killed between shm_open and ftruncate; boost waits for it to grow";
    EXPECT_TRUE(half_made(made, 52416)) << "sized, never initialised";
    EXPECT_TRUE(half_made(initialising, 52416)) << "killed while initialising";
    EXPECT_TRUE(half_made(std::string("\1", 1) + std::string(2, '\0'))) << "bytes past the end read as 0";
    EXPECT_FALSE(half_made(ready, 52416)) << "a whole port";
    EXPECT_FALSE(half_made("x")) << "one byte: boost calls it corrupt, and Fast DDS replaces it";
    EXPECT_FALSE(half_made("left by a killed process")) << "a corrupt header: Fast DDS replaces it";
    EXPECT_FALSE(dds::detail::shared_memory_port_half_made(dir / "no such port"));
    fs::remove_all(dir);
}

TEST(ParticipantIds, SharedMemoryIsUsedOnlyWhereItsSegmentAndPortsFit) {
    const std::uint64_t needed = dds::detail::shared_memory_bytes_needed();
    EXPECT_GT(needed, std::uint64_t{16} << 20U) << "the 16 MB segment and two ports' files";
    EXPECT_TRUE(dds::detail::shared_memory_fits(needed));
    EXPECT_TRUE(dds::detail::shared_memory_fits(std::uint64_t{64} << 20U));
    EXPECT_FALSE(dds::detail::shared_memory_fits(needed - 1));
    EXPECT_FALSE(dds::detail::shared_memory_fits(std::uint64_t{16} << 20U))
        << "the segment alone leaves no room for ports";
    EXPECT_FALSE(dds::detail::shared_memory_fits(0));
}

TEST(ParticipantIds, PortsAProcessDiedMakingAreRemovedAndTheirIdServesANewParticipant) {
    if (!fs::is_directory("/dev/shm")) GTEST_SKIP() << "no /dev/shm";
    const int domain = test::private_domain();
    const std::int32_t free_id = lowest_free_id(domain);
    const PortFile metatraffic(metatraffic_port_file(domain, free_id), "");
    const PortFile user(user_port_file(domain, free_id), initialising, 52416);

    // Before the fix, Fast DDS's open of either file waited inside boost for ever (ctest's timeout).
    dds::Participant a(test::participant_options("a"));
    EXPECT_EQ(a.participant_id(), free_id) << "no one holds the half-made ports: the id is free";
    EXPECT_FALSE(dds::detail::shared_memory_port_half_made(metatraffic.path())) << "Fast DDS made it anew";
    EXPECT_FALSE(dds::detail::shared_memory_port_half_made(user.path())) << "Fast DDS made it anew";
}

TEST(ParticipantIds, APortItsMakerIsStillMakingIsLeftAloneAndItsIdKeptOff) {
    if (!fs::is_directory("/dev/shm")) GTEST_SKIP() << "no /dev/shm";
    const int domain = test::private_domain();
    const std::int32_t free_id = lowest_free_id(domain);
    const PortFile metatraffic(metatraffic_port_file(domain, free_id), "");
    // A maker holds its port's file open from shm_open until it has mapped it.
    const int fd = ::open(metatraffic.path().c_str(), O_RDONLY | O_CLOEXEC);
    ASSERT_GE(fd, 0);
    const std::uint32_t base = 7400 + 250 * static_cast<std::uint32_t>(domain);
    dds::detail::remove_half_made_shared_memory_ports(base, base + 250);
    EXPECT_TRUE(fs::exists(metatraffic.path())) << "its maker is at work";
    {
        dds::Participant a(test::participant_options("a"));
        EXPECT_GT(a.participant_id(), free_id) << "the id whose port is being made is someone else's";
    }
    ::close(fd);
}

/// A data segment and its lock file as Fast DDS names them, `age` old; `locked`: its owner alive.
class Segment {
public:
    Segment(const std::string& hex, std::chrono::seconds age, bool locked)
        : data_(fs::path("/dev/shm") / ("fastrtps_" + hex)), lock_(data_.string() + "_el") {
        std::ofstream(data_) << "samples";
        std::ofstream(lock_).flush();
        fs::last_write_time(lock_, fs::file_time_type::clock::now() - age);
        if (locked) {
            fd_ = ::open(lock_.c_str(), O_RDONLY);
            ::flock(fd_, LOCK_EX);
        }
    }
    ~Segment() {
        if (fd_ >= 0) ::close(fd_);
        std::error_code error;
        fs::remove(data_, error);
        fs::remove(lock_, error);
    }
    bool exists() const { return fs::exists(data_) && fs::exists(lock_); }
    bool gone() const { return !fs::exists(data_) && !fs::exists(lock_); }

private:
    fs::path data_, lock_;
    int fd_ = -1;
};

TEST(ParticipantIds, SegmentsOfProcessesThatDiedAreRemovedAndNoOthers) {
    if (!fs::is_directory("/dev/shm")) GTEST_SKIP() << "no /dev/shm";
    const std::string tag = fmt::format("{:08x}", static_cast<unsigned>(::getpid()));
    const Segment dead("dead" + tag + "0000", std::chrono::minutes(1), /*locked=*/false);
    const Segment alive("a1ce" + tag + "0000", std::chrono::minutes(1), /*locked=*/true);
    const Segment fresh("f2e5" + tag + "0000", std::chrono::seconds(0), /*locked=*/false);
    EXPECT_GE(dds::detail::remove_dead_shared_memory_segments(), 1U);
    EXPECT_TRUE(dead.gone()) << "no process holds its lock: its owner died";
    EXPECT_TRUE(alive.exists()) << "its owner holds the lock";
    EXPECT_TRUE(fresh.exists()) << "made a moment ago: its owner may not have locked it yet";
}

TEST(ParticipantIds, AnIdIsGivenBackWithItsParticipant) {
    if (!fs::is_directory("/dev/shm")) GTEST_SKIP() << "no /dev/shm";
    std::int32_t first = -1;
    {
        dds::Participant a(test::participant_options("a"));
        first = a.participant_id();
        ASSERT_GE(first, 0);
    }
    dds::Participant again(test::participant_options("again"));
    EXPECT_EQ(again.participant_id(), first) << "a participant deleted cleanly leaves its id free";
}

}  // namespace
}  // namespace navint
