#include "navint/common/scenario.hpp"
#include "navint/simulator/world.hpp"
#include "test_ships.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <optional>
#include <random>

using namespace navint;
using sim::EventKind;
using sim::World;

namespace {

AgentSpec ship(std::uint32_t id, AgentClass cls, Vec2 at, double heading_deg, double speed_mps) {
    return test_support::test_ship(id, cls, {20.0, 5.0, 10.0, 0.5, 6.0}, at, heading_deg, speed_mps);
}

using test_support::open_sea;

std::vector<sim::Event> step_collecting(World& w, int steps) {
    std::vector<sim::Event> all;
    for (int i = 0; i < steps; ++i) {
        w.step();
        all.insert(all.end(), w.events().begin(), w.events().end());
    }
    return all;
}

bool has(const std::vector<sim::Event>& events, EventKind kind, bool active, std::uint32_t subject) {
    return std::any_of(events.begin(), events.end(), [&](const sim::Event& e) {
        return e.kind == kind && e.active == active && e.subject == subject;
    });
}

}  // namespace

TEST(Kinematics, RespectsTurnRateAccelerationAndMaxSpeed) {
    World w(open_sea({ship(1, AgentClass::merchant, {0, 0}, 0.0, 0.0)}));
    sim::Command c;
    c.heading_rad = deg_to_rad(170.0);
    c.speed_mps = 50.0;  // above the max: clamped
    ASSERT_TRUE(w.command(1, c));
    const double dt = w.time_step_s();
    const AgentSpec& spec = w.scenario().agents[0];
    double heading = w.states()[0].heading_rad;
    double speed = w.states()[0].speed_mps;
    for (int i = 0; i < 30 * 60; ++i) {
        w.step();
        const auto& s = w.states()[0];
        EXPECT_LE(std::abs(wrap_pi(s.heading_rad - heading)), deg_to_rad(spec.max_turn_rate_deg_s) * dt + 1e-12);
        EXPECT_LE(s.speed_mps - speed, spec.max_accel_mps2 * dt + 1e-12);
        EXPECT_LE(s.speed_mps, spec.max_speed_mps);
        heading = s.heading_rad;
        speed = s.speed_mps;
    }
    // After a minute it has completed the turn (170° at 6°/s) and reached its max speed (10 m/s at 0.5 m/s²).
    EXPECT_NEAR(rad_to_deg(heading), 170.0, 1e-9);
    EXPECT_DOUBLE_EQ(speed, spec.max_speed_mps);
}

TEST(Kinematics, TurnsTheShortWayRound) {
    World w(open_sea({ship(1, AgentClass::merchant, {0, 0}, 350.0, 5.0)}));
    sim::Command c;
    c.heading_rad = deg_to_rad(20.0);
    w.command(1, c);
    w.step();
    const double h = rad_to_deg(w.states()[0].heading_rad);
    EXPECT_NEAR(h, 350.0 + 6.0 / 30.0, 1e-9);  // turned clockwise through north, not 330° anticlockwise
}

TEST(Navigation, ArrivesAtEachWaypointThenStops) {
    Scenario s = open_sea({ship(1, AgentClass::merchant, {0, 0}, 0.0, 5.0)});
    const std::vector<Vec2> route{{0, 1000}, {1000, 1000}};
    s.plans.push_back({1, {Order{0.0, route, false, 5.0, std::nullopt, std::nullopt}}});
    World w(std::move(s));
    double closest_first = 1e9;
    double closest_second = 1e9;
    for (int i = 0; i < 30 * 600; ++i) {
        w.step();
        closest_first = std::min(closest_first, distance(w.states()[0].position, route[0]));
        closest_second = std::min(closest_second, distance(w.states()[0].position, route[1]));
    }
    // Arrival radius: the larger of the hull length and 1.2 turning radii (5 m/s at 6°/s: 57 m).
    EXPECT_LE(closest_first, 1.2 * 5.0 / deg_to_rad(6.0) + 1e-6);
    EXPECT_LE(closest_second, 1.2 * 5.0 / deg_to_rad(6.0) + 1e-6);
    EXPECT_DOUBLE_EQ(w.states()[0].speed_mps, 0.0);  // route done: stopped
}

