#include "navint/planner/hiding.hpp"

#include "navint/visibility/visibility.hpp"

#include "point_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace navint::planner {

namespace {

Vec2 velocity(const Pose& p) { return heading_vector(p.heading_rad) * p.speed_mps; }

}  // namespace

HidingTracker::HidingTracker(HidingOptions options) : options_(options) {}

void HidingTracker::set_agents(std::span<const AgentSpec> agents) {
    specs_.clear();
    for (const AgentSpec& a : agents) specs_[a.id] = a;
}

bool HidingTracker::heading_into_cover(const Pose& vessel, std::uint32_t vessel_id, const Pose& ship,
                                       std::uint32_t ship_id, const Pose& cover, std::uint32_t cover_id) const {
    const auto spec = [this](std::uint32_t id) {
        const auto it = specs_.find(id);
        return it == specs_.end() ? nullptr : &it->second;
    };
    const Vec2 apart = cover.position - ship.position;
    const double gap = norm(apart);
    if (gap > options_.cover_range_m || gap == 0.0) return false;
    const Vec2 v_ship = velocity(ship), v_cover = velocity(cover), v_vessel = velocity(vessel);
    // Closing on or keeping with the cover: X's speed toward S, relative to S.
    if (dot(v_ship - v_cover, apart) / gap < -options_.drawing_away_mps) return false;
    // Keeping company with it: under way on about its course.
    if (cover.speed_mps < kLyingStillMps || ship.speed_mps < cover.speed_mps - options_.drawing_away_mps) return false;
    const double turn = std::abs(std::remainder(ship.heading_rad - cover.heading_rad, 2.0 * std::numbers::pi));
    if (turn > options_.course_match_deg * std::numbers::pi / 180.0) return false;
    // Cover it fits behind: taller, and long enough.
    const double eye = visibility::place_hull(spec(vessel_id), vessel_id, vessel.position, 0.0).height;
    const visibility::PlacedHull hider = visibility::place_hull(spec(ship_id), ship_id, ship.position, 0.0);
    const visibility::PlacedHull shield = visibility::place_hull(spec(cover_id), cover_id, cover.position, 0.0);
    if (shield.height <= hider.height || shield.half_length < options_.cover_length_ratio * hider.half_length)
        return false;
    // Its hull between the vessel and X, somewhere ahead on the courses held.
    for (double tau = options_.step_s; tau <= options_.horizon_s + 1e-9; tau += options_.step_s) {
        const visibility::PlacedHull hull =
            visibility::place_hull(spec(cover_id), cover_id, cover.position + v_cover * tau, cover.heading_rad);
        if (visibility::hull_blocks(hull, vessel.position + v_vessel * tau, eye, ship.position + v_ship * tau,
                                    hider.height))
            return true;
    }
    return false;
}

std::vector<HidingEvent> HidingTracker::update(double t, const std::map<std::uint32_t, Pose>& poses,
                                               std::span<const VesselView> views,
                                               const std::set<std::uint32_t>& vessels) {
    std::vector<HidingEvent> events;
    std::map<std::pair<std::uint32_t, std::uint32_t>, double> cover_since;
    std::set<std::pair<std::uint32_t, std::uint32_t>> in_sight_not_hiding;  // seen and not making for cover
    for (const VesselView& v : views) {
        const auto own = poses.find(v.observer);
        if (!vessels.count(v.observer) || own == poses.end()) continue;
        const Pose& n = own->second;
        // The ships it sees, with their poses: those that may hide, and (not naval: the vessels
        // share what they see) those that may give cover.
        std::vector<std::pair<std::uint32_t, const Pose*>> seen;
        for (const std::uint32_t id : v.visible) {
            const auto p = poses.find(id);
            if (p != poses.end() && id != v.observer) seen.emplace_back(id, &p->second);
        }
        // Cover is within cover_range_m: the candidates of each ship come from a grid.
        PointGrid grid(options_.cover_range_m);
        for (const auto& [id, pose] : seen) grid.add(pose->position);
        for (const auto& [x, xp] : seen) {
            std::uint32_t cover = 0;
            grid.near(xp->position, [&](std::size_t k) {
                const auto& [s, sp] = seen[k];
                const bool better = cover == 0 || s < cover;  // the same cover whatever the grid's order
                if (better && s != x && !vessels.count(s) && heading_into_cover(n, v.observer, *xp, x, *sp, s))
                    cover = s;
            });
            const std::pair key{v.observer, x};
            if (cover == 0) {
                in_sight_not_hiding.insert(key);
                continue;
            }
            if (hiding_.count(key)) continue;
            const auto before = cover_since_.find(key);
            const double since = before != cover_since_.end() ? before->second : t;
            if (t - since >= options_.hold_s) {
                hiding_.insert(key);
                events.push_back({true, x, v.observer, cover, HidingEvent::Why::into_cover});
            } else {
                cover_since[key] = since;
            }
        }
        for (const LostView& l : v.lost) {
            const std::pair key{v.observer, l.id};
            if (l.projection_in_view && hiding_.insert(key).second)
                events.push_back({true, l.id, v.observer, 0, HidingEvent::Why::projection_in_view});
        }
    }
    cover_since_ = std::move(cover_since);
    for (auto it = hiding_.begin(); it != hiding_.end();) {
        const auto [vessel, ship] = *it;
        const bool gone = !poses.count(ship) || !poses.count(vessel) || !vessels.count(vessel);
        if (gone || in_sight_not_hiding.count(*it)) {
            events.push_back({false, ship, vessel, 0, gone ? HidingEvent::Why::gone : HidingEvent::Why::seen});
            it = hiding_.erase(it);
        } else {
            ++it;
        }
    }
    return events;
}

}  // namespace navint::planner
