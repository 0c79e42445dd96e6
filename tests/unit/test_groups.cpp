// Group formation and break-up from recognized "follow" intentions (disjoint sets per frame).

#include "navint/planner/groups.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

using namespace navint::planner;
using Follows = std::vector<std::pair<std::uint32_t, std::uint32_t>>;
using Ids = std::vector<std::uint32_t>;

TEST(Groups, FormGrowSplitAndDissolve) {
    GroupTracker t;
    EXPECT_TRUE(t.update(Follows{}).empty());

    auto e = t.update(Follows{{2, 1}});  // 2 follows 1: a group forms
    ASSERT_EQ(e.size(), 1U);
    EXPECT_EQ(e[0].kind, GroupEvent::Kind::formed);
    EXPECT_EQ(e[0].members, (Ids{1, 2}));
    EXPECT_EQ(e[0].ships, (Ids{1, 2}));

    EXPECT_TRUE(t.update(Follows{{2, 1}}).empty()) << "the same group next frame is no event";

    e = t.update(Follows{{2, 1}, {3, 2}});  // 3 follows 2: it joins the group
    ASSERT_EQ(e.size(), 1U);
    EXPECT_EQ(e[0].kind, GroupEvent::Kind::formed);
    EXPECT_EQ(e[0].members, (Ids{1, 2, 3}));
    EXPECT_EQ(e[0].ships, (Ids{3}));

    e = t.update(Follows{{3, 2}});  // 2 no longer follows 1: 1 leaves
    ASSERT_EQ(e.size(), 1U);
    EXPECT_EQ(e[0].kind, GroupEvent::Kind::broken);
    EXPECT_EQ(e[0].members, (Ids{1, 2, 3}));
    EXPECT_EQ(e[0].ships, (Ids{1}));
    EXPECT_EQ(t.groups(), (std::vector<Ids>{{2, 3}}));

    e = t.update(Follows{});  // everyone goes their own way
    ASSERT_EQ(e.size(), 1U);
    EXPECT_EQ(e[0].kind, GroupEvent::Kind::broken);
    EXPECT_EQ(e[0].members, (Ids{2, 3}));
    EXPECT_TRUE(t.groups().empty());
}

TEST(Groups, TwoGroupsMergeAndChainsAreOneGroup) {
    GroupTracker t;
    t.update(Follows{{2, 1}, {4, 3}});
    EXPECT_EQ(t.groups(), (std::vector<Ids>{{1, 2}, {3, 4}}));
    const auto e = t.update(Follows{{2, 1}, {4, 3}, {3, 2}});  // a chain 4 → 3 → 2 → 1
    ASSERT_EQ(e.size(), 1U);
    EXPECT_EQ(e[0].kind, GroupEvent::Kind::formed);
    EXPECT_EQ(e[0].members, (Ids{1, 2, 3, 4}));
    EXPECT_EQ(e[0].ships, (Ids{3, 4})) << "the smaller old group joined the larger (ties: the first)";
}

TEST(Groups, AGroupSplitsInTwoWhileOneHalfIsJoined) {
    GroupTracker t;
    t.update(Follows{{2, 1}, {3, 2}, {4, 3}});
    ASSERT_EQ(t.groups(), (std::vector<Ids>{{1, 2, 3, 4}}));
    // 3 stops following 2 and 5 starts following 1: {1, 2, 5} and {3, 4}.
    const auto e = t.update(Follows{{2, 1}, {4, 3}, {5, 1}});
    ASSERT_EQ(e.size(), 2U);
    EXPECT_EQ(e[0].kind, GroupEvent::Kind::broken);
    EXPECT_EQ(e[0].members, (Ids{1, 2, 3, 4}));
    EXPECT_EQ(e[0].ships, (Ids{3, 4})) << "of two halves as large, the one with the first ship stayed";
    EXPECT_EQ(e[1].kind, GroupEvent::Kind::formed);
    EXPECT_EQ(e[1].members, (Ids{1, 2, 5}));
    EXPECT_EQ(e[1].ships, (Ids{5}));
    // {3, 4} was together before, inside the old group: no event of its own.
    EXPECT_EQ(t.groups(), (std::vector<Ids>{{1, 2, 5}, {3, 4}}));
    // Two ships that were in no group meet: both joined.
    const auto met = t.update(Follows{{2, 1}, {4, 3}, {5, 1}, {7, 6}});
    ASSERT_EQ(met.size(), 1U);
    EXPECT_EQ(met[0].members, (Ids{6, 7}));
    EXPECT_EQ(met[0].ships, (Ids{6, 7}));
}

