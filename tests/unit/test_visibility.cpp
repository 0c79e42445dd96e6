// Line of sight, ranges and lost-contact projection of the visibility engine.

#include "navint/common/scenario.hpp"
#include "navint/simulator/runner.hpp"
#include "navint/visibility/visibility.hpp"

#include <gtest/gtest.h>

#include <numbers>

using namespace navint;
using namespace navint::visibility;

namespace {

AgentSpec ship(std::uint32_t id, AgentClass c, double length, double beam) {
    AgentSpec a;
    a.id = id;
    a.name = "ship " + std::to_string(id);
    a.agent_class = c;
    a.length_m = length;
    a.beam_m = beam;
    return a;
}

LandMass square_island(double half_m) {
    LandMass l;
    l.name = "island";
    l.outline = {{-half_m, -half_m}, {half_m, -half_m}, {half_m, half_m}, {-half_m, half_m}};
    return l;
}

constexpr double kNorth = 0.0;

}  // namespace

TEST(Visibility, ShipBehindAnIslandIsHiddenUntilItClearsIt) {
    const std::vector<LandMass> land{square_island(200.0)};
    const std::vector<AgentSpec> agents{ship(1, AgentClass::navy, 120, 15), ship(2, AgentClass::merchant, 200, 30)};
    Visibility v(land, agents);
    v.update(0.0, std::vector<ShipState>{{1, {-2000, 0}, kNorth, 0.0}, {2, {2000, 0}, kNorth, 5.0}});
    EXPECT_FALSE(v.sees(1, 2));
    EXPECT_FALSE(v.sees(2, 1));
    EXPECT_EQ(v.pairs_tested(), 1U);  // once per unordered pair
    // Steamed north 1.5 km: the sightline passes 750 m north of the island's centre.
    v.update(300.0, std::vector<ShipState>{{1, {-2000, 0}, kNorth, 0.0}, {2, {2000, 1500}, kNorth, 5.0}});
    EXPECT_TRUE(v.sees(1, 2));
    EXPECT_TRUE(v.sees(2, 1));
    EXPECT_EQ(v.land_polygons(), 1U);
}

TEST(Visibility, SmallBoatBehindAContainerShipIsHiddenFromTheFarSideOnly) {
    // The container ship lies north–south at the origin (beam ±20 m); the boat just east of it.
    const std::vector<AgentSpec> agents{ship(1, AgentClass::navy, 120, 15), ship(2, AgentClass::navy, 120, 15),
                                        ship(3, AgentClass::merchant, 300, 40), ship(4, AgentClass::small_boat, 10, 3)};
    Visibility v({}, agents);
    v.update(0.0, std::vector<ShipState>{{1, {-3000, 0}, kNorth, 5.0},
                                         {2, {3000, 0}, kNorth, 5.0},
                                         {3, {0, 0}, kNorth, 5.0},
                                         {4, {45, 0}, kNorth, 5.0}});
    EXPECT_FALSE(v.sees(1, 4)) << "the hull stands between the far observer and the boat";
    EXPECT_TRUE(v.sees(2, 4)) << "nothing stands between the near observer and the boat";
    EXPECT_TRUE(v.sees(1, 3));
    EXPECT_TRUE(v.sees(2, 3)) << "a small boat hides nothing as tall as a container ship";
    EXPECT_FALSE(v.sees(4, 1)) << "the same sightline, seen from the boat";
}

TEST(Visibility, OutOfRangeIsNotVisible) {
    const std::vector<AgentSpec> agents{ship(1, AgentClass::small_boat, 10, 3), ship(2, AgentClass::navy, 120, 15)};
    Visibility v({}, agents);
    v.update(0.0, std::vector<ShipState>{{1, {0, 0}, kNorth, 5.0}, {2, {0, 5000}, kNorth, 5.0}});
    EXPECT_FALSE(v.sees(1, 2)) << "5 km is beyond a small boat's 4 km";
    EXPECT_TRUE(v.sees(2, 1)) << "and within a naval vessel's 12 km";
    v.update(1.0, std::vector<ShipState>{{1, {0, 0}, kNorth, 5.0}, {2, {0, 20000}, kNorth, 5.0}});
    EXPECT_FALSE(v.sees(2, 1));
    EXPECT_EQ(v.pairs_tested(), 0U) << "pairs out of both ranges need no sightline";
}

