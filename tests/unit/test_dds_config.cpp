#include "navint/common/error.hpp"
#include "navint/dds/frame_worker.hpp"
#include "navint/dds/participant.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <thread>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <utility>
#include <vector>

namespace {

class DomainEnv : public ::testing::Test {
protected:
    void TearDown() override { unsetenv("NAVINT_DOMAIN"); }
};

}  // namespace

TEST_F(DomainEnv, DefaultsToZero) {
    unsetenv("NAVINT_DOMAIN");
    EXPECT_EQ(navint::dds::domain_from_env(), 0);
}

TEST_F(DomainEnv, ReadsTheVariable) {
    setenv("NAVINT_DOMAIN", "42", 1);
    EXPECT_EQ(navint::dds::domain_from_env(), 42);
}

TEST_F(DomainEnv, RefusesBadValues) {
    for (const char* bad : {"abc", "-1", "233", "4x", " 7"}) {
        setenv("NAVINT_DOMAIN", bad, 1);
        try {
            navint::dds::domain_from_env();
            ADD_FAILURE() << "accepted NAVINT_DOMAIN=" << bad;
        } catch (const navint::ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find("NAVINT_DOMAIN"), std::string::npos);
        }
    }
}

TEST(QosProfiles, MatchTheTopicTable) {
    using namespace navint::dds;
    EXPECT_TRUE(profiles::world_map.transient_local);
    EXPECT_TRUE(profiles::world_agents.transient_local);
    EXPECT_FALSE(profiles::world_state.transient_local);
    EXPECT_EQ(profiles::world_state.depth, 1);
    for (const QosProfile& p : all_profiles()) {
        const auto w = writer_qos(p);
        const auto r = reader_qos(p);
        EXPECT_EQ(w.history().kind, eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS) << p.name;
        EXPECT_EQ(w.history().depth, p.depth) << p.name;
        EXPECT_EQ(r.resource_limits().max_instances, p.max_instances) << p.name;
    }
    // Keyed topics must hold far more than Fast DDS 2.9's default of 10 instances.
    EXPECT_GE(reader_qos(profiles::lockstep_acks).resource_limits().max_instances, 1000);
    // The commands topic is one stream: deep enough that a command waiting for repair is not replaced.
    EXPECT_GE(writer_qos(profiles::control_commands).history().depth, 1000);
    EXPECT_GE(reader_qos(profiles::intent_low).resource_limits().max_instances, 64);
}

TEST(QosProfiles, AreFoundByTopicNameWithOrWithoutAPrefix) {
    using namespace navint::dds;
    EXPECT_EQ(profile_of_topic("navint/world/state"),
              &*std::find_if(all_profiles().begin(), all_profiles().end(),
                             [](const QosProfile& p) { return p.name == "navint/world/state"; }));
    ASSERT_NE(profile_of_topic("test12_3/navint/intent/low"), nullptr);
    EXPECT_EQ(profile_of_topic("test12_3/navint/intent/low")->deadline_ms, profiles::intent_low.deadline_ms);
    EXPECT_EQ(profile_of_topic("acme/ping"), nullptr);
    EXPECT_EQ(profile_of_topic("xnavint/world/state"), nullptr) << "a prefix ends with '/'";
}

TEST(Faults, ParseLossAndPartition) {
    using navint::dds::parse_faults;
    const auto both = parse_faults("loss=30,partition=/tmp/cut");
    EXPECT_EQ(both.loss_percent, 30);
    EXPECT_EQ(both.partition_file, "/tmp/cut");
    EXPECT_EQ(parse_faults("loss=0").loss_percent, 0);
    EXPECT_EQ(parse_faults("partition=x").loss_percent, 0);
    for (const char* bad : {"loss=101", "loss=-1", "loss=1.5", "loss", "partition=", "jitter=5", "loss=10,"}) {
        try {
            parse_faults(bad);
            ADD_FAILURE() << "accepted NAVINT_FAULTS=" << bad;
        } catch (const navint::ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find("NAVINT_FAULTS"), std::string::npos) << e.what();
        }
    }
}

// The frame worker every world-state consumer shares: non-finite poses and times, and frame numbers
// that do not move forward, are ignored and counted; good frames still come through, newest first.
TEST(FrameWorker, RefusesNonFiniteAndOutOfOrderFramesAndCountsThem) {
    std::mutex mutex;
    std::condition_variable done;
    std::vector<std::uint64_t> processed;
    navint::dds::FrameWorker worker("test", [&](const navint::msg::WorldState& f) {
        std::lock_guard lock(mutex);
        processed.push_back(f.frame());
        done.notify_all();
    });
    worker.start();
    auto frame = [](std::uint64_t n, double x, double t) {
        navint::msg::WorldState s;
        s.frame(n);
        s.sim_time_s(t);
        navint::msg::AgentState a;
        a.id(1);
        a.x_m(x);
        s.agents().push_back(a);
        return s;
    };
    auto offer_and_wait = [&](const navint::msg::WorldState& s, std::size_t expect) {
        worker.offer(s);
        std::unique_lock lock(mutex);
        done.wait_for(lock, std::chrono::seconds(5), [&] { return processed.size() >= expect; });
    };
    offer_and_wait(frame(5, 1.0, 0.5), 1);
    worker.offer(frame(6, std::nan(""), 0.6));                             // NaN pose
    worker.offer(frame(7, 1.0, std::numeric_limits<double>::infinity()));  // infinite time
    worker.offer(frame(8, 1.0, -1.0));                                     // negative time
    worker.offer(frame(5, 1.0, 0.5));                                      // the same again
    worker.offer(frame(3, 1.0, 0.3));                                      // backwards
    offer_and_wait(frame(9, 2.0, 0.9), 2);
    worker.stop();
    EXPECT_EQ(processed, (std::vector<std::uint64_t>{5, 9}));
    const auto counts = worker.counts();
    EXPECT_EQ(counts.received, 7U);
    EXPECT_EQ(counts.bad, 5U);
    EXPECT_EQ(counts.dropped, 3U);  // 6, 7 and 8 never processed
}

