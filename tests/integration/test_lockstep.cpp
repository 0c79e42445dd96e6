// The lock-step barrier (navint/dds/lockstep.hpp) over a private DDS domain: it waits for every
// service that announced itself, for the planner to follow the recognizers' newest intentions and
// for a controller's commands; a service that stops acknowledging is left out after the timeout and
// takes part again when it acknowledges. Whole runs across processes: tests/system/lockstep.sh.

#include "dds_test.hpp"
#include "navint/dds/lockstep.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <string>
#include <thread>

using namespace std::chrono_literals;

namespace navint {
namespace {

dds::BarrierOptions barrier_options(std::size_t services, double timeout_s) {
    dds::BarrierOptions b;
    b.services = services;
    b.join_timeout_s = 20.0;
    b.timeout_s = timeout_s;
    return b;
}

/// Waits until the barrier has heard `frame` from `service`.
bool heard(const dds::FrameBarrier& barrier, const std::string& service, std::int64_t frame) {
    return test::eventually([&] {
        for (const auto& s : barrier.services()) {
            if (s.name == service && s.frame == frame && s.live) return true;
        }
        return false;
    });
}

TEST(Lockstep, EveryAnnouncedServiceFinishesAFrameBeforeTheNext) {
    dds::Participant sim(test::participant_options("simulator"));
    dds::Participant services(test::participant_options("services"));
    dds::FrameBarrier barrier(sim, barrier_options(2, 0.5), [](const std::string&, std::uint64_t) { return true; });
    dds::FrameAcker a(services, "a");
    dds::FrameAcker b(services, "b");
    a.announce();
    b.announce();
    ASSERT_TRUE(barrier.wait_for_services());
    ASSERT_EQ(barrier.services().size(), 2U);

    // Frame 0 with one of the two: the other is waited for, then left out.
    a.done(0);
    ASSERT_TRUE(heard(barrier, "a", 0));
    barrier.wait(0);
    EXPECT_EQ(barrier.releases(), 1U) << "'b' announced itself before frame 0: frame 0 waits for it";
    EXPECT_EQ(barrier.services()[1], (dds::FrameBarrier::Service{"b", -1, false}));
    // Left out, 'b' is not waited for...
    a.done(1);
    ASSERT_TRUE(heard(barrier, "a", 1));
    barrier.wait(1);
    EXPECT_EQ(barrier.releases(), 1U);
    // ...until it acknowledges again; then every frame waits for it.
    b.done(1);
    ASSERT_TRUE(heard(barrier, "b", 1));
    a.done(2);
    ASSERT_TRUE(heard(barrier, "a", 2));
    barrier.wait(2);
    EXPECT_EQ(barrier.releases(), 2U) << "'b' takes part again and has not finished frame 2";
    b.done(3);
    a.done(3);
    ASSERT_TRUE(heard(barrier, "b", 3));
    ASSERT_TRUE(heard(barrier, "a", 3));
    barrier.wait(3);
    EXPECT_EQ(barrier.releases(), 2U) << "both finished frame 3: no timeout";
}

TEST(Lockstep, ThePlannerFollowsTheRecognizersNewestIntentions) {
    dds::Participant sim(test::participant_options("simulator"));
    dds::Participant services(test::participant_options("services"));
    dds::FrameBarrier barrier(sim, barrier_options(2, 0.5), [](const std::string&, std::uint64_t) { return true; });
    dds::FrameAcker recognizer(services, "recognizer");
    dds::FrameAcker planner(services, "planner", true);
    recognizer.announce();
    planner.announce();
    ASSERT_TRUE(barrier.wait_for_services());

    // Frames without intentions do not wait for the planner.
    recognizer.done(0);
    ASSERT_TRUE(heard(barrier, "recognizer", 0));
    barrier.wait(0);
    EXPECT_EQ(barrier.releases(), 0U);
    // Intentions of frame 1: frame 1 is done once the planner has handled them.
    recognizer.done(1, 1);
    ASSERT_TRUE(heard(barrier, "recognizer", 1));
    barrier.wait(1);
    EXPECT_EQ(barrier.releases(), 1U) << "the planner never handled frame 1's intentions: released";
    planner.done(1);  // takes part again
    recognizer.done(2, 2);
    planner.done(2);
    ASSERT_TRUE(heard(barrier, "recognizer", 2));
    ASSERT_TRUE(heard(barrier, "planner", 2));
    barrier.wait(2);
    EXPECT_EQ(barrier.releases(), 1U);
}

TEST(Lockstep, AControllersFrameIsDoneWhenItsCommandsHaveArrived) {
    dds::Participant sim(test::participant_options("simulator"));
    dds::Participant services(test::participant_options("services"));
    std::atomic<std::uint64_t> arrived{0};
    dds::FrameBarrier barrier(sim, barrier_options(1, 10.0), [&](const std::string& source, std::uint64_t sequence) {
        return source == "controller" && arrived.load() >= sequence;
    });
    dds::FrameAcker controller(services, "controller");
    controller.announce();
    ASSERT_TRUE(barrier.wait_for_services());
    controller.done(0, std::nullopt, 7);
    ASSERT_TRUE(heard(barrier, "controller", 0));
    auto waiting = std::async(std::launch::async, [&] { barrier.wait(0); });
    arrived = 6;
    barrier.notify();
    EXPECT_EQ(waiting.wait_for(300ms), std::future_status::timeout) << "command 7 has not arrived";
    arrived = 7;
    barrier.notify();
    ASSERT_EQ(waiting.wait_for(5s), std::future_status::ready);
    EXPECT_EQ(barrier.releases(), 0U);
}

TEST(Lockstep, AServiceRestartedDuringTheRunTakesPartFromTheFirstFrameItFinishes) {
    dds::Participant sim(test::participant_options("simulator"));
    dds::Participant services(test::participant_options("services"));
    dds::FrameBarrier barrier(sim, barrier_options(1, 0.5), [](const std::string&, std::uint64_t) { return true; });
    dds::FrameAcker a(services, "a");
    a.announce();
    ASSERT_TRUE(barrier.wait_for_services());
    a.done(0);
    barrier.wait(0);
    EXPECT_EQ(barrier.releases(), 0U);
    {
        dds::Participant later(test::participant_options("late"));
        dds::FrameAcker b(later, "b");
        b.announce();
        ASSERT_TRUE(heard(barrier, "b", -1));
        // 'b' missed the frame the barrier is on: it is not waited for until it finishes one.
        a.done(1);
        ASSERT_TRUE(heard(barrier, "a", 1));
        barrier.wait(1);
        EXPECT_EQ(barrier.releases(), 0U);
    }
}

TEST(Lockstep, AnAnnouncementIsWrittenAgainUntilTheFirstFrameAndChangesNothing) {
    dds::Participant sim(test::participant_options("simulator"));
    dds::Participant services(test::participant_options("services"));
    dds::FrameBarrier barrier(sim, barrier_options(1, 10.0), [](const std::string&, std::uint64_t) { return true; });
    dds::FrameAcker a(services, "a", false, 50ms);
    a.announce();
    ASSERT_TRUE(barrier.wait_for_services());
    ASSERT_TRUE(test::eventually([&] { return a.announcements() >= 3; })) << "the announcement is written again";
    // Frame 0 waits for 'a', announced before it, however often its announcement comes again.
    std::atomic<bool> finished{false};
    auto waiting = std::async(std::launch::async, [&] { barrier.wait(0); });
    EXPECT_EQ(waiting.wait_for(500ms), std::future_status::timeout)
        << "frame 0 did not wait for 'a': an announcement written again took it out of frame 0";
    finished = true;
    a.done(0);
    ASSERT_EQ(waiting.wait_for(5s), std::future_status::ready);
    EXPECT_TRUE(finished.load());
    EXPECT_EQ(barrier.releases(), 0U);
    // Once it has finished a frame, the announcement is not written again.
    const std::uint64_t written = a.announcements();
    std::this_thread::sleep_for(300ms);
    EXPECT_EQ(a.announcements(), written);
    ASSERT_TRUE(heard(barrier, "a", 0));
}

}  // namespace
}  // namespace navint