TEST(Navigation, LoopingRouteKeepsGoing) {
    Scenario s = open_sea({ship(1, AgentClass::merchant, {0, 0}, 0.0, 5.0)});
    s.plans.push_back(
        {1, {Order{0.0, {{0, 800}, {800, 800}, {800, 0}, {0, 0}}, true, 5.0, std::nullopt, std::nullopt}}});
    World w(std::move(s));
    for (int i = 0; i < 30 * 1200; ++i) w.step();
    EXPECT_GT(w.states()[0].speed_mps, 4.9);
}

TEST(Navigation, ScriptedOrdersApplyAtTheirTime) {
    Scenario s = open_sea({ship(1, AgentClass::merchant, {0, 0}, 0.0, 5.0)});
    s.plans.push_back({1, {Order{10.0, {}, false, 0.0, std::nullopt, std::nullopt}}});
    World w(std::move(s));
    for (int i = 0; i < 30 * 10 - 1; ++i) w.step();
    EXPECT_DOUBLE_EQ(w.states()[0].speed_mps, 5.0);
    for (int i = 0; i < 30 * 20; ++i) w.step();
    EXPECT_DOUBLE_EQ(w.states()[0].speed_mps, 0.0);
}

TEST(Commands, RejectsUnknownAgentsAndNonFiniteValues) {
    World w(open_sea({ship(1, AgentClass::merchant, {0, 0}, 0.0, 5.0)}));
    sim::Command ok;
    ok.speed_mps = 2.0;
    EXPECT_FALSE(w.command(99, ok));
    sim::Command nan_speed;
    nan_speed.speed_mps = std::nan("");
    EXPECT_FALSE(w.command(1, nan_speed));
    sim::Command nan_waypoint;
    nan_waypoint.waypoints = {{0, std::numeric_limits<double>::infinity()}};
    EXPECT_FALSE(w.command(1, nan_waypoint));
    EXPECT_TRUE(w.command(1, ok));
}

TEST(Collisions, ShipsOnACollisionCourseAreReported) {
    // Head-on at 5 m/s each from 200 m apart: hulls (20 m) touch after ~18 s, then pass through.
    World w(open_sea(
        {ship(1, AgentClass::merchant, {0, 0}, 0.0, 5.0), ship(2, AgentClass::merchant, {0, 200}, 180.0, 5.0)}));
    const auto events = step_collecting(w, 30 * 40);
    EXPECT_TRUE(has(events, EventKind::collision, true, 1));
    EXPECT_TRUE(has(events, EventKind::collision, false, 1));  // cleared once they separate
    const auto first =
        std::find_if(events.begin(), events.end(), [](const sim::Event& e) { return e.kind == EventKind::collision; });
    ASSERT_NE(first, events.end());
    EXPECT_EQ(first->other, 2U);
    EXPECT_LE(first->distance_m, 20.0 + 1e-6);
}

TEST(Collisions, ASideBySideOverlapEndsWhenTheHullsPart) {
    // On a course of 40°, ship 2 slides past ship 1 (at rest) 3 m to its side: the 5 m beams
    // overlap by 2 m while the 20 m hulls overlap lengthwise, |along| < 20 m. The contact normal is
    // athwartships and the motion along the hulls, so a contact point kept from an earlier step would
    // still read as touching after they part (as it did while the hulls' boxes, wider than the hulls
    // on this course, still overlapped); the end must come within one step (1/6 m) of along = 20 m.
    const double course_deg = 40.0;
    const Vec2 ahead = heading_vector(deg_to_rad(course_deg));
    const Vec2 beam{ahead.y_m, -ahead.x_m};
    World w(open_sea({ship(1, AgentClass::merchant, {0, 0}, course_deg, 0.0),
                      ship(2, AgentClass::merchant, beam * 3.0 - ahead * 30.0, course_deg, 5.0)}));
    std::optional<double> start_along, end_along;
    for (int i = 0; i < 30 * 20 && !end_along; ++i) {
        w.step();
        const Vec2 d = w.states()[1].position - w.states()[0].position;
        for (const sim::Event& e : w.events()) {
            if (e.kind == EventKind::collision) (e.active ? start_along : end_along) = dot(d, ahead);
        }
    }
    ASSERT_TRUE(start_along.has_value());
    ASSERT_TRUE(end_along.has_value());
    EXPECT_NEAR(*start_along, -20.0, 5.0 / 30.0 + 1e-6);
    EXPECT_NEAR(*end_along, 20.0, 5.0 / 30.0 + 1e-6);
}

