// Line of sight, ranges and lost-contact projection of the visibility engine.

#include "navint/common/scenario.hpp"
#include "navint/simulator/runner.hpp"
#include "navint/visibility/visibility.hpp"
#include "test_ships.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <random>

using namespace navint;
using namespace navint::visibility;

namespace {

using test_support::test_ship;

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
    const std::vector<AgentSpec> agents{test_ship(1, AgentClass::navy, 120, 15),
                                        test_ship(2, AgentClass::merchant, 200, 30)};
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
    const std::vector<AgentSpec> agents{
        test_ship(1, AgentClass::navy, 120, 15), test_ship(2, AgentClass::navy, 120, 15),
        test_ship(3, AgentClass::merchant, 300, 40), test_ship(4, AgentClass::small_boat, 10, 3)};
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
    const std::vector<AgentSpec> agents{test_ship(1, AgentClass::small_boat, 10, 3),
                                        test_ship(2, AgentClass::navy, 120, 15)};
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
    const std::vector<AgentSpec> agents{test_ship(1, AgentClass::navy, 120, 15),
                                        test_ship(2, AgentClass::merchant, 200, 30)};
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
        agents.push_back(test_ship(id, c, c == AgentClass::merchant || c == AgentClass::tanker ? 300.0 : 40.0, 20.0));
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

namespace {

/// Whether segments p→q and a→b cross (2D, proper or touching).
bool segments_cross(Vec2 p, Vec2 q, Vec2 a, Vec2 b) {
    const auto side = [](Vec2 o, Vec2 u, Vec2 v) {
        return (u.x_m - o.x_m) * (v.y_m - o.y_m) - (u.y_m - o.y_m) * (v.x_m - o.x_m);
    };
    const double d1 = side(a, b, p), d2 = side(a, b, q), d3 = side(p, q, a), d4 = side(p, q, b);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

}  // namespace

// The engine finds hulls and coasts through grids, skips land whose box a line misses and hulls no
// taller than a line's lower end: what it sees must be what testing every pair against every hull
// and every stretch of coast sees.
TEST(Visibility, ACrowdedWorldSeesWhatTestingEveryHullAndCoastSees) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> where(-5000.0, 5000.0), unit(0.0, 1.0);
    const AgentClass classes[] = {AgentClass::navy,    AgentClass::merchant, AgentClass::tanker,    AgentClass::tug,
                                  AgentClass::fishing, AgentClass::pleasure, AgentClass::small_boat};
    std::vector<AgentSpec> agents;
    std::vector<ShipState> ships;
    for (std::uint32_t id = 1; id <= 160; ++id) {
        const AgentClass c = classes[id % std::size(classes)];
        agents.push_back(test_ship(id, c, c == AgentClass::merchant || c == AgentClass::tanker ? 300.0 : 40.0, 25.0));
        ships.push_back({id, {where(rng), where(rng)}, unit(rng) * 2.0 * std::numbers::pi, 5.0});
    }
    std::vector<LandMass> land;  // irregular islands of 3 to 9 corners
    for (int k = 0; k < 12; ++k) {
        LandMass l;
        l.name = "island " + std::to_string(k);
        const Vec2 centre{where(rng), where(rng)};
        const int corners = 3 + k % 7;
        for (int c = 0; c < corners; ++c) {
            const double angle = (c + 0.6 * unit(rng)) * 2.0 * std::numbers::pi / corners;
            const double radius = 150.0 + 350.0 * unit(rng);
            l.outline.push_back(centre + Vec2{std::cos(angle), std::sin(angle)} * radius);
        }
        land.push_back(l);
    }
    Visibility v(land, agents, {});
    std::size_t seen = 0, blocked = 0;
    for (int frame = 0; frame < 3; ++frame) {
        v.update(frame * 2.0, ships);
        for (std::size_t i = 0; i < ships.size(); ++i) {
            const SightClass from = default_sight(agents[i].agent_class);
            const ObserverView* view = v.view(ships[i].id);
            ASSERT_NE(view, nullptr);
            for (std::size_t j = 0; j < ships.size(); ++j) {
                if (j == i) continue;
                const Vec2 a = ships[i].position, b = ships[j].position;
                const double ha = from.height_m, hb = default_sight(agents[j].agent_class).height_m;
                bool sees = distance(a, b) <= from.range_m;
                for (const LandMass& l : land) {
                    for (std::size_t e = 0; sees && e < l.outline.size(); ++e)
                        sees = !segments_cross(a, b, l.outline[e], l.outline[(e + 1) % l.outline.size()]);
                }
                for (std::size_t k = 0; sees && k < ships.size(); ++k) {
                    if (k == i || k == j) continue;
                    // The hull as a rectangle: along the keel f, across it s; the line's stretch over it.
                    const Vec2 f = heading_vector(ships[k].heading_rad), s{f.y_m, -f.x_m};
                    const Vec2 r = a - ships[k].position, d = b - a;
                    const double start[2] = {r.x_m * f.x_m + r.y_m * f.y_m, r.x_m * s.x_m + r.y_m * s.y_m};
                    const double dir[2] = {d.x_m * f.x_m + d.y_m * f.y_m, d.x_m * s.x_m + d.y_m * s.y_m};
                    const double half[2] = {agents[k].length_m / 2.0, agents[k].beam_m / 2.0};
                    double u0 = 0.0, u1 = 1.0;
                    for (int axis = 0; axis < 2 && u0 <= u1; ++axis) {
                        const double t0 = (-half[axis] - start[axis]) / dir[axis];
                        const double t1 = (half[axis] - start[axis]) / dir[axis];
                        u0 = std::max(u0, std::min(t0, t1));
                        u1 = std::min(u1, std::max(t0, t1));
                    }
                    const double height = default_sight(agents[k].agent_class).height_m;
                    if (u0 <= u1 && std::min(ha + u0 * (hb - ha), ha + u1 * (hb - ha)) < height) sees = false;
                }
                EXPECT_EQ(v.sees(ships[i].id, ships[j].id), sees)
                    << "frame " << frame << ": ship " << ships[i].id << " → " << ships[j].id;
                (sees ? seen : blocked) += 1;
            }
        }
        for (ShipState& s : ships) s.position = s.position + heading_vector(s.heading_rad) * 40.0;
    }
    EXPECT_GT(seen, 20000U);
    EXPECT_GT(blocked, 5000U);  // by range, land and hulls: the tests decided many
}
