#pragma once
// Hiding, an abnormal behaviour the plan recognizer watches, judged from what each naval vessel
// knows: its view (the ships in sight; for those it lost, where they would be at their last speed
// and heading, and whether that point is in view) and the hulls of the ships it sees. Ship X hides
// from vessel N from the first frame that one of these holds:
// - the thesis's test: N has lost X and X's projected position is itself in view (so X should be
//   seen there, and is not);
// - into cover: N sees X and a ship S taller than X and at least `cover_length_ratio` times as
//   long (X fits in its shadow: a ship overtaking another of its size in a lane is no hider), not
//   a naval vessel (the vessels share what they see), within `cover_range_m` of X; X is not
//   drawing away from S and keeps company with it (under way
//   on a course within `course_match_deg` of S's, at least as fast as S less `drawing_away_mps`:
//   one cannot stay behind a ship one falls back from); and on the courses they hold (everyone's
//   speed and heading kept) S's hull comes between N and X within `horizon_s`. Held `hold_s`
//   without a break.
// It ends when N sees X and X is not making for cover, or when X or N is gone from the world.
// The thesis's test waits until the hider's projection has left its cover's shadow (Hide: 162 s
// into the label); into cover calls it while the hider makes for the shadow. A third test, a lost
// ship whose projected position stays behind a hull in sight for `hold_s`, was tried (2026-12-21)
// and left out: that is any ship occluded by another for a while. It started 78 hidings over the
// complex scenarios and the two benign ones, nearly all trawlers, tugs and ferries behind passing
// ships, and took the false alarms of `navint eval complex` from 16 to 74.

#include "navint/common/geometry.hpp"
#include "navint/common/scenario.hpp"
#include "navint/planner/evidence.hpp"

#include <cstdint>
#include <map>
#include <set>
#include <span>
#include <unordered_set>
#include <utility>
#include <vector>

namespace navint::planner {

/// A ship a naval vessel has lost, as its view gives it.
struct LostView {
    std::uint32_t id = 0;
    Vec2 projected;                   // its last position moved on at its last speed and heading
    bool projection_in_view = false;  // that point is in range and in line of sight
};

/// What a naval vessel saw this frame.
struct VesselView {
    std::uint32_t observer = 0;
    std::vector<std::uint32_t> visible;
    std::vector<LostView> lost;
};

struct HidingOptions {
    double horizon_s = 120.0;         // how far ahead the courses are followed into cover
    double step_s = 10.0;             // in steps of this much
    double cover_range_m = 2000.0;    // a ship farther than this from X is no cover for it
    double hold_s = 20.0;             // making for cover this long before it is called hiding
    double drawing_away_mps = 0.25;   // X opening from S faster than this is leaving its cover
    double cover_length_ratio = 2.0;  // cover at least this many times as long as X
    double course_match_deg = 30.0;   // to stay behind a ship under way one keeps its course: X's within this of S's
};

struct HidingEvent {
    enum class Why { projection_in_view, into_cover, seen, gone };
    bool started = true;
    std::uint32_t ship = 0;
    std::uint32_t vessel = 0;
    std::uint32_t cover = 0;  // the ship whose hull it makes for (into cover), else 0
    Why why = Why::projection_in_view;
};

class HidingTracker {
public:
    explicit HidingTracker(HidingOptions options = {});

    /// The ships' classes and dimensions (their hulls; unknown ships get a 20 × 5 m hull of the
    /// unknown class, as the views do).
    void set_agents(std::span<const AgentSpec> agents);

    /// One frame: every ship's pose, the views of the naval vessels `vessels` (views of other
    /// observers are ignored); the hidings that started or ended.
    std::vector<HidingEvent> update(double sim_time_s, const Poses& poses, std::span<const VesselView> views,
                                    const std::unordered_set<std::uint32_t>& vessels);

    /// (vessel, ship) for every ship hiding from a vessel now.
    const std::set<std::pair<std::uint32_t, std::uint32_t>>& hiding() const { return hiding_; }

    /// Whether, on the courses held, `cover`'s hull comes between `vessel` and `ship` within the
    /// horizon, with `ship` near `cover` and not drawing away from it (the into-cover test, on poses).
    bool heading_into_cover(const Pose& vessel, std::uint32_t vessel_id, const Pose& ship, std::uint32_t ship_id,
                            const Pose& cover, std::uint32_t cover_id) const;

private:
    const AgentSpec* spec(std::uint32_t id) const;  // nullptr: not listed

    HidingOptions options_;
    std::map<std::uint32_t, AgentSpec> specs_;
    std::set<std::pair<std::uint32_t, std::uint32_t>> hiding_;
    // (vessel, ship) → since when X has been making for cover without a break (not yet hiding).
    std::map<std::pair<std::uint32_t, std::uint32_t>, double> cover_since_;
};

}  // namespace navint::planner