TEST(Visibility, LostContactIsProjectedFromItsLastSpeedAndHeading) {
    const std::vector<LandMass> land{square_island(200.0)};
    const std::vector<AgentSpec> agents{ship(1, AgentClass::navy, 120, 15), ship(2, AgentClass::merchant, 200, 30)};
    Visibility v(land, agents);
    const double east = std::numbers::pi / 2.0;
    v.update(0.0, std::vector<ShipState>{{1, {-2000, 0}, kNorth, 0.0}, {2, {1000, -1500}, east, 5.0}});
    ASSERT_TRUE(v.sees(1, 2));
    // Ten seconds later it is behind the island (it turned north and is there now).
    v.update(10.0, std::vector<ShipState>{{1, {-2000, 0}, kNorth, 0.0}, {2, {1000, 0}, kNorth, 5.0}});
    ASSERT_FALSE(v.sees(1, 2));
    const ObserverView* view = v.view(1);
    ASSERT_NE(view, nullptr);
    ASSERT_EQ(view->lost.size(), 1U);
    const LostContact& lost = view->lost[0];
    EXPECT_EQ(lost.id, 2U);
    EXPECT_NEAR(lost.projected.x_m, 1050.0, 1e-9);
    EXPECT_NEAR(lost.projected.y_m, -1500.0, 1e-9);
    EXPECT_DOUBLE_EQ(lost.last_seen_s, 0.0);
    EXPECT_TRUE(lost.projection_in_view) << "where it would be is in plain view: the thesis's hiding test";
    // The projection keeps moving with the last known velocity.
    v.update(40.0, std::vector<ShipState>{{1, {-2000, 0}, kNorth, 0.0}, {2, {1000, 0}, kNorth, 0.0}});
    ASSERT_EQ(v.view(1)->lost.size(), 1U);
    EXPECT_NEAR(v.view(1)->lost[0].projected.x_m, 1200.0, 1e-9);
}

TEST(Visibility, TheHidingBoatIsProjectedInViewButNotSeenAndTheShieldIsNot) {
    const Scenario s = load_scenario(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "hide.json");
    sim::Runner runner(s);
    Visibility v(s.land, s.agents);
    constexpr std::uint32_t kWatcher = 1, kShield = 3, kBoat = 4;
    int boat_hidden_in_view = 0;
    int shield_hidden_in_view = 0;
    int boat_seen = 0;
    std::vector<ShipState> ships;
    const auto frames = static_cast<std::uint64_t>(s.duration_s * s.physics_hz);
    for (std::uint64_t f = 0; f < frames; ++f) {
        runner.step();
        if (f % static_cast<std::uint64_t>(s.physics_hz) != 0) continue;  // once a second
        const auto states = runner.world().states();
        ships.clear();
        for (std::size_t i = 0; i < states.size(); ++i) {
            ships.push_back({s.agents[i].id, states[i].position, states[i].heading_rad, states[i].speed_mps});
        }
        v.update(runner.world().sim_time_s(), ships);
        boat_seen += v.sees(kWatcher, kBoat) ? 1 : 0;
        for (const LostContact& l : v.view(kWatcher)->lost) {
            if (!l.projection_in_view) continue;
            if (l.id == kBoat) ++boat_hidden_in_view;
            if (l.id == kShield) ++shield_hidden_in_view;
        }
    }
    EXPECT_GT(boat_hidden_in_view, 10) << "the boat's projected position in view while it is not seen";
    EXPECT_GT(boat_seen, 10) << "the boat is seen before it hides and when it attacks";
    EXPECT_EQ(shield_hidden_in_view, 0) << "the container ship is never hidden";
}
