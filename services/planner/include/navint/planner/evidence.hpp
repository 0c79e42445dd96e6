#pragma once
// What feeds a network instance's origin nodes each frame: for one target vessel, the distinct ships
// showing each kind of evidence toward it — a low-level intention recognized this frame (optionally
// only from where the network asks: ahead, abeam or astern of the vessel), or an abnormal behaviour
// (hiding from it, a group forming or breaking up near it, a law violation against it).

#include "navint/common/geometry.hpp"
#include "navint/common/intention.hpp"
#include "navint/planner/activation.hpp"

#include <cstdint>
#include <iterator>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace navint::planner {

/// A low-level intention recognized this frame.
struct Recognized {
    std::uint32_t actor = 0;
    std::uint32_t target = 0;
    Intention intention = Intention::approach;
    int held_steps = 1;  // recognition frames in a row it has been recognized, this one included
};

/// An abnormal behaviour this frame (`kind` one of abnormal_behaviours(), or a literal: a view,
/// not a copy, as there are tens of thousands a step at thousands of ships).
struct Abnormal {
    std::string_view kind;
    std::uint32_t actor = 0;
    std::uint32_t target = 0;  // the vessel it concerns
};

struct Pose {
    Vec2 position;
    double heading_rad = 0.0;
    double speed_mps = 1.0;  // unknown: taken as under way
};
/// Every ship's pose by id (looked up, never walked: a frame builds one of tens of thousands).
using Poses = std::unordered_map<std::uint32_t, Pose>;

/// A frame's poses from its ships (a planner service's input), kept from frame to frame: where a
/// frame's ships are the last frame's in the same order, as a simulator's are, their poses are
/// written over the last frame's, so no map is built and freed every frame (at 16,000 ships
/// 0.35 ms against 0.03 on the development machine; on an H200's host the planner's inputs went
/// from 3.6 to 1.6 ms a frame). Else built anew. The poses are the same either way: every ship of
/// the frame, each at its last entry.
class PoseBook {
public:
    /// The poses of `ships` (a range), `id(ship)` and `pose(ship)` of each. Give them back with
    /// keep() after the frame, unchanged in their ships, for the next frame to write over.
    template <class Ships, class IdOf, class PoseOf>
    Poses write(const Ships& ships, IdOf id, PoseOf pose) {
        bool same = kept_ && ids_.size() == static_cast<std::size_t>(std::size(ships));
        std::size_t i = 0;
        for (auto it = std::begin(ships); same && it != std::end(ships); ++it) same = ids_[i++] == id(*it);
        if (!same) {
            poses_.clear();
            ids_.clear();
            for (const auto& ship : ships) ids_.push_back(id(ship));
        }
        for (const auto& ship : ships) poses_[id(ship)] = pose(ship);
        kept_ = false;
        return std::move(poses_);
    }
    void keep(Poses poses) {
        poses_ = std::move(poses);
        kept_ = true;
    }

private:
    Poses poses_;
    std::vector<std::uint32_t> ids_;  // the ships of the last write, in its order
    bool kept_ = false;               // poses_ is the last write's, given back
};

/// Below this speed a vessel is lying still (moored, anchored, hove to): a ship heading for it
/// approaches it, it cannot be intercepted — one intercepts something that moves. An intercept
/// recognized toward it counts as an approach.
inline constexpr double kLyingStillMps = 0.5;

/// Where `actor` is seen from `target`: ahead or astern within 45° of the bow or the stern, else abeam.
Aspect aspect_of(const Pose& target, const Pose& actor);

/// The origin inputs (one per node, 0 for nodes without an input) of `spec` instantiated for `target`.
/// Ships without a pose count for Aspect::any only. `actors`, when given, receives per node the ships
/// that showed its evidence (sorted; also where fewer than min_actors did).
std::vector<double> origin_inputs(const NetworkSpec& spec, std::uint32_t target, std::span<const Recognized> recognized,
                                  std::span<const Abnormal> abnormal, const Poses& poses,
                                  std::vector<std::vector<std::uint32_t>>* actors = nullptr);

}  // namespace navint::planner
