#pragma once
// Group formation and break-up (an abnormal behaviour the plan recognizer watches): each frame the
// ships are joined into disjoint sets by the recognized "follow" intentions (actor follows target:
// one set), and compared with the sets of the frame before. A group forms when a ship joins a set it
// was not in the frame before (some member's set of companions grew); a group breaks up when a ship
// leaves one (some member's set of companions lost someone).

#include <cstdint>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

namespace navint::planner {

struct GroupEvent {
    enum class Kind { formed, broken };
    Kind kind = Kind::formed;
    std::vector<std::uint32_t> members;  // the group as it is now (formed) or was (broken), sorted
    std::vector<std::uint32_t> ships;    // who joined (formed) or left (broken), sorted
};

class GroupTracker {
public:
    /// One frame: `follows` holds (actor, target) for every pair recognized as "follow".
    std::vector<GroupEvent> update(std::span<const std::pair<std::uint32_t, std::uint32_t>> follows);
    /// The groups (two ships or more) of the latest frame, each sorted, ordered by their first member.
    const std::vector<std::vector<std::uint32_t>>& groups() const { return groups_; }

private:
    std::vector<std::vector<std::uint32_t>> groups_;
    std::unordered_map<std::uint32_t, std::size_t> groups_of_;  // each grouped ship's index in groups_
};

}  // namespace navint::planner
