// The hiding tracker (hiding.hpp) on hand-made views: the thesis's test, a boat making for the
// cover of a container ship's hull, what is not hiding (drawing away from the cover, cover too far,
// too low or naval), and how hiding ends.

#include "navint/planner/hiding.hpp"
#include "test_ships.hpp"

#include <gtest/gtest.h>

#include <numbers>

using namespace navint;
using namespace navint::planner;

namespace {

constexpr double kEast = std::numbers::pi / 2.0;
constexpr double kWest = 3.0 * std::numbers::pi / 2.0;

using test_support::test_ship;

/// Vessel 1 (navy) lying still at the origin; container ship 3 (300 × 50 m, 35 m high) 3 km north of
/// it steaming east at 7 m/s; boat 4 (10 m, 2 m high) 400 m astern of the ship and 200 m farther
/// from the vessel, at 11 m/s: on these courses it is behind the hull, as the vessel sees it, from
/// about 49 s to 140 s.
struct Scene {
    Scene() {
        tracker.set_agents(std::vector<AgentSpec>{
            test_ship(1, AgentClass::navy, 140, 23), test_ship(3, AgentClass::merchant, 300, 50),
            test_ship(4, AgentClass::small_boat, 10, 1.7), test_ship(5, AgentClass::tanker, 240, 40)});
    }
    Poses poses(double t, double boat_heading = kEast) const {
        Poses p;
        p[1] = {{0.0, 0.0}, 0.0, 0.0};
        p[3] = {{-1000.0 + 7.0 * t, 3000.0}, kEast, 7.0};
        const double boat_x = boat_heading == kEast ? -1400.0 + 11.0 * t : -1400.0 - 11.0 * t;
        p[4] = {{boat_x, 3200.0}, boat_heading, 11.0};
        return p;
    }
    std::vector<HidingEvent> step(double t, const Poses& p, VesselView view) {
        view.observer = 1;
        return tracker.update(t, p, std::vector<VesselView>{view}, {1});
    }
    HidingTracker tracker;
};

}  // namespace

TEST(Hiding, TheThesisTestCallsItAtOnceAndSeeingTheShipEndsIt) {
    Scene s;
    auto e = s.step(0.0, s.poses(0.0), {1, {3}, {{4, {0.0, 500.0}, true}}});
    ASSERT_EQ(e.size(), 1U);
    EXPECT_TRUE(e[0].started);
    EXPECT_EQ(e[0].ship, 4U);
    EXPECT_EQ(e[0].vessel, 1U);
    EXPECT_EQ(e[0].why, HidingEvent::Why::projection_in_view);
    EXPECT_EQ(s.tracker.hiding().count({1, 4}), 1U);
    // Lost from the view altogether: still hiding.
    EXPECT_TRUE(s.step(2.0, s.poses(2.0), {1, {3}, {}}).empty());
    // Seen again, on a course away from the ship: it ends.
    e = s.step(4.0, s.poses(4.0, kWest), {1, {3, 4}, {}});
    ASSERT_EQ(e.size(), 1U);
    EXPECT_FALSE(e[0].started);
    EXPECT_EQ(e[0].why, HidingEvent::Why::seen);
    EXPECT_TRUE(s.tracker.hiding().empty());
}

TEST(Hiding, ABoatMakingForAHullsCoverHidesOnceItHasHeldThatCourseLongEnough) {
    Scene s;
    const Pose vessel{{0.0, 0.0}, 0.0, 0.0};
    const auto p = s.poses(0.0);
    EXPECT_TRUE(s.tracker.heading_into_cover(vessel, 1, p.at(4), 4, p.at(3), 3));
    EXPECT_FALSE(s.tracker.heading_into_cover(vessel, 1, p.at(3), 3, p.at(4), 4)) << "a boat is no cover for a ship";
    for (double t = 0.0; t < 20.0; t += 2.0) {
        EXPECT_TRUE(s.step(t, s.poses(t), {1, {3, 4}, {}}).empty()) << "called too soon, at " << t << " s";
    }
    const auto e = s.step(20.0, s.poses(20.0), {1, {3, 4}, {}});
    ASSERT_EQ(e.size(), 1U);
    EXPECT_TRUE(e[0].started);
    EXPECT_EQ(e[0].why, HidingEvent::Why::into_cover);
    EXPECT_EQ(e[0].cover, 3U);
}

