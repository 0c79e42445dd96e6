// Line of sight, ranges and lost-contact projection of the visibility engine.

#include "navint/common/scenario.hpp"
#include "navint/simulator/runner.hpp"
#include "navint/visibility/visibility.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <random>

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

TEST(Visibility, ManyThreadsSeeExactlyWhatOneDoes) {
    // A crowded world (ships of every class within a few kilometres, some behind islands and each
    // other) where hulls block sightlines often; ships move between frames and some vanish, so
    // lost contacts and their projections are compared too.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> where(-4000.0, 4000.0), heading(0.0, 2.0 * std::numbers::pi);
    const AgentClass classes[] = {AgentClass::navy,    AgentClass::merchant, AgentClass::tanker,    AgentClass::tug,
                                  AgentClass::fishing, AgentClass::pleasure, AgentClass::small_boat};
    std::vector<AgentSpec> agents;
    std::vector<ShipState> ships;
    for (std::uint32_t id = 1; id <= 300; ++id) {
        const AgentClass c = classes[id % std::size(classes)];
        agents.push_back(ship(id, c, c == AgentClass::merchant || c == AgentClass::tanker ? 300.0 : 40.0, 20.0));
        ships.push_back({id, {where(rng), where(rng)}, heading(rng), 5.0});
    }
    std::vector<LandMass> land;
    for (const Vec2 centre : {Vec2{-2500.0, 1500.0}, Vec2{2000.0, -2000.0}, Vec2{500.0, 2500.0}}) {
        LandMass l = square_island(300.0);
        for (Vec2& p : l.outline) p = p + centre;
        land.push_back(l);
    }
    VisibilityOptions one, many;
    one.threads = 1;
    many.threads = 4;
    Visibility a(land, agents, one), b(land, agents, many);
    std::size_t compared = 0, lost = 0, not_seen = 0;
    for (int frame = 0; frame < 20; ++frame) {
        const double t = frame * 2.0;
        a.update(t, ships);
        b.update(t, ships);
        ASSERT_EQ(a.pairs_tested(), b.pairs_tested());
        ASSERT_EQ(a.views().size(), b.views().size());
        for (std::size_t i = 0; i < a.views().size(); ++i) {
            const ObserverView& x = a.views()[i];
            const ObserverView& y = b.views()[i];
            ASSERT_EQ(x.observer, y.observer);
            ASSERT_EQ(x.visible.size(), y.visible.size()) << "observer " << x.observer << " at " << t;
            for (std::size_t k = 0; k < x.visible.size(); ++k) {
                EXPECT_EQ(x.visible[k].id, y.visible[k].id);
                EXPECT_EQ(x.visible[k].range_m, y.visible[k].range_m);
            }
            ASSERT_EQ(x.lost.size(), y.lost.size()) << "observer " << x.observer << " at " << t;
            for (std::size_t k = 0; k < x.lost.size(); ++k) {
                EXPECT_EQ(x.lost[k].id, y.lost[k].id);
                EXPECT_EQ(x.lost[k].projection_in_view, y.lost[k].projection_in_view);
            }
            compared += x.visible.size();
            lost += x.lost.size();
        }
        // Directions of the pairs tested that ended unseen (blocked by land or hulls, or beyond one
        // side's range): the blocking tests decided many of them.
        std::size_t seen_now = 0;
        for (const auto& v : a.views()) seen_now += v.visible.size();
        not_seen += 2 * a.pairs_tested() - seen_now;
        // Move everyone a little, and let every tenth ship vanish for good halfway.
        for (ShipState& s : ships) s.position = s.position + heading_vector(s.heading_rad) * 10.0;
        if (frame == 10) std::erase_if(ships, [](const ShipState& s) { return s.id % 10 == 0; });
    }
    EXPECT_GT(compared, 100000U);  // the comparison covered real sightlines
    EXPECT_GT(lost, 100U);
    EXPECT_GT(not_seen, 1000U);
}
