// Group formation and break-up from recognized "follow" intentions (disjoint sets per frame).

#include "navint/planner/groups.hpp"

#include <gtest/gtest.h>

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