TEST(Collisions, ShipsThatMissAreNot) {
    // Parallel opposite courses 50 m apart: hulls 5 m wide never touch.
    World w(open_sea(
        {ship(1, AgentClass::merchant, {0, 0}, 0.0, 5.0), ship(2, AgentClass::merchant, {50, 200}, 180.0, 5.0)}));
    const auto events = step_collecting(w, 30 * 40);
    EXPECT_FALSE(has(events, EventKind::collision, true, 1));
}

TEST(Collisions, RunningOntoLandIsReportedAndStopsTheShip) {
    Scenario s = open_sea({ship(1, AgentClass::merchant, {0, 0}, 90.0, 5.0)});
    s.land.push_back({"island", {{300, -200}, {600, -200}, {600, 200}, {300, 200}}});
    World w(std::move(s));
    const auto events = step_collecting(w, 30 * 120);
    ASSERT_TRUE(has(events, EventKind::aground, true, 1));
    EXPECT_TRUE(w.states()[0].aground);
    EXPECT_DOUBLE_EQ(w.states()[0].speed_mps, 0.0);
    EXPECT_LT(w.states()[0].position.x_m, 300.0);  // stopped at the shore, bow on the sand
}

class LawAlerts : public ::testing::Test {
protected:
    // A naval vessel at the origin, stopped; the other ship on its beam moving tangentially, so its
    // distance stays put during the step.
    static std::vector<sim::Event> first_step(double distance_m, double speed_mps,
                                              AgentClass cls = AgentClass::fishing) {
        World w(open_sea({ship(1, AgentClass::navy, {0, 0}, 0.0, 0.0), ship(2, cls, {distance_m, 0}, 0.0, speed_mps)}));
        w.step();
        return {w.events().begin(), w.events().end()};
    }
};

TEST_F(LawAlerts, RestrictedZoneAt99mButNot101m) {
    EXPECT_TRUE(has(first_step(99.0, 0.0), EventKind::restricted_zone, true, 2));
    EXPECT_FALSE(has(first_step(101.0, 0.0), EventKind::restricted_zone, true, 2));
}

TEST_F(LawAlerts, WakeZoneAt499mButNot501m) {
    EXPECT_TRUE(has(first_step(499.0, 5.0), EventKind::wake_zone, true, 2));
    EXPECT_FALSE(has(first_step(501.0, 5.0), EventKind::wake_zone, true, 2));
    // Slower than the wake speed (2.572 m/s): no alert even close in.
    EXPECT_FALSE(has(first_step(300.0, 2.0), EventKind::wake_zone, true, 2));
}

TEST_F(LawAlerts, NavalVesselsDoNotAlertEachOther) { EXPECT_TRUE(first_step(50.0, 5.0, AgentClass::navy).empty()); }

TEST_F(LawAlerts, ClearedWhenTheShipLeaves) {
    World w(open_sea({ship(1, AgentClass::navy, {0, 0}, 0.0, 0.0), ship(2, AgentClass::fishing, {90, 0}, 90.0, 5.0)}));
    const auto events = step_collecting(w, 30 * 10);
    EXPECT_TRUE(has(events, EventKind::restricted_zone, true, 2));
    EXPECT_TRUE(has(events, EventKind::restricted_zone, false, 2));
}

