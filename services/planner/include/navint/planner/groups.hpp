#pragma once
// Group formation and break-up (an abnormal behaviour the plan recognizer watches): each frame the
// ships are joined into disjoint sets by the recognized "follow" intentions (actor follows target:
// one set), and compared with the sets of the frame before. A group forms when a ship joins a set it
// was not in the frame before (some member's set of companions grew); a group breaks up when a ship
// leaves one (some member's set of companions lost someone).
//
// Incremental: a frame's follows are compared with the frame before's, and only the groups that a
// follow begun or ended touches are found again (a walk over the follows from the ships at either
// end of those); every other group is the same set as before, so it is no event. A recognizer's
// follows mostly hold from frame to frame, so a frame costs about its sorted follows plus the
// groups that changed.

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
    /// One frame: `follows` holds (actor, target) for every pair recognized as "follow" (in any
    /// order; repeats and a ship following itself change nothing).
    std::vector<GroupEvent> update(std::span<const std::pair<std::uint32_t, std::uint32_t>> follows);
    /// The groups (two ships or more) of the latest frame, each sorted, ordered by their first member.
    std::vector<std::vector<std::uint32_t>> groups() const;

private:
    static constexpr std::size_t none = SIZE_MAX;
    /// A ship in a follow of the latest frame (so in a group of two or more), in a slot of ships_.
    struct Ship {
        std::uint32_t id = 0;
        std::vector<std::uint32_t> companions;  // the slot of the other end of each of its follows, either way
        std::size_t group = none;               // its slot in groups_
        std::size_t found = none;               // scratch of update: its group found this frame
        std::uint64_t seen = 0;                 // scratch of update: the frame whose walk reached it
    };
    std::uint32_t slot(std::uint32_t id);                           // the ship's slot, a new one where it has none
    std::vector<std::pair<std::uint32_t, std::uint32_t>> follows_;  // the latest frame's, sorted, unique
    std::unordered_map<std::uint32_t, std::uint32_t> slot_of_;      // ship id to its slot in ships_
    std::vector<Ship> ships_;
    std::vector<std::uint32_t> free_ships_;           // the slots of ships_ in no follow
    std::vector<std::vector<std::uint32_t>> groups_;  // slots: a group's ships' slots by ship id, or empty (free)
    std::vector<std::uint64_t> touched_in_;           // per slot of groups_: the last frame a changed follow touched it
    std::vector<std::size_t> free_groups_;            // the empty slots of groups_
    std::uint64_t frame_ = 0;
};

}  // namespace navint::planner
