#include "navint/planner/groups.hpp"

#include <algorithm>
#include <iterator>

namespace navint::planner {

namespace {

using Follow = std::pair<std::uint32_t, std::uint32_t>;
using Keyed = std::vector<std::pair<std::size_t, std::uint32_t>>;  // (part, ship) per member of a group

/// The ships of a group outside its largest part, each member keyed by its part: its group's first
/// member, or a key after every group's for a member in none (a part of its own, `alone`). Of parts
/// as large, the one of the lowest key is the largest. With `all_if_single`, every member where the
/// largest part is one ship.
std::vector<std::uint32_t> outside_largest_part(Keyed keyed, bool all_if_single) {
    std::sort(keyed.begin(), keyed.end());
    std::size_t best = keyed.front().first, best_size = 0;
    for (std::size_t i = 0; i < keyed.size();) {
        std::size_t j = i;
        while (j < keyed.size() && keyed[j].first == keyed[i].first) ++j;
        if (j - i > best_size) best = keyed[i].first, best_size = j - i;
        i = j;
    }
    std::vector<std::uint32_t> out;
    for (const auto& [key, ship] : keyed) {
        if (key != best || (all_if_single && best_size == 1)) out.push_back(ship);
    }
    std::sort(out.begin(), out.end());
    return out;
}

/// The part key of a ship in no group: after every group's first member (a ship id), and its own.
std::size_t alone(std::uint32_t ship) { return SIZE_MAX - ship; }

void drop_one(std::vector<std::uint32_t>& v, std::uint32_t x) {
    const auto it = std::find(v.begin(), v.end(), x);
    if (it == v.end()) return;
    *it = v.back();
    v.pop_back();
}

}  // namespace

std::uint32_t GroupTracker::slot(std::uint32_t id) {
    const auto [it, inserted] = slot_of_.emplace(id, 0);
    if (!inserted) return it->second;
    if (free_ships_.empty()) {
        it->second = static_cast<std::uint32_t>(ships_.size());
        ships_.emplace_back();
    } else {
        it->second = free_ships_.back();
        free_ships_.pop_back();
    }
    Ship& s = ships_[it->second];
    s.id = id;
    s.group = none;
    return it->second;
}

std::vector<GroupEvent> GroupTracker::update(std::span<const std::pair<std::uint32_t, std::uint32_t>> follows) {
    std::vector<Follow> now;
    now.reserve(follows.size());
    for (const Follow& f : follows) {
        if (f.first != f.second) now.push_back(f);
    }
    if (!std::is_sorted(now.begin(), now.end())) std::sort(now.begin(), now.end());  // the planner's are
    now.erase(std::unique(now.begin(), now.end()), now.end());
    std::vector<Follow> begun, ended;
    std::set_difference(now.begin(), now.end(), follows_.begin(), follows_.end(), std::back_inserter(begun));
    std::set_difference(follows_.begin(), follows_.end(), now.begin(), now.end(), std::back_inserter(ended));
    follows_ = std::move(now);
    if (begun.empty() && ended.empty()) return {};
    ++frame_;

    // The ships at either end of a follow begun or ended: the walk starts from them. Any other group
    // has the follows it had, so it is the same set; and the walk reaches every member of a group
    // they were in (where it split, each part holds an end of a follow that ended).
    std::vector<std::uint32_t> starts;  // slots
    for (const auto& [a, b] : ended) {
        const std::uint32_t x = slot_of_.at(a), y = slot_of_.at(b);
        drop_one(ships_[x].companions, y);
        drop_one(ships_[y].companions, x);
        starts.insert(starts.end(), {x, y});
    }
    for (const auto& [a, b] : begun) {
        const std::uint32_t x = slot(a), y = slot(b);
        ships_[x].companions.push_back(y);
        ships_[y].companions.push_back(x);
        starts.insert(starts.end(), {x, y});
    }
    std::vector<std::size_t> touched;  // the slots of the groups of the frame before that may have changed
    for (const std::uint32_t s : starts) {
        const std::size_t g = ships_[s].group;
        if (g == none || touched_in_[g] == frame_) continue;
        touched_in_[g] = frame_;
        touched.push_back(g);
    }

    // Their groups now: the ships reached from each start over the follows, once.
    const auto by_id = [this](std::uint32_t x, std::uint32_t y) { return ships_[x].id < ships_[y].id; };
    std::vector<std::vector<std::uint32_t>> found;  // slots, by ship id
    std::vector<std::uint32_t> stack;
    for (const std::uint32_t s : starts) {
        if (ships_[s].seen == frame_) continue;
        ships_[s].seen = frame_;
        ships_[s].found = none;
        if (ships_[s].companions.empty()) continue;  // in no group now
        std::vector<std::uint32_t> members{s};
        stack.assign(1, s);
        while (!stack.empty()) {
            const std::uint32_t x = stack.back();
            stack.pop_back();
            for (const std::uint32_t c : ships_[x].companions) {
                if (ships_[c].seen == frame_) continue;
                ships_[c].seen = frame_;
                members.push_back(c);
                stack.push_back(c);
            }
        }
        std::sort(members.begin(), members.end(), by_id);
        for (const std::uint32_t m : members) ships_[m].found = found.size();
        found.push_back(std::move(members));
    }

    const auto ids = [this](const std::vector<std::uint32_t>& slots) {
        std::vector<std::uint32_t> out(slots.size());
        std::transform(slots.begin(), slots.end(), out.begin(), [this](std::uint32_t s) { return ships_[s].id; });
        return out;
    };
    // A group's members keyed by their parts, `part` being a ship's slot in `groups`; none where all
    // of it is in one of them.
    const auto split = [this](const std::vector<std::uint32_t>& members, std::size_t Ship::*part,
                              const std::vector<std::vector<std::uint32_t>>& groups) {
        const std::size_t first = ships_[members.front()].*part;
        const bool together = first != none && std::all_of(members.begin(), members.end(),
                                                           [&](std::uint32_t m) { return ships_[m].*part == first; });
        Keyed keyed;
        if (together) return keyed;
        keyed.reserve(members.size());
        for (const std::uint32_t m : members) {
            const Ship& s = ships_[m];
            const std::size_t g = s.*part;
            keyed.emplace_back(g == none ? alone(s.id) : std::size_t{ships_[groups[g].front()].id}, s.id);
        }
        return keyed;
    };
    std::vector<GroupEvent> events;
    // Broken: a group of the frame before whose members are no longer all together; those who left
    // are the ones no longer with the largest remaining part of it. In the groups' order (by first
    // member), as the formed ones.
    std::sort(touched.begin(), touched.end(), [this](std::size_t x, std::size_t y) {
        return ships_[groups_[x].front()].id < ships_[groups_[y].front()].id;
    });
    for (const std::size_t g : touched) {
        Keyed parts = split(groups_[g], &Ship::found, found);
        if (!parts.empty()) {
            events.push_back(
                {GroupEvent::Kind::broken, ids(groups_[g]), outside_largest_part(std::move(parts), false)});
        }
    }
    // Formed: a group of this frame that its members were not all in, together, the frame before;
    // those who joined are the ones not in the largest part that was together before (all of them
    // where none was).
    std::vector<std::size_t> order(found.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t x, std::size_t y) { return ships_[found[x].front()].id < ships_[found[y].front()].id; });
    for (const std::size_t i : order) {
        Keyed parts = split(found[i], &Ship::group, groups_);
        if (!parts.empty()) {
            events.push_back({GroupEvent::Kind::formed, ids(found[i]), outside_largest_part(std::move(parts), true)});
        }
    }

