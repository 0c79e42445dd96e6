// The per-role Fast DDS profiles of deploy/profiles/roles/: each loads, says what its comment
// says (shared memory and UDP with the role's socket buffers, the 2 s lease), is what a participant
// given it gets, and participants made from two of them (the simulator's and a recognizer's host)
// talk to each other.

#include "dds_test.hpp"
#include "navint/dds/participant.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <unistd.h>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>

using namespace std::chrono_literals;

namespace navint {
namespace {

namespace fdds = eprosima::fastdds::dds;

std::filesystem::path role_file(const std::string& role) {
    return std::filesystem::path(NAVINT_DEPLOY_DIR) / "profiles" / "roles" / (role + ".xml");
}

TEST(RoleProfiles, EachLoadsWithTheRolesTransportsAndTheLease) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    for (const std::string role : {"simulator", "controller", "visibility", "recognizer", "planner", "viewer"}) {
        SCOPED_TRACE(role);
        ASSERT_EQ(factory->load_XML_profiles_file(role_file(role).string()),
                  eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
        fdds::DomainParticipantQos qos;
        ASSERT_EQ(factory->get_participant_qos_from_profile("navint_" + role, qos),
                  eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
        EXPECT_FALSE(qos.transport().use_builtin_transports);
        ASSERT_EQ(qos.transport().user_transports.size(), 2U);
        const auto* shm = dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(
            qos.transport().user_transports[0].get());
        const auto* udp = dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(
            qos.transport().user_transports[1].get());
        ASSERT_NE(shm, nullptr);
        ASSERT_NE(udp, nullptr);
        EXPECT_EQ(shm->segment_size(), 16U << 20U) << "a frame's views fit (512 kB did not)";
        EXPECT_EQ(udp->sendBufferSize, qos.transport().send_socket_buffer_size);
        EXPECT_EQ(udp->receiveBufferSize, qos.transport().listen_socket_buffer_size);
        EXPECT_GE(udp->sendBufferSize, 1U << 20U);
        EXPECT_GE(udp->receiveBufferSize, 2U << 20U);
        const auto& discovery = qos.wire_protocol().builtin.discovery_config;
        EXPECT_EQ(discovery.leaseDuration, eprosima::fastrtps::Duration_t(2, 0));
        EXPECT_EQ(discovery.leaseDuration_announcementperiod, eprosima::fastrtps::Duration_t(0, 500000000));
    }
}

// Fast DDS 2.9 does not make a loaded file's default participant profile the default QoS (nor the
// FASTRTPS_DEFAULT_PROFILES_FILE's before its first participant): navint asks for it by name.
TEST(RoleProfiles, AParticipantGetsItsProfilesFilesDefaultParticipantProfile) {
    for (const std::string role : {"simulator", "controller", "visibility", "recognizer", "planner", "viewer"}) {
        SCOPED_TRACE(role);
        EXPECT_EQ(dds::default_participant_profile(role_file(role).string()), "navint_" + role);
        dds::ParticipantOptions o;
        o.profiles_file = role_file(role).string();
        const auto qos = dds::participant_qos(o, test::private_domain());
        EXPECT_FALSE(qos.transport().use_builtin_transports) << "the role's shared memory and UDP, not the builtins";
        EXPECT_EQ(qos.transport().user_transports.size(), 2U);
        EXPECT_GE(qos.transport().listen_socket_buffer_size, 2U << 20U);
        EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.leaseDuration, eprosima::fastrtps::Duration_t(2, 0));
    }
    // A file of <profiles> alone, choosing a lease of its own: kept, not navint's 2 s.
    const auto file = std::filesystem::temp_directory_path() / ("navint_lease_" + std::to_string(::getpid()) + ".xml");
    std::ofstream(file) << R"(<?xml version="1.0" encoding="UTF-8"?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="long_lease" is_default_profile="true">
    <rtps><builtin><discovery_config><leaseDuration><sec>10</sec></leaseDuration></discovery_config></builtin></rtps>
  </participant>
</profiles>
)";
    EXPECT_EQ(dds::default_participant_profile(file.string()), "long_lease");
    dds::ParticipantOptions o;
    o.profiles_file = file.string();
    EXPECT_EQ(dds::participant_qos(o, test::private_domain()).wire_protocol().builtin.discovery_config.leaseDuration,
              eprosima::fastrtps::Duration_t(10, 0));
    std::filesystem::remove(file);
    // Topic profiles only: the participant navint makes without a file (its transports, the 2 s lease).
    const auto overrides = std::filesystem::path(NAVINT_DEPLOY_DIR) / "profiles" / "qos_overrides.xml";
    EXPECT_EQ(dds::default_participant_profile(overrides.string()), std::nullopt);
    o.profiles_file = overrides.string();
    const auto plain = dds::participant_qos(o, test::private_domain());
    const auto without = dds::participant_qos(dds::ParticipantOptions{}, test::private_domain());
    EXPECT_EQ(plain.transport().use_builtin_transports, without.transport().use_builtin_transports);
    EXPECT_EQ(plain.transport().user_transports.size(), without.transport().user_transports.size());
    EXPECT_EQ(plain.wire_protocol().builtin.discovery_config.leaseDuration, eprosima::fastrtps::Duration_t(2, 0));
    EXPECT_EQ(dds::default_participant_profile("/nonexistent.xml"), std::nullopt);
}

TEST(RoleProfiles, TheSimulatorsHostTalksToARecognizersHost) {
    dds::ParticipantOptions o;
    o.domain_id = test::private_domain();
    o.topic_prefix =
        std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "/";
    o.name = "simulator host";
    o.profiles_file = role_file("simulator").string();
    dds::Participant simulator(o);  // made with the default profile of the file last loaded
    o.name = "recognizer host";
    o.profiles_file = role_file("recognizer").string();
    dds::Participant recognizer(o);
    auto writer = simulator.writer(dds::topics::world_state);
    std::atomic<int> frames{0};
    auto reader = recognizer.reader(dds::topics::world_state, [&](const msg::WorldState&) { ++frames; });
    ASSERT_TRUE(writer.wait_for_matched(1, 20s));
    ASSERT_TRUE(reader.wait_for_matched(1, 20s));
    msg::WorldState s;
    s.sim_time_s(0.0);
    std::uint64_t f = 0;
    // Frames until one arrives (the reader's side may match a moment after the writer's).
    EXPECT_TRUE(test::eventually(
        [&] {
            s.frame(f++);
            writer.write(s);
            return frames.load() > 0;
        },
        10s));
}

}  // namespace
}  // namespace navint