// Many naval vessels among many others: the zone events are exactly what the rule gives pair by pair
// (every naval vessel × every other ship, in that order), entries and exits, however the world
// finds the pairs that are near.
TEST_F(LawAlerts, ManyShipsGiveThePairByPairEventsInOrder) {
    std::mt19937_64 rng(42);
    auto uniform = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    std::vector<AgentSpec> ships;
    for (std::uint32_t id = 1; id <= 90; ++id) {
        ships.push_back(ship(id, id % 6 == 0 ? AgentClass::navy : AgentClass::fishing,
                             {uniform(-1500.0, 1500.0), uniform(-1500.0, 1500.0)}, uniform(0.0, 360.0),
                             uniform(0.0, 6.0)));
    }
    const Scenario scenario = open_sea(ships);
    const Rules& r = scenario.rules;
    World w(scenario);
    std::map<std::pair<std::size_t, std::size_t>, std::pair<bool, bool>> inside;  // (navy, other): restricted, wake
    std::size_t entries = 0, exits = 0;
    for (int step = 0; step < 30 * 60; ++step) {
        w.step();
        std::vector<sim::Event> expected;
        const auto states = w.states();
        for (std::size_t n = 0; n < ships.size(); ++n) {
            if (ships[n].agent_class != AgentClass::navy) continue;
            for (std::size_t o = 0; o < ships.size(); ++o) {
                if (ships[o].agent_class == AgentClass::navy) continue;
                const double d = norm(states[o].position - states[n].position);
                const double v = states[o].speed_mps;
                auto& [in_r, in_w] = inside[{n, o}];
                const bool now_r = d <= r.restricted_range_m;
                const bool now_w = d <= r.wake_range_m && v > r.wake_speed_mps;
                if (now_r != in_r)
                    expected.push_back({EventKind::restricted_zone, now_r, ships[o].id, ships[n].id, d, v});
                if (now_w != in_w) expected.push_back({EventKind::wake_zone, now_w, ships[o].id, ships[n].id, d, v});
                in_r = now_r;
                in_w = now_w;
            }
        }
        std::vector<sim::Event> got;
        for (const auto& e : w.events()) {
            if (e.kind == EventKind::restricted_zone || e.kind == EventKind::wake_zone) got.push_back(e);
        }
        ASSERT_EQ(got.size(), expected.size()) << "step " << step;
        for (std::size_t i = 0; i < got.size(); ++i) {
            ASSERT_EQ(got[i].kind, expected[i].kind) << "step " << step << ", event " << i;
            ASSERT_EQ(got[i].active, expected[i].active) << "step " << step << ", event " << i;
            ASSERT_EQ(got[i].subject, expected[i].subject) << "step " << step << ", event " << i;
            ASSERT_EQ(got[i].other, expected[i].other) << "step " << step << ", event " << i;
            ASSERT_DOUBLE_EQ(got[i].distance_m, expected[i].distance_m);
            (got[i].active ? entries : exits) += 1;
        }
    }
    EXPECT_GT(entries, 20U) << "too few zone entries to tell";
    EXPECT_GT(exits, 10U) << "too few zone exits to tell";
}

TEST(Determinism, SameScenarioSameTrajectoriesBitForBit) {
    const Scenario harbour = load_scenario(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "harbour.json");
    World a(harbour);
    World b(harbour);
    for (int i = 0; i < 30 * 120; ++i) {
        a.step();
        b.step();
        ASSERT_EQ(a.state_hash(), b.state_hash()) << "diverged at frame " << a.frame();
    }
    // And the hash does see a difference: nudge one ship by a millimetre.
    Scenario nudged = harbour;
    nudged.agents[5].start_position.x_m += 0.001;
    World c(nudged);
    for (int i = 0; i < 30 * 120; ++i) c.step();
    EXPECT_NE(a.state_hash(), c.state_hash());
}

TEST(Snapshot, ContinuesWhereTheWorldWas) {
    const Scenario harbour = load_scenario(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "harbour.json");
    World original(harbour);
    for (int i = 0; i < 30 * 50; ++i) original.step();
    World resumed(original.snapshot());
    for (std::size_t i = 0; i < original.states().size(); ++i) {
        EXPECT_NEAR(distance(original.states()[i].position, resumed.states()[i].position), 0.0, 1e-9);
    }
    for (int i = 0; i < 30 * 30; ++i) {
        original.step();
        resumed.step();
    }
    // Headings go through degrees in the file, so allow rounding-level drift, nothing more.
    for (std::size_t i = 0; i < original.states().size(); ++i) {
        EXPECT_NEAR(distance(original.states()[i].position, resumed.states()[i].position), 0.0, 1e-3)
            << original.scenario().agents[i].name;
    }
}