TEST(Hiding, ABreakInTheCourseStartsTheHoldAgain) {
    Scene s;
    for (double t = 0.0; t <= 10.0; t += 2.0) s.step(t, s.poses(t), {1, {3, 4}, {}});
    s.step(12.0, s.poses(12.0, kWest), {1, {3, 4}, {}});  // turned away: drawing away from its cover
    for (double t = 14.0; t < 34.0; t += 2.0) EXPECT_TRUE(s.step(t, s.poses(t), {1, {3, 4}, {}}).empty());
    EXPECT_EQ(s.step(34.0, s.poses(34.0), {1, {3, 4}, {}}).size(), 1U);
}

TEST(Hiding, NoCoverNoHiding) {
    Scene s;
    const Pose vessel{{0.0, 0.0}, 0.0, 0.0};
    auto p = s.poses(0.0, kWest);
    EXPECT_FALSE(s.tracker.heading_into_cover(vessel, 1, p.at(4), 4, p.at(3), 3)) << "drawing away from the ship";
    p = s.poses(0.0);
    p[4].position = {-3400.0, 3200.0};  // 2.4 km astern: too far for cover
    EXPECT_FALSE(s.tracker.heading_into_cover(vessel, 1, p.at(4), 4, p.at(3), 3));
    p = s.poses(0.0);
    p[4].position = {-1400.0, 2800.0};  // between the vessel and the ship: the hull is behind it
    EXPECT_FALSE(s.tracker.heading_into_cover(vessel, 1, p.at(4), 4, p.at(3), 3));
    // The ship it is not hiding behind is not seen by the vessel: no cover it knows of.
    for (double t = 0.0; t <= 40.0; t += 2.0) EXPECT_TRUE(s.step(t, s.poses(t), {1, {4}, {}}).empty());
}

TEST(Hiding, MakingForCoverAndThenLostThereIsStillHiding) {
    Scene s;
    for (double t = 0.0; t <= 20.0; t += 2.0) s.step(t, s.poses(t), {1, {3, 4}, {}});
    ASSERT_EQ(s.tracker.hiding().count({1, 4}), 1U);
    // Behind the hull: lost, its projection behind the hull too (not in view).
    for (double t = 22.0; t <= 200.0; t += 2.0) {
        EXPECT_TRUE(s.step(t, s.poses(t), {1, {3}, {{4, {-1000.0 + 7.0 * t, 3300.0}, false}}}).empty()) << t;
    }
    EXPECT_EQ(s.tracker.hiding().count({1, 4}), 1U);
}

TEST(Hiding, ANavalVesselIsNoCover) {
    Scene s;
    s.tracker.set_agents(std::vector<AgentSpec>{test_ship(1, AgentClass::navy, 140, 23),
                                                test_ship(3, AgentClass::navy, 300, 50),
                                                test_ship(4, AgentClass::small_boat, 10, 1.7)});
    for (double t = 0.0; t <= 40.0; t += 2.0) {
        EXPECT_TRUE(s.tracker.update(t, s.poses(t), std::vector<VesselView>{{1, {3, 4}, {}}}, {1, 3}).empty());
    }
}

TEST(Hiding, AShipOrVesselGoneEndsIt) {
    Scene s;
    s.step(0.0, s.poses(0.0), {1, {3}, {{4, {0.0, 500.0}, true}}});
    auto p = s.poses(2.0);
    p.erase(4);
    const auto e = s.step(2.0, p, {1, {3}, {}});
    ASSERT_EQ(e.size(), 1U);
    EXPECT_FALSE(e[0].started);
    EXPECT_EQ(e[0].why, HidingEvent::Why::gone);
    // Views of ships that are no naval vessel are not read.
    EXPECT_TRUE(
        s.tracker.update(4.0, s.poses(4.0), std::vector<VesselView>{{3, {}, {{4, {0.0, 0.0}, true}}}}, {1}).empty());
}