    // This frame's groups in place of the touched ones; a ship in no follow now gives its slot back.
    for (const std::size_t g : touched) {
        groups_[g].clear();
        free_groups_.push_back(g);
    }
    for (const std::uint32_t s : starts) {
        Ship& ship = ships_[s];
        if (!ship.companions.empty()) continue;
        const auto it = slot_of_.find(ship.id);
        if (it == slot_of_.end() || it->second != s) continue;  // given back already (a start twice)
        slot_of_.erase(it);
        ship.group = none;
        free_ships_.push_back(s);
    }
    for (std::vector<std::uint32_t>& members : found) {
        std::size_t g = groups_.size();
        if (free_groups_.empty()) {
            groups_.emplace_back();
            touched_in_.push_back(0);
        } else {
            g = free_groups_.back();
            free_groups_.pop_back();
        }
        for (const std::uint32_t m : members) ships_[m].group = g;
        groups_[g] = std::move(members);
    }
    return events;
}

std::vector<std::vector<std::uint32_t>> GroupTracker::groups() const {
    std::vector<std::vector<std::uint32_t>> out;
    for (const auto& g : groups_) {
        if (g.empty()) continue;
        std::vector<std::uint32_t>& ids = out.emplace_back(g.size());
        std::transform(g.begin(), g.end(), ids.begin(), [this](std::uint32_t s) { return ships_[s].id; });
    }
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace navint::planner
