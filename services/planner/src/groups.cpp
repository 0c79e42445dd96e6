#include "navint/planner/groups.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <unordered_map>

namespace navint::planner {

namespace {

/// Disjoint sets over arbitrary ids (union by size, path halving).
class DisjointSets {
public:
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
    for (std::size_t g = 0; g < groups.size(); ++g) {
        for (std::uint32_t s : groups[g]) out[s] = g;
    }
    return out;
}

/// Whether every member of `group` is in `other` (sorted).
bool within(const std::vector<std::uint32_t>& group, const std::vector<std::uint32_t>& other) {
    return std::includes(other.begin(), other.end(), group.begin(), group.end());
}

/// The ships of `group` whose group in `other_groups` (via `other_of`) does not hold all of `group`
/// (each other group tested once: a group of thousands would otherwise be tested per member).
std::vector<std::uint32_t> changed(const std::vector<std::uint32_t>& group,
                                   const std::vector<std::vector<std::uint32_t>>& other_groups,
                                   const Membership& other_of) {
    std::vector<std::uint32_t> out;
    std::map<std::size_t, bool> holds;  // other group → whether it holds all of `group`
    for (std::uint32_t s : group) {
        const auto it = other_of.find(s);
        if (it == other_of.end()) {
            out.push_back(s);
            continue;
        }
        const auto [h, fresh] = holds.try_emplace(it->second, false);
        if (fresh) h->second = within(group, other_groups[it->second]);
        if (!h->second) out.push_back(s);
    }
    return out;
}

}  // namespace

std::vector<GroupEvent> GroupTracker::update(std::span<const std::pair<std::uint32_t, std::uint32_t>> follows) {
    DisjointSets sets;
    for (const auto& [actor, target] : follows) sets.unite(sets.index(actor), sets.index(target));
    std::vector<std::vector<std::uint32_t>> now = sets.sets();
    const auto now_of = membership(now);
    const auto before_of = membership(groups_);
    std::vector<GroupEvent> events;
    // Broken: a group of the frame before whose members are no longer all together.
    for (const auto& g : groups_) {
        auto left = changed(g, now, now_of);
        if (left.empty()) continue;
        // The ones that left are those no longer with the largest remaining part of the group.
        std::map<std::size_t, std::vector<std::uint32_t>> parts;
        for (std::uint32_t s : g) {
            const auto it = now_of.find(s);
            parts[it == now_of.end() ? SIZE_MAX - s : it->second].push_back(s);
        }
        const auto biggest = std::max_element(
            parts.begin(), parts.end(), [](const auto& a, const auto& b) { return a.second.size() < b.second.size(); });
        std::vector<std::uint32_t> leavers;
        for (const auto& [key, members] : parts) {
            if (key != biggest->first) leavers.insert(leavers.end(), members.begin(), members.end());
        }
        std::sort(leavers.begin(), leavers.end());
        events.push_back({GroupEvent::Kind::broken, g, leavers});
    }
    // Formed: a group of this frame that some member was not in, whole, the frame before.
    for (const auto& g : now) {
        if (changed(g, groups_, before_of).empty()) continue;
        std::vector<std::uint32_t> joiners;
        // The ones that joined: those not in the previous group of the group's largest old part.
        std::map<std::size_t, std::vector<std::uint32_t>> parts;
        for (std::uint32_t s : g) {
            const auto it = before_of.find(s);
            parts[it == before_of.end() ? SIZE_MAX - s : it->second].push_back(s);
        }
        const auto biggest = std::max_element(parts.begin(), parts.end(), [](const auto& a, const auto& b) {
            return a.second.size() < b.second.size() || (a.second.size() == b.second.size() && a.first > b.first);
        });
        for (const auto& [key, members] : parts) {
            if (key != biggest->first || biggest->second.size() == 1)
                joiners.insert(joiners.end(), members.begin(), members.end());
        }
        std::sort(joiners.begin(), joiners.end());
        events.push_back({GroupEvent::Kind::formed, g, joiners});
    }
    groups_ = std::move(now);
    return events;
}

}  // namespace navint::planner