// The views the recognizer and the planner take: non-finite numbers anywhere, a negative time, and
// views older than the newest taken are refused and counted; good ones (and the same frame again) pass.
TEST(ViewsFilter, RefusesNonFiniteAndBackwardViewsAndCountsThem) {
    auto views = [](std::uint64_t n, double t) {
        navint::msg::Views v;
        v.frame(n);
        v.sim_time_s(t);
        navint::msg::ObserverView o;
        o.observer(1);
        navint::msg::Contact c;
        c.id(2);
        c.range_m(100.0F);
        c.bearing_rad(1.0F);
        o.visible().push_back(c);
        navint::msg::LostContact l;
        l.id(3);
        o.lost().push_back(l);
        v.views().push_back(o);
        return v;
    };
    navint::dds::ViewsFilter filter("test");
    EXPECT_TRUE(filter.accept(views(10, 1.0)));
    auto nan_range = views(11, 1.1);
    nan_range.views()[0].visible()[0].range_m(std::nanf(""));
    EXPECT_FALSE(filter.accept(nan_range));
    auto infinite_projection = views(12, 1.2);
    infinite_projection.views()[0].lost()[0].projected().x_m(std::numeric_limits<double>::infinity());
    EXPECT_FALSE(filter.accept(infinite_projection));
    auto nan_seen = views(13, 1.3);
    nan_seen.views()[0].lost()[0].last_seen_sim_time_s(std::nan(""));
    EXPECT_FALSE(filter.accept(nan_seen));
    EXPECT_FALSE(filter.accept(views(14, -1.0)));  // negative time
    EXPECT_FALSE(filter.accept(views(9, 0.9)));    // backwards
    EXPECT_EQ(filter.refused(), 5U);
    EXPECT_TRUE(filter.accept(views(10, 1.0))) << "the same frame again (a lock-step wait may see it twice)";
    EXPECT_TRUE(filter.accept(views(15, 1.5)));
    EXPECT_FALSE(filter.accept(views(14, 1.4)));
    EXPECT_EQ(filter.refused(), 6U);
}

// A frame the service cannot process (it throws: a layout too large for the memory, say) is counted
// and the worker goes on with the next.
TEST(FrameWorker, AFrameThatThrowsIsCountedAndTheNextIsProcessed) {
    std::mutex mutex;
    std::condition_variable done;
    std::vector<std::uint64_t> processed;
    navint::dds::FrameWorker worker("test", [&](const navint::msg::WorldState& f) {
        if (f.frame() == 2) throw std::runtime_error("too large");
        std::lock_guard lock(mutex);
        processed.push_back(f.frame());
        done.notify_all();
    });
    worker.start();
    auto offer = [&worker](std::uint64_t n) {
        navint::msg::WorldState s;
        s.frame(n);
        s.sim_time_s(0.1 * static_cast<double>(n));
        worker.offer(s);
    };
    auto wait_processed = [&](std::size_t count) {
        std::unique_lock lock(mutex);
        done.wait_for(lock, std::chrono::seconds(5), [&] { return processed.size() >= count; });
    };
    offer(1);
    wait_processed(1);
    offer(2);
    for (int i = 0; i < 500 && worker.counts().failed == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    offer(3);
    wait_processed(2);
    worker.stop();
    EXPECT_EQ(processed, (std::vector<std::uint64_t>{1, 3}));
    EXPECT_EQ(worker.counts().failed, 1U);
}

TEST(UnlessRepeated, PassesASampleOnlyWhenItDiffersFromTheLastPassed) {
    std::vector<std::uint64_t> passed;
    int repeats = 0;
    auto callback = navint::dds::unless_repeated<navint::msg::WorldState>(
        [&](navint::msg::WorldState& s) { passed.push_back(std::exchange(s, {}).frame()); }, [&] { ++repeats; });
    auto sample = [](std::uint64_t frame) {
        navint::msg::WorldState s;
        s.frame(frame);
        return s;
    };
    for (const std::uint64_t f : {1, 1, 1, 2, 1, 1}) {
        auto s = sample(f);
        callback(s);
    }
    // The first always; a copy of the last passed is not, even when on_new moved from the sample.
    EXPECT_EQ(passed, (std::vector<std::uint64_t>{1, 2, 1}));
    EXPECT_EQ(repeats, 3);
}
