#include "navint/planner/hiding.hpp"

#include "navint/visibility/visibility.hpp"

#include "point_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace navint::planner {

namespace {

/// A ship as the hiding test needs it: where it is and goes, and its hull there (heading's sine
/// and cosine once per frame, not once per pair and step).
struct Mover {
    std::uint32_t id = 0;
    Vec2 velocity;
    double heading_rad = 0.0;
    double speed_mps = 0.0;
    visibility::PlacedHull hull;  // its height is the ship's eye and top
    bool naval = false;           // one of the naval vessels: no cover from another
};

Mover mover(std::uint32_t id, const Pose& p, const AgentSpec* spec) {
    return {id, heading_vector(p.heading_rad) * p.speed_mps, p.heading_rad, p.speed_mps,
            visibility::place_hull(spec, id, p.position, p.heading_rad)};
}

Vec2 centre(const visibility::PlacedHull& h) { return {h.x, h.y}; }

/// The into-cover test (hiding.hpp) of ship x behind cover s as vessel n sees them.
bool into_cover(const HidingOptions& o, const Mover& n, const Mover& x, const Mover& s) {
    const Vec2 apart = centre(s.hull) - centre(x.hull);
    const double gap = norm(apart);
    if (gap > o.cover_range_m || gap == 0.0) return false;
    // Cover it fits behind: taller, and long enough.
    if (s.hull.height <= x.hull.height || s.hull.half_length < o.cover_length_ratio * x.hull.half_length) return false;
    // Closing on or keeping with the cover: X's speed toward S, relative to S.
    if (dot(x.velocity - s.velocity, apart) / gap < -o.drawing_away_mps) return false;
    // Keeping company with it: under way on about its course.
    if (s.speed_mps < kLyingStillMps || x.speed_mps < s.speed_mps - o.drawing_away_mps) return false;
    const double turn = std::abs(std::remainder(x.heading_rad - s.heading_rad, 2.0 * std::numbers::pi));
    if (turn > o.course_match_deg * std::numbers::pi / 180.0) return false;
    // Its hull between the vessel and X, somewhere ahead on the courses held.
    for (double tau = o.step_s; tau <= o.horizon_s + 1e-9; tau += o.step_s) {
        visibility::PlacedHull hull = s.hull;
        hull.x += s.velocity.x_m * tau;
        hull.y += s.velocity.y_m * tau;
        if (visibility::hull_blocks(hull, centre(n.hull) + n.velocity * tau, n.hull.height,
                                    centre(x.hull) + x.velocity * tau, x.hull.height))
            return true;
    }
    return false;
}

}  // namespace

HidingTracker::HidingTracker(HidingOptions options) : options_(options) {}

void HidingTracker::set_agents(std::span<const AgentSpec> agents) {
    specs_.clear();
    for (const AgentSpec& a : agents) specs_[a.id] = a;
}

const AgentSpec* HidingTracker::spec(std::uint32_t id) const {
    const auto it = specs_.find(id);
    return it == specs_.end() ? nullptr : &it->second;
}

bool HidingTracker::heading_into_cover(const Pose& vessel, std::uint32_t vessel_id, const Pose& ship,
                                       std::uint32_t ship_id, const Pose& cover, std::uint32_t cover_id) const {
    return into_cover(options_, mover(vessel_id, vessel, spec(vessel_id)), mover(ship_id, ship, spec(ship_id)),
                      mover(cover_id, cover, spec(cover_id)));
}

std::vector<HidingEvent> HidingTracker::update(double t, const Poses& poses, std::span<const VesselView> views,
                                               const std::unordered_set<std::uint32_t>& vessels) {
    std::vector<HidingEvent> events;
    std::unordered_map<std::uint32_t, Mover> movers;  // the ships some vessel sees, made once a frame
    const auto mover_of = [&](std::uint32_t id, const Pose& p) -> const Mover& {
        const auto [it, fresh] = movers.try_emplace(id);
        if (fresh) {
            it->second = mover(id, p, spec(id));
            it->second.naval = vessels.count(id) != 0;
        }
        return it->second;
    };
    std::map<std::pair<std::uint32_t, std::uint32_t>, double> cover_since;
    // Hiding, seen and not making for cover: it ends.
    std::set<std::pair<std::uint32_t, std::uint32_t>> in_sight_not_hiding;
    for (const VesselView& v : views) {
        const auto own = poses.find(v.observer);
        if (!vessels.count(v.observer) || own == poses.end()) continue;
        const Mover& n = mover_of(v.observer, own->second);
        // The ships it sees: those that may hide, and (not naval: the vessels share what they see)
        // those that may give cover.
        std::vector<const Mover*> seen;
        for (const std::uint32_t id : v.visible) {
            const auto p = poses.find(id);
            if (p != poses.end() && id != v.observer) seen.push_back(&mover_of(id, p->second));
        }
        // Cover is within cover_range_m: the candidates of each ship come from a grid.
        // Only ships under way that are no naval vessel can give cover.
        std::vector<const Mover*> covers;
        for (const Mover* m : seen) {
            if (!m->naval && m->speed_mps >= kLyingStillMps) covers.push_back(m);
        }
        PointGrid grid(options_.cover_range_m);
        for (const Mover* m : covers) grid.add(centre(m->hull));
        for (const Mover* xm : seen) {
            const std::uint32_t x = xm->id;
            std::uint32_t cover = 0;
            grid.near(centre(xm->hull), [&](std::size_t k) {
                const Mover& sm = *covers[k];
                const bool better = cover == 0 || sm.id < cover;  // the same cover whatever the grid's order
                if (better && sm.id != x && into_cover(options_, n, *xm, sm)) cover = sm.id;
            });
            const std::pair key{v.observer, x};
            if (cover == 0) {
                if (!hiding_.empty() && hiding_.count(key)) in_sight_not_hiding.insert(key);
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
