#pragma once
// Each ship's local view of the world (no DDS): which ships it sees, and for ships it has lost, where
// they would be had they kept their last speed and heading, and whether that point is itself in view
// (the thesis's hiding test: the projected position is visible, the ship is not).
//
// Line of sight runs from the observer's eye (its class's height) to the top of the other ship.
// Land masses are walls along their coastlines, higher than any sightline, in a Bullet collision
// world (one static object per land mass, so its broadphase skips the islands a sightline passes far
// from). Other ships are boxes of length × beam × their class's height, found through a uniform grid
// of hulls along the sightline (Amanatides–Woo traversal) and tested exactly in 2.5D: the sightline
// crosses the hull's footprint over some stretch, and is blocked when it is lower than the hull
// anywhere on it — what a ray test against the 3D box gives, without its iterative convex cast. So a
// small boat hides behind a container ship but not the other way round. Eye and top are the same
// height per class, so a sightline is the same both ways and is tested once per unordered pair; a
// grid of cells as large as the longest sensor range prunes pairs by range first: the cost grows
// with the pairs in range, not with all pairs.

#include "navint/common/geometry.hpp"
#include "navint/common/scenario.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace navint::visibility {

/// Height (eye and top) and sensor range of a class of ship.
struct SightClass {
    double height_m = 10.0;
    double range_m = 6000.0;
};

/// Per class: navy 25 m / 12 km, merchant 35 m / 8 km, tanker and passenger 30 m / 8 km, tug 8 m /
/// 6 km, fishing 6 m / 6 km, pleasure 4 m / 4 km, small boat 2 m / 4 km, unknown 10 m / 6 km.
SightClass default_sight(AgentClass c);

struct VisibilityOptions {
    double lost_timeout_s = 120.0;  // a lost contact is forgotten after this long unseen
    unsigned threads = 0;           // observers' views computed on this many threads (0: one per core)
};

/// A ship's hull where it is this frame: its footprint (centre, unit vector along the keel, half
/// length and half beam) and its height (its class's).
struct PlacedHull {
    std::uint32_t id = 0;
    double x = 0.0, y = 0.0;    // centre
    double fx = 0.0, fy = 1.0;  // unit vector along the keel (the heading)
    double half_length = 0.0, half_beam = 0.0, height = 0.0;
};

/// The hull of a ship of `spec` (nullptr: the unknown class, 20 × 5 m) at `position`, heading
/// `heading_rad`, as the views place it.
PlacedHull place_hull(const AgentSpec* spec, std::uint32_t id, Vec2 position, double heading_rad);

/// Whether the hull stands above the sightline from (a, height ha) to (b, height hb) anywhere over
/// its footprint: the views' 2.5D test of one hull (land and the other hulls aside).
bool hull_blocks(const PlacedHull& hull, Vec2 a, double ha, Vec2 b, double hb);

struct ShipState {
    std::uint32_t id = 0;
    Vec2 position;
    double heading_rad = 0.0;
    double speed_mps = 0.0;
};

struct Contact {
    std::uint32_t id = 0;
    Vec2 position;
    double heading_rad = 0.0;
    double speed_mps = 0.0;
    double range_m = 0.0;
};

struct LostContact {
    std::uint32_t id = 0;
    Vec2 projected;  // last position moved on by the last speed and heading
    double heading_rad = 0.0;
    double speed_mps = 0.0;
    double last_seen_s = 0.0;
    bool projection_in_view = false;  // the projected point is in range and in line of sight
};

struct ObserverView {
    std::uint32_t observer = 0;
    std::vector<Contact> visible;   // by id
    std::vector<LostContact> lost;  // by id
};

class Visibility {
public:
    /// The agents' classes and dimensions; ships not listed get the unknown class and a 20 × 5 m hull.
    Visibility(std::span<const LandMass> land, std::span<const AgentSpec> agents, VisibilityOptions options = {});
    ~Visibility();
    Visibility(const Visibility&) = delete;
    Visibility& operator=(const Visibility&) = delete;

    /// Computes every observer's view for one frame (ships may appear and vanish between frames).
    void update(double sim_time_s, std::span<const ShipState> ships);

    /// One view per ship of the latest update, in the order of `ships`.
    const std::vector<ObserverView>& views() const;
    /// The view of one observer (nullptr if unknown).
    const ObserverView* view(std::uint32_t observer) const;
    /// Whether `observer` sees `target` in the latest update.
    bool sees(std::uint32_t observer, std::uint32_t target) const;

    /// Sightline tests of the latest update (pairs within range that needed a ray).
    std::size_t pairs_tested() const;
    std::size_t land_polygons() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace navint::visibility
