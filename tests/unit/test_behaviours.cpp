// Each behaviour produces its geometry, run in-process through the Runner (World + Director).

#include "navint/behaviours/behaviours.hpp"
#include "navint/simulator/runner.hpp"
#include "test_ships.hpp"

#include <gtest/gtest.h>

#include <algorithm>

using namespace navint;

namespace {

AgentSpec vessel(std::uint32_t id, AgentClass cls, Vec2 at, double heading_deg, double speed_mps,
                 double length_m = 60.0) {
    return test_support::test_ship(id, cls, {length_m, length_m / 6.0, 14.0, 0.3, 4.0}, at, heading_deg, speed_mps);
}

Order behaviour_order(double at_s, BehaviourSpec spec) {
    Order o;
    o.at_s = at_s;
    o.behaviour = std::move(spec);
    return o;
}

/// A target steaming north at 5 m/s from the origin, and an actor with one behaviour order.
Scenario two_ships(Vec2 actor_at, double actor_heading_deg, double actor_speed, BehaviourSpec spec) {
    Scenario s;
    s.name = "two ships";
    s.bounds_min = {-30000, -30000};
    s.bounds_max = {30000, 30000};
    s.agents = {vessel(1, AgentClass::navy, {0, 0}, 0.0, 5.0, 120.0),
                vessel(2, AgentClass::merchant, actor_at, actor_heading_deg, actor_speed)};
    spec.target = 1;
    s.plans.push_back({2, {behaviour_order(0.0, spec)}});
    return s;
}

BehaviourSpec spec_of(Intention kind) {
    BehaviourSpec b;
    b.kind = kind;
    return b;
}

struct Track {
    std::vector<double> range_m;
    std::vector<double> heading_gap_deg;  // |actor heading - target heading|
};

Track run(sim::Runner& runner, double seconds) {
    Track t;
    const auto frames = static_cast<int>(seconds * 30.0);
    for (int i = 0; i < frames; ++i) {
        runner.step();
        const auto s = runner.world().states();
        t.range_m.push_back(distance(s[0].position, s[1].position));
        t.heading_gap_deg.push_back(std::abs(rad_to_deg(wrap_pi(s[1].heading_rad - s[0].heading_rad))));
    }
    return t;
}

}  // namespace

TEST(Behaviours, PassClosesNearTheOffsetOnOppositeCourses) {
    BehaviourSpec b = spec_of(Intention::pass);
    b.offset_m = 250.0;
    b.speed_mps = 7.0;
    sim::Runner runner(two_ships({300, 4000}, 180.0, 7.0, b));
    const Track t = run(runner, 600.0);
    const auto closest = std::min_element(t.range_m.begin(), t.range_m.end());
    EXPECT_NEAR(*closest, 250.0, 60.0);
    EXPECT_GT(t.heading_gap_deg[closest - t.range_m.begin()], 160.0)
        << "not on opposite courses at the closest approach";
    EXPECT_GT(t.range_m.back(), 2000.0) << "did not continue past";
    const auto& labels = runner.director().labels();
    ASSERT_EQ(labels.size(), 1U);
    EXPECT_EQ(labels[0].intention, Intention::pass);
    EXPECT_EQ(labels[0].actor, 2U);
    EXPECT_EQ(labels[0].target, 1U);
    EXPECT_DOUBLE_EQ(labels[0].start_s, 0.0);
    ASSERT_TRUE(labels[0].end_s.has_value()) << "the pass never completed";
    EXPECT_GT(*labels[0].end_s, 200.0);
}

TEST(Behaviours, OvertakeDrawsAheadOnTheSameCourse) {
    BehaviourSpec b = spec_of(Intention::overtake);
    b.offset_m = -200.0;  // on the target's port side
    sim::Runner runner(two_ships({-100, -1500}, 0.0, 6.0, b));
    const Track t = run(runner, 900.0);
    const auto s = runner.world().states();
    const double along = dot(s[1].position - s[0].position, heading_vector(s[0].heading_rad));
    EXPECT_GT(along, 200.0) << "did not draw ahead";
    const auto closest = std::min_element(t.range_m.begin(), t.range_m.end());
    EXPECT_NEAR(*closest, 200.0, 60.0);
    EXPECT_LT(t.heading_gap_deg[closest - t.range_m.begin()], 15.0) << "not on the same course when abeam";
    ASSERT_TRUE(runner.director().labels().at(0).end_s.has_value());
}

TEST(Behaviours, FollowSettlesAtTheSetDistance) {
    BehaviourSpec b = spec_of(Intention::follow);
    b.distance_m = 400.0;
    sim::Runner runner(two_ships({800, -2500}, 30.0, 4.0, b));
    const Track t = run(runner, 900.0);
    EXPECT_NEAR(t.range_m.back(), 400.0, 40.0);
    EXPECT_LT(t.heading_gap_deg.back(), 5.0);
    EXPECT_FALSE(runner.director().labels().at(0).end_s.has_value()) << "follow goes on until replaced";
}