namespace {

/// The groups of one frame from scratch (the oracle): connected ships by the follows, either way.
std::vector<Ids> partition(const Follows& follows) {
    std::map<std::uint32_t, std::uint32_t> parent;
    const auto find = [&parent](std::uint32_t x) {
        while (parent[x] != x) x = parent[x];
        return x;
    };
    for (const auto& [a, b] : follows) {
        parent.emplace(a, a);
        parent.emplace(b, b);
        parent[find(a)] = find(b);
    }
    std::map<std::uint32_t, Ids> by_root;
    for (const auto& [ship, unused] : parent) by_root[find(ship)].push_back(ship);
    std::vector<Ids> out;
    for (auto& [root, members] : by_root) {
        if (members.size() > 1) out.push_back(members);
    }
    std::sort(out.begin(), out.end());
    return out;
}

/// The groups of `of` that no group of `in` holds whole.
std::vector<Ids> not_held(const std::vector<Ids>& of, const std::vector<Ids>& in) {
    std::vector<Ids> out;
    for (const Ids& g : of) {
        const bool held = std::any_of(
            in.begin(), in.end(), [&g](const Ids& h) { return std::includes(h.begin(), h.end(), g.begin(), g.end()); });
        if (!held) out.push_back(g);
    }
    return out;
}

}  // namespace

TEST(Groups, EachFramesGroupsAndEventsAreThoseOfItsFollowsFromScratch) {
    // Random frames over 40 ships with ids far apart (as MMSIs are), most follows held from frame to
    // frame, some frames losing half of them or changing all; given shuffled, with repeats and ships
    // following themselves. The tracker finds again only the groups that changed follows touch.
    std::mt19937 rng(7);
    std::uniform_int_distribution<std::uint32_t> ship(0, 39);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const auto id = [](std::uint32_t i) { return 366000000U + 7919U * (i * 37U % 40U); };
    const auto draw = [&] { return std::pair(id(ship(rng)), id(ship(rng))); };
    Follows follows;
    for (int i = 0; i < 25; ++i) follows.push_back(draw());
    GroupTracker t;
    std::vector<Ids> before;
    std::size_t broken = 0, formed = 0;
    for (int frame = 0; frame < 400; ++frame) {
        const double kept = frame % 50 == 0 ? 0.0 : 0.92;
        for (auto& f : follows) {
            if (u(rng) > kept) f = draw();
        }
        if (frame % 13 == 0) follows.resize(follows.size() / 2 + 1);
        while (follows.size() < 25 && frame % 13 == 6) follows.push_back(draw());
        Follows given = follows;
        given.push_back(follows.front());
        std::shuffle(given.begin(), given.end(), rng);
        const std::vector<GroupEvent> events = t.update(given);

        const std::vector<Ids> now = partition(follows);
        ASSERT_EQ(t.groups(), now) << "frame " << frame;
        std::vector<Ids> broke, formed_now;
        std::size_t i = 0;
        for (; i < events.size() && events[i].kind == GroupEvent::Kind::broken; ++i) broke.push_back(events[i].members);
        for (; i < events.size() && events[i].kind == GroupEvent::Kind::formed; ++i)
            formed_now.push_back(events[i].members);
        ASSERT_EQ(i, events.size()) << "frame " << frame << ": the broken groups come first";
        EXPECT_EQ(broke, not_held(before, now)) << "frame " << frame;
        EXPECT_EQ(formed_now, not_held(now, before)) << "frame " << frame;
        for (const GroupEvent& e : events) {
            EXPECT_FALSE(e.ships.empty()) << "frame " << frame;
            EXPECT_TRUE(std::includes(e.members.begin(), e.members.end(), e.ships.begin(), e.ships.end()));
        }
        broken += broke.size();
        formed += formed_now.size();
        before = now;
    }
    EXPECT_GT(broken, 100U) << "the frames break groups up often";
    EXPECT_GT(formed, 100U);
    EXPECT_TRUE(t.update(Follows{}).size() == before.size() && t.groups().empty());
}
