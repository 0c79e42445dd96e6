#include "navint/planner/groups.hpp"

#include <algorithm>
#include <unordered_map>

namespace navint::planner {

namespace {

/// Disjoint sets over arbitrary ids (union by size, path halving).
class DisjointSets {
public:
    explicit DisjointSets(std::size_t expected) {
        index_.reserve(expected);
        parent_.reserve(expected);
        size_.reserve(expected);
        ids_.reserve(expected);
    }
    std::size_t index(std::uint32_t id) {
        const auto [it, inserted] = index_.emplace(id, parent_.size());
        if (inserted) {
            parent_.push_back(parent_.size());
            size_.push_back(1);
            ids_.push_back(id);
        }
        return it->second;
    }
    std::size_t find(std::size_t x) {
        while (parent_[x] != x) {
            parent_[x] = parent_[parent_[x]];
            x = parent_[x];
        }
        return x;
    }
    void unite(std::size_t a, std::size_t b) {
        a = find(a);
        b = find(b);
        if (a == b) return;
        if (size_[a] < size_[b]) std::swap(a, b);
        parent_[b] = a;
        size_[a] += size_[b];
    }
    /// The sets of two or more, each sorted, ordered by first member.
    std::vector<std::vector<std::uint32_t>> sets() {
        std::vector<std::vector<std::uint32_t>> by_root(parent_.size());
        for (std::size_t i = 0; i < parent_.size(); ++i) by_root[find(i)].push_back(ids_[i]);
        std::vector<std::vector<std::uint32_t>> out;
        for (auto& members : by_root) {
            if (members.size() < 2) continue;
            std::sort(members.begin(), members.end());
            out.push_back(std::move(members));
        }
        std::sort(out.begin(), out.end());
        return out;
    }

private:
    std::unordered_map<std::uint32_t, std::size_t> index_;
    std::vector<std::size_t> parent_, size_;
    std::vector<std::uint32_t> ids_;
};

/// Each ship's group (index into groups), for the ships in one (looked up, never walked).
using Membership = std::unordered_map<std::uint32_t, std::size_t>;
Membership membership(const std::vector<std::vector<std::uint32_t>>& groups) {
    Membership out;
    std::size_t ships = 0;
    for (const auto& g : groups) ships += g.size();
    out.reserve(ships);
    for (std::size_t g = 0; g < groups.size(); ++g) {
        for (std::uint32_t s : groups[g]) out.emplace(s, g);
    }
    return out;
}

/// Whether all of `group` is in one group of `other_groups` (via `other_of`). Either all of it is
/// or none of its members' groups holds it all (its members are in two or more, or one is in none),
/// so its first member's group is the only one to test.
bool together_in(const std::vector<std::uint32_t>& group, const std::vector<std::vector<std::uint32_t>>& other_groups,
                 const Membership& other_of) {
    const auto it = other_of.find(group.front());
    if (it == other_of.end()) return false;
    const auto& other = other_groups[it->second];
    return std::includes(other.begin(), other.end(), group.begin(), group.end());
}

/// The ships of `group` (sorted) outside its largest part, the parts being the members' groups in
/// `other_of` (a member in none is a part of its own); of parts as large, the one of the lowest
/// group is the largest, a member in none coming after every group. With `all_if_single`, every
/// member where the largest part is one ship.
std::vector<std::uint32_t> outside_largest_part(const std::vector<std::uint32_t>& group, const Membership& other_of,
                                                bool all_if_single) {
    std::vector<std::pair<std::size_t, std::uint32_t>> keyed;  // (part, ship), sorted
    keyed.reserve(group.size());
    for (const std::uint32_t s : group) {
        const auto it = other_of.find(s);
        keyed.emplace_back(it == other_of.end() ? SIZE_MAX - s : it->second, s);
    }
    std::sort(keyed.begin(), keyed.end());
    std::size_t best = keyed.front().first, best_size = 0;
    for (std::size_t i = 0; i < keyed.size();) {
        std::size_t j = i;
        while (j < keyed.size() && keyed[j].first == keyed[i].first) ++j;
        if (j - i > best_size) best = keyed[i].first, best_size = j - i;
        i = j;
    }
    std::vector<std::uint32_t> out;
    for (const auto& [part, ship] : keyed) {
        if (part != best || (all_if_single && best_size == 1)) out.push_back(ship);
    }
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

std::vector<GroupEvent> GroupTracker::update(std::span<const std::pair<std::uint32_t, std::uint32_t>> follows) {
    DisjointSets sets(2 * follows.size());
    for (const auto& [actor, target] : follows) sets.unite(sets.index(actor), sets.index(target));
    std::vector<std::vector<std::uint32_t>> now = sets.sets();
    Membership now_of = membership(now);
    std::vector<GroupEvent> events;
    // Broken: a group of the frame before whose members are no longer all together; those who left
    // are the ones no longer with the largest remaining part of it.
    for (const auto& g : groups_) {
        if (together_in(g, now, now_of)) continue;
        events.push_back({GroupEvent::Kind::broken, g, outside_largest_part(g, now_of, false)});
    }
    // Formed: a group of this frame that its members were not all in, together, the frame before;
    // those who joined are the ones not in the largest part that was together before (all of them
    // where none was).
    for (const auto& g : now) {
        if (together_in(g, groups_, groups_of_)) continue;
        events.push_back({GroupEvent::Kind::formed, g, outside_largest_part(g, groups_of_, true)});
    }
    groups_ = std::move(now);
    groups_of_ = std::move(now_of);
    return events;
}

}  // namespace navint::planner