TEST(Behaviours, InterceptBringsTheRangeToContactAgainstAMovingTarget) {
    BehaviourSpec b = spec_of(Intention::intercept);
    sim::Runner runner(two_ships({4000, 3000}, 270.0, 5.0, b));
    const Track t = run(runner, 900.0);
    const double min_range = *std::min_element(t.range_m.begin(), t.range_m.end());
    EXPECT_LE(min_range, (120.0 + 60.0) / 2.0 + 30.0 + 1.0);
    ASSERT_TRUE(runner.director().labels().at(0).end_s.has_value()) << "never reached the target";
    // Constant bearing: the actor heads for where the target will be, not where it is (lead pursuit).
    EXPECT_LT(*runner.director().labels().at(0).end_s, 600.0);
}

TEST(Behaviours, ApproachClosesToItsStopRange) {
    BehaviourSpec b = spec_of(Intention::approach);
    b.distance_m = 200.0;
    sim::Runner runner(two_ships({-3000, 5000}, 90.0, 5.0, b));
    const Track t = run(runner, 900.0);
    int increases = 0;
    for (std::size_t i = 1; i < t.range_m.size() && t.range_m[i] > 200.0; ++i)
        increases += t.range_m[i] > t.range_m[i - 1];
    EXPECT_EQ(increases, 0) << "the range grew while approaching";
    ASSERT_TRUE(runner.director().labels().at(0).end_s.has_value());
    EXPECT_NEAR(t.range_m.back(), 200.0, 120.0);
}

TEST(Behaviours, HideKeepsTheShieldBetweenItselfAndTheWatcher) {
    Scenario s;
    s.name = "hide";
    s.bounds_min = {-30000, -30000};
    s.bounds_max = {30000, 30000};
    // The watcher (navy) stands off to the east; a container ship steams north; a small boat hides.
    s.agents = {vessel(1, AgentClass::navy, {3000, 2000}, 0.0, 0.0, 120.0),
                vessel(2, AgentClass::merchant, {0, 0}, 0.0, 6.0, 300.0),
                vessel(3, AgentClass::small_boat, {-300, -600}, 0.0, 6.0, 10.0)};
    s.agents[2].max_speed_mps = 15.0;
    BehaviourSpec b = spec_of(Intention::hide);
    b.target = 1;
    b.shield = 2;
    s.plans.push_back({3, {behaviour_order(0.0, b)}});
    sim::Runner runner(std::move(s));
    int hidden_frames = 0;
    int frames = 0;
    for (int i = 0; i < 30 * 600; ++i) {
        runner.step();
        if (i < 30 * 180) continue;  // settle
        const auto st = runner.world().states();
        // The shield hull (300 m long) crosses the line of sight from the watcher to the boat.
        const Vec2 w = st[0].position;
        const Vec2 boat = st[2].position;
        const Vec2 shield = st[1].position;
        const Vec2 d = boat - w;
        const double t = std::clamp(dot(shield - w, d) / dot(d, d), 0.0, 1.0);
        hidden_frames += distance(w + d * t, shield) < 150.0 && t < 1.0;
        ++frames;
    }
    EXPECT_GT(hidden_frames, frames * 9 / 10);
}

TEST(Behaviours, LoiterAndTransitGiveRoutes) {
    BehaviourSpec loiter = spec_of(Intention::loiter);
    loiter.centre = {0, 3000};
    loiter.radius_m = 500.0;
    Scenario s = two_ships({0, 3000}, 0.0, 3.0, loiter);
    sim::Runner runner(std::move(s));
    double max_from_centre = 0.0;
    for (int i = 0; i < 30 * 900; ++i) {
        runner.step();
        if (i > 30 * 120)
            max_from_centre = std::max(max_from_centre, distance(runner.world().states()[1].position, {0, 3000}));
    }
    EXPECT_LT(max_from_centre, 800.0);
    EXPECT_GT(runner.world().states()[1].speed_mps, 1.0) << "a loiter keeps moving";
    EXPECT_EQ(runner.director().labels().at(0).target, 0U);
}

TEST(Behaviours, InterceptPointSolvesTheMeeting) {
    // Target at (1000, 0) moving north at 5 m/s; we are at the origin at 10 m/s.
    const auto p = behaviours::intercept_point({0, 0}, 10.0, {1000, 0}, {0, 5});
    ASSERT_TRUE(p.has_value());
    const double tau = p->y_m / 5.0;
    EXPECT_NEAR(norm(*p), 10.0 * tau, 1e-6);
    // A faster target running away cannot be met.
    EXPECT_FALSE(behaviours::intercept_point({0, 0}, 5.0, {0, 1000}, {0, 10}).has_value());
}

TEST(Director, OnlyChangedCommandsGoOutAndLabelsCloseWhenReplaced) {
    BehaviourSpec follow = spec_of(Intention::follow);
    Scenario s = two_ships({0, -1000}, 0.0, 5.0, follow);
    Order stop;
    stop.at_s = 60.0;
    stop.speed_mps = 0.0;
    s.plans[0].orders.push_back(stop);
    behaviours::Director director(s);
    std::vector<behaviours::ShipState> ships{{1, {0, 0}, 0.0, 5.0}, {2, {0, -300}, 0.0, 5.0}};
    const auto first = director.update(0.0, ships);
    ASSERT_EQ(first.size(), 1U);
    EXPECT_TRUE(director.labels_changed());
    EXPECT_TRUE(director.update(1.0 / 30.0, ships).empty()) << "the same situation sent the same command twice";
    director.update(60.0, ships);
    ASSERT_TRUE(director.labels().at(0).end_s.has_value());
    EXPECT_DOUBLE_EQ(*director.labels()[0].end_s, 60.0);
}
