// What readers notice about their writers (participant.hpp's ReaderWatch): a writer that stops
// misses its deadline once per silence and its return ends the silence; a writer that leaves is not
// a missed deadline; the QoS every navint participant and endpoint gets (a short lease, deadlines
// on the periodic topics, a short heartbeat). Killed processes and lost datagrams: tests/system/faults.sh.

#include "dds_test.hpp"
#include "navint/dds/participant.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

using namespace std::chrono_literals;

namespace navint {
namespace {

msg::WorldState frame(std::uint64_t n) {
    msg::WorldState s;
    s.frame(n);
    s.sim_time_s(static_cast<double>(n) / 30.0);
    return s;
}

TEST(Watchdog, AStoppedWriterMissesItsDeadlineOnceAndItsReturnEndsTheSilence) {
    dds::Participant out(test::participant_options("writer"));
    dds::Participant in(test::participant_options("reader"));
    const dds::EndpointTweaks fast{.depth = std::nullopt, .deadline_ms = 200};
    auto writer = out.writer(dds::topics::world_state, fast);
    std::atomic<int> received{0};
    auto reader = in.reader(
        dds::topics::world_state, [&](const msg::WorldState&) { ++received; }, fast);
    ASSERT_TRUE(writer.wait_for_matched(1, 10s));
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));

    std::uint64_t n = 0;
    for (int i = 0; i < 10; ++i, std::this_thread::sleep_for(20ms)) writer.write(frame(n++));
    ASSERT_TRUE(test::eventually([&] { return received.load() == 10; }, 5s));
    EXPECT_FALSE(reader.health().silent);
    EXPECT_EQ(reader.health().deadlines_missed, 0U) << "samples every 20 ms never miss a 200 ms deadline";

    // Silent for three deadlines: one silence, counted once.
    ASSERT_TRUE(test::eventually([&] { return reader.health().silent; }, 2s));
    std::this_thread::sleep_for(600ms);
    EXPECT_EQ(reader.health().deadlines_missed, 1U);

    writer.write(frame(n++));
    ASSERT_TRUE(test::eventually([&] { return !reader.health().silent; }, 2s));
    EXPECT_EQ(reader.health().deadlines_missed, 1U);
    EXPECT_EQ(reader.health().writers, 1U);
    EXPECT_EQ(reader.health().writers_lost, 0U);
}

TEST(Watchdog, APolledReaderNoticesTheSilenceToo) {
    dds::Participant out(test::participant_options("writer"));
    dds::Participant in(test::participant_options("reader"));
    const dds::EndpointTweaks fast{.depth = std::nullopt, .deadline_ms = 200};
    auto writer = out.writer(dds::topics::visibility_views, fast);
    auto reader = in.reader(dds::topics::visibility_views, {}, fast);
    ASSERT_TRUE(writer.wait_for_matched(1, 10s));
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    msg::Views views;
    writer.write(views);
    ASSERT_TRUE(test::eventually([&] { return reader.health().silent; }, 2s));
    // Arrival ends the silence, before anyone takes the sample.
    writer.write(views);
    ASSERT_TRUE(test::eventually([&] { return !reader.health().silent; }, 2s));
    EXPECT_EQ(reader.take_all([](const msg::Views&) {}), 1U) << "KEEP_LAST 1: the newest sample waits";
}

TEST(Watchdog, AWriterThatLeavesIsNotAMissedDeadline) {
    dds::Participant out(test::participant_options("writer"));
    dds::Participant in(test::participant_options("reader"));
    const dds::EndpointTweaks fast{.depth = std::nullopt, .deadline_ms = 100};
    auto reader = in.reader(
        dds::topics::world_state, [](const msg::WorldState&) {}, fast);
    {
        auto writer = out.writer(dds::topics::world_state, fast);
        ASSERT_TRUE(reader.wait_for_matched(1, 10s));
        writer.write(frame(0));
    }
    ASSERT_TRUE(test::eventually([&] { return reader.health().writers_lost == 1; }, 5s));
    std::this_thread::sleep_for(400ms);
    EXPECT_EQ(reader.health().writers, 0U);
    EXPECT_FALSE(reader.health().silent);
    EXPECT_LE(reader.health().deadlines_missed, 1U) << "at most the one before the writer's leaving was known";
    EXPECT_EQ(reader.health().writers_joined, 1U);
}

TEST(Watchdog, EveryParticipantAndEndpointGetsTheShortLeaseDeadlinesAndHeartbeat) {
    const auto qos = dds::participant_qos(test::participant_options("p"), test::private_domain());
    const auto& discovery = qos.wire_protocol().builtin.discovery_config;
    EXPECT_DOUBLE_EQ(static_cast<double>(discovery.leaseDuration.to_ns()) * 1e-9, dds::participant_lease_s);
    EXPECT_LE(dds::participant_lease_s, 2.0) << "a dead service must be noticed within 2 s (issue 10)";
    EXPECT_LT(static_cast<double>(discovery.leaseDuration_announcementperiod.to_ns()),
              static_cast<double>(discovery.leaseDuration.to_ns()) / 3.0)
        << "several announcements per lease, so one lost datagram does not drop a live participant";

    for (const auto& profile : dds::all_profiles()) {
        const auto w = dds::writer_qos(profile);
        const auto r = dds::reader_qos(profile);
        EXPECT_EQ(w.deadline().period, r.deadline().period) << profile.name << ": offered == requested";
        if (profile.deadline_ms > 0) {
            EXPECT_EQ(r.deadline().period.to_ns(), std::int64_t{profile.deadline_ms} * 1'000'000) << profile.name;
        } else {
            EXPECT_EQ(r.deadline().period, eprosima::fastrtps::c_TimeInfinite) << profile.name;
        }
        if (profile.reliable) {
            EXPECT_DOUBLE_EQ(static_cast<double>(w.reliable_writer_qos().times.heartbeatPeriod.to_ns()) * 1e-9,
                             dds::heartbeat_period_s)
                << profile.name;
        }
    }
    // The frame topics, at 30 Hz, warn after a second of silence.
    EXPECT_EQ(dds::profiles::world_state.deadline_ms, 1000);
    EXPECT_EQ(dds::profiles::visibility_views.deadline_ms, 1000);
}

}  // namespace
}  // namespace navint
