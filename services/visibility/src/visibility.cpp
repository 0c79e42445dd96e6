#include "navint/visibility/visibility.hpp"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <span>
#include <thread>
#include <unordered_map>

namespace navint::visibility {

SightClass default_sight(AgentClass c) {
    switch (c) {
        case AgentClass::navy:
            return {25.0, 12000.0};
        case AgentClass::merchant:
            return {35.0, 8000.0};
        case AgentClass::tanker:
        case AgentClass::passenger:
            return {30.0, 8000.0};
        case AgentClass::tug:
            return {8.0, 6000.0};
        case AgentClass::fishing:
            return {6.0, 6000.0};
        case AgentClass::pleasure:
            return {4.0, 4000.0};
        case AgentClass::small_boat:
            return {2.0, 4000.0};
        case AgentClass::unknown:
            break;
    }
    return {10.0, 6000.0};
}

namespace {

constexpr double kWallBottom_m = -10.0;
constexpr double kWallTop_m = 1000.0;  // land is higher than any sightline

constexpr double kHullCell_m = 500.0;

/// The first land a sightline hits.
struct FirstBlocker final : btCollisionWorld::RayResultCallback {
    btScalar addSingleResult(btCollisionWorld::LocalRayResult& r, bool) override {
        m_collisionObject = r.m_collisionObject;
        m_closestHitFraction = 0.0;  // one blocker is enough: prune the rest
        return 0.0;
    }
};

struct Hull {
    SightClass sight;
    double half_length_m = 10.0;
    double half_beam_m = 2.5;
};

/// Clips the segment start + u·dir (u in [0, 1]) to the box lo ≤ x ≤ hi, axis by axis (slab
/// test): the stretch [u0, u1] inside it, if any.
bool clip_to_box(const double (&start)[2], const double (&dir)[2], const double (&lo)[2], const double (&hi)[2],
                 double& u0, double& u1) {
    u0 = 0.0;
    u1 = 1.0;
    for (int k = 0; k < 2; ++k) {
        if (std::abs(dir[k]) < 1e-12) {
            if (start[k] < lo[k] || start[k] > hi[k]) return false;
            continue;
        }
        double a = (lo[k] - start[k]) / dir[k];
        double b = (hi[k] - start[k]) / dir[k];
        if (a > b) std::swap(a, b);
        u0 = std::max(u0, a);
        u1 = std::min(u1, b);
        if (u0 > u1) return false;
    }
    return true;
}

/// The stretch [u0, u1] of the segment p + u·d (u in [0, 1]) over the hull's footprint, if any
/// (in the hull's frame).
bool footprint_stretch(const PlacedHull& h, double px, double py, double dx, double dy, double& u0, double& u1) {
    const double rx = px - h.x, ry = py - h.y;
    // Along the keel (f) and across it (starboard: fy, -fx).
    const double start[2] = {rx * h.fx + ry * h.fy, rx * h.fy - ry * h.fx};
    const double dir[2] = {dx * h.fx + dy * h.fy, dx * h.fy - dy * h.fx};
    const double lo[2] = {-h.half_length, -h.half_beam}, hi[2] = {h.half_length, h.half_beam};
    return clip_to_box(start, dir, lo, hi, u0, u1);
}

/// Whether the segment a→b meets the box [lo, hi] widened by `margin` on every side.
bool segment_meets_box(Vec2 a, Vec2 b, const std::pair<Vec2, Vec2>& box, double margin) {
    const double start[2] = {a.x_m, a.y_m}, dir[2] = {b.x_m - a.x_m, b.y_m - a.y_m};
    const double lo[2] = {box.first.x_m - margin, box.first.y_m - margin};
    const double hi[2] = {box.second.x_m + margin, box.second.y_m + margin};
    double u0 = 0.0, u1 = 0.0;
    return clip_to_box(start, dir, lo, hi, u0, u1);
}

/// The hull of a ship of `spec` (nullptr: the unknown class, 20 × 5 m).
Hull hull_for(const AgentSpec* spec) {
    const AgentClass c = spec != nullptr ? spec->agent_class : AgentClass::unknown;
    const double length = spec != nullptr && spec->length_m > 0 ? spec->length_m : 20.0;
    const double beam = spec != nullptr && spec->beam_m > 0 ? spec->beam_m : 5.0;
    Hull h;
    h.sight = default_sight(c);
    h.half_length_m = length / 2.0;
    h.half_beam_m = beam / 2.0;
    return h;
}

/// A hull placed at a ship's position and heading.
PlacedHull place(const Hull& h, std::uint32_t id, Vec2 position, double heading_rad) {
    const Vec2 f = heading_vector(heading_rad);
    return {id, position.x_m, position.y_m, f.x_m, f.y_m, h.half_length_m, h.half_beam_m, h.sight.height_m};
}

struct Track {
    Vec2 position;
    double heading_rad = 0.0;
    double speed_mps = 0.0;
    double seen_s = 0.0;
};

/// A dense uniform grid of items over a box, CSR: the items of cell c are items[start[c] .. start[c+1]).
struct Grid {
    double x0 = 0.0, y0 = 0.0, cell = 500.0;
    std::int64_t nx = 0, ny = 0;
    std::vector<std::uint32_t> start{0};
    std::vector<std::uint32_t> items;

    std::int64_t cx(double x) const { return static_cast<std::int64_t>(std::floor((x - x0) / cell)); }
    std::int64_t cy(double y) const { return static_cast<std::int64_t>(std::floor((y - y0) / cell)); }

    /// Lays the grid over [lo, hi] and files each item under the cells its box [lo_i, hi_i] touches.
    void build(Vec2 lo, Vec2 hi, std::span<const std::pair<Vec2, Vec2>> boxes) {
        x0 = lo.x_m;
        y0 = lo.y_m;
        nx = boxes.empty() ? 0 : static_cast<std::int64_t>((hi.x_m - lo.x_m) / cell) + 1;
        ny = boxes.empty() ? 0 : static_cast<std::int64_t>((hi.y_m - lo.y_m) / cell) + 1;
        start.assign(static_cast<std::size_t>(nx * ny) + 1, 0);
        auto each_cell = [&](const std::pair<Vec2, Vec2>& box, auto&& f) {
            const auto gx0 = std::clamp<std::int64_t>(cx(box.first.x_m), 0, nx - 1);
            const auto gx1 = std::clamp<std::int64_t>(cx(box.second.x_m), 0, nx - 1);
            const auto gy0 = std::clamp<std::int64_t>(cy(box.first.y_m), 0, ny - 1);
            const auto gy1 = std::clamp<std::int64_t>(cy(box.second.y_m), 0, ny - 1);
            for (auto gy = gy0; gy <= gy1; ++gy) {
                for (auto gx = gx0; gx <= gx1; ++gx) f(static_cast<std::size_t>(gy * nx + gx));
            }
        };
        for (const auto& box : boxes) each_cell(box, [&](std::size_t c) { ++start[c + 1]; });
        for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
        items.assign(start.back(), 0);
        std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
        for (std::size_t i = 0; i < boxes.size(); ++i) {
            each_cell(boxes[i], [&](std::size_t c) { items[fill[c]++] = static_cast<std::uint32_t>(i); });
        }
    }

    /// Calls visit(item) for the items of the 3 × 3 cells around the point's cell.
    template <class Visit>
    void around(Vec2 p, Visit&& visit) const {
        const std::int64_t px = cx(p.x_m), py = cy(p.y_m);
        for (std::int64_t y = std::max<std::int64_t>(py - 1, 0); y <= std::min(py + 1, ny - 1); ++y) {
            for (std::int64_t x = std::max<std::int64_t>(px - 1, 0); x <= std::min(px + 1, nx - 1); ++x) {
                const auto c = static_cast<std::size_t>(y * nx + x);
                for (std::uint32_t n = start[c]; n < start[c + 1]; ++n) visit(items[n]);
            }
        }
    }

    /// Calls visit(item) for the items of every cell the segment a→b passes through (Amanatides–Woo;
    /// an item may come more than once), until visit returns true; returns whether it did.
    template <class Visit>
    bool walk(Vec2 a, Vec2 b, Visit&& visit) const {
        if (nx == 0) return false;
        const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
        std::int64_t x = cx(a.x_m), y = cy(a.y_m);
        const std::int64_t ex = cx(b.x_m), ey = cy(b.y_m);
        const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
        const double inf = std::numeric_limits<double>::infinity();
        double tx = dx != 0.0 ? (x0 + static_cast<double>(x + (sx > 0 ? 1 : 0)) * cell - a.x_m) / dx : inf;
        double ty = dy != 0.0 ? (y0 + static_cast<double>(y + (sy > 0 ? 1 : 0)) * cell - a.y_m) / dy : inf;
        const double step_x = dx != 0.0 ? cell / std::abs(dx) : inf;
        const double step_y = dy != 0.0 ? cell / std::abs(dy) : inf;
        while (true) {
            if (x >= 0 && y >= 0 && x < nx && y < ny) {
                const auto c = static_cast<std::size_t>(y * nx + x);
                for (std::uint32_t n = start[c]; n < start[c + 1]; ++n) {
                    if (visit(items[n])) return true;
                }
            }
            if (x == ex && y == ey) return false;
            if (tx < ty) {
                if (tx > 1.0) return false;
                tx += step_x;
                x += sx;
            } else {
                if (ty > 1.0) return false;
                ty += step_y;
                y += sy;
            }
        }
    }
};

/// What one thread needs of its own to test sightlines.
struct Scratch {
    std::vector<std::uint32_t> stamp;       // per placed hull: last sightline that tested it
    std::vector<std::uint32_t> land_stamp;  // per land mass: last sightline that tested it
    std::uint32_t sightline = 0;
    std::size_t pairs_tested = 0;

    void reset(std::size_t ships, std::size_t lands) {
        stamp.assign(ships, 0);
        land_stamp.assign(lands, 0);
        sightline = 0;
        pairs_tested = 0;
    }
    /// A fresh sightline number (the stamps start over when it wraps).
    void next_sightline() {
        if (++sightline == 0) {
            std::fill(stamp.begin(), stamp.end(), 0);
            std::fill(land_stamp.begin(), land_stamp.end(), 0);
            sightline = 1;
        }
    }
};

/// A pair an observer's thread found in range and in sight: the target, and who of the two sees whom.
struct Sighting {
    std::uint32_t target = 0;
    bool observer_sees = false, target_sees = false;
};

/// Calls work(thread, i) for i in [0, n) on `threads` threads (the caller's among them), in small
/// blocks taken in turn so that uneven items balance.
template <class Work>
void parallel_for(std::size_t n, std::size_t threads, Work&& work) {
    constexpr std::size_t kBlock = 4;
    std::atomic<std::size_t> next{0};
    auto run = [&](std::size_t thread) {
        for (std::size_t start = next.fetch_add(kBlock); start < n; start = next.fetch_add(kBlock)) {
            for (std::size_t i = start; i < std::min(n, start + kBlock); ++i) work(thread, i);
        }
    };
    constexpr std::size_t kWorthAThread = 64;  // items; fewer take less time than starting a thread
    threads = std::clamp<std::size_t>(threads, 1, std::max<std::size_t>(1, n / kWorthAThread));
    std::vector<std::jthread> helpers;
    for (std::size_t t = 1; t < threads; ++t) helpers.emplace_back(run, t);
    run(0);
}

}  // namespace

PlacedHull place_hull(const AgentSpec* spec, std::uint32_t id, Vec2 position, double heading_rad) {
    return place(hull_for(spec), id, position, heading_rad);
}

bool hull_blocks(const PlacedHull& h, Vec2 a, double ha, Vec2 b, double hb) {
    if (h.height <= std::min(ha, hb)) return false;  // the line is nowhere lower than its ends
    double u0 = 0.0, u1 = 0.0;
    if (!footprint_stretch(h, a.x_m, a.y_m, b.x_m - a.x_m, b.y_m - a.y_m, u0, u1)) return false;
    // The sightline is straight: its lowest point over the stretch is at an end.
    return std::min(ha + u0 * (hb - ha), ha + u1 * (hb - ha)) < h.height;
}

struct Visibility::Impl {
    VisibilityOptions options;
    std::vector<std::unique_ptr<btTriangleMesh>> walls;  // per land mass: its coastline as walls
    std::vector<std::unique_ptr<btBvhTriangleMeshShape>> walls_shapes;
    std::vector<std::unique_ptr<btCollisionObject>> walls_objects;
    std::size_t land_polygons = 0;
    std::map<std::uint32_t, AgentSpec> specs;
    std::unordered_map<std::uint32_t, Hull> hulls;
    std::vector<PlacedHull> placed;                                  // this frame, by ship index
    Grid hull_grid;                                                  // items: indices into placed, rebuilt every frame
    Grid land_grid;                                                  // items: indices into walls_objects, built once
    std::vector<std::pair<Vec2, Vec2>> land_boxes;                   // per walls_objects: its box (grid items)
    double tallest_hull_m = 0.0;                                     // this frame
    std::vector<Scratch> scratch;                                    // per thread
    std::map<std::uint32_t, std::map<std::uint32_t, Track>> tracks;  // observer → target → last seen
    std::vector<ObserverView> views;
    std::unordered_map<std::uint32_t, std::size_t> view_of;
    Grid range_grid;                               // items: ship indices, cells as large as the longest sensor range
    std::vector<std::vector<Sighting>> sightings;  // per ship index: pairs (it, later index) in sight
    std::vector<std::vector<std::uint32_t>> seen;  // per ship index: the ship indices it sees (this frame)
    std::size_t pairs_tested = 0;

    Impl(std::span<const LandMass> land, std::span<const AgentSpec> agents, VisibilityOptions o) : options(o) {
        if (options.threads == 0) options.threads = std::max(1U, std::thread::hardware_concurrency());
        scratch.resize(options.threads);
        for (const AgentSpec& a : agents) specs[a.id] = a;
        // One Bullet object per land mass (its coastline as walls, in Bullet's triangle BVH), found
        // through the land grid, so a sightline is tested only against the land it passes near.
        for (const LandMass& l : land) {
            const auto& p = l.outline;
            if (p.size() < 2) continue;
            ++land_polygons;
            auto mesh = std::make_unique<btTriangleMesh>();
            for (std::size_t i = 0; i < p.size(); ++i) {
                const Vec2 a = p[i];
                const Vec2 b = p[(i + 1) % p.size()];
                const btVector3 a0(a.x_m, a.y_m, kWallBottom_m), a1(a.x_m, a.y_m, kWallTop_m);
                const btVector3 b0(b.x_m, b.y_m, kWallBottom_m), b1(b.x_m, b.y_m, kWallTop_m);
                mesh->addTriangle(a0, b0, b1);
                mesh->addTriangle(a0, b1, a1);
            }
            auto shape = std::make_unique<btBvhTriangleMeshShape>(mesh.get(), true);
            auto object = std::make_unique<btCollisionObject>();
            object->setCollisionShape(shape.get());
            walls.push_back(std::move(mesh));
            walls_shapes.push_back(std::move(shape));
            walls_objects.push_back(std::move(object));
        }
        Vec2 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
        Vec2 hi{-lo.x_m, -lo.y_m};
        for (const LandMass& l : land) {
            if (l.outline.size() < 2) continue;
            Vec2 a = l.outline[0], b = l.outline[0];
            for (const Vec2& p : l.outline) {
                a = {std::min(a.x_m, p.x_m), std::min(a.y_m, p.y_m)};
                b = {std::max(b.x_m, p.x_m), std::max(b.y_m, p.y_m)};
            }
            land_boxes.emplace_back(a, b);
            lo = {std::min(lo.x_m, a.x_m), std::min(lo.y_m, a.y_m)};
            hi = {std::max(hi.x_m, b.x_m), std::max(hi.y_m, b.y_m)};
        }
        // Cells of ~1/64 of the land's extent, at least 250 m.
        land_grid.cell = std::max(250.0, std::max(hi.x_m - lo.x_m, hi.y_m - lo.y_m) / 64.0);
        land_grid.build(lo, hi, land_boxes);
    }

    /// The index of a ship in this frame, -1 if absent.
    std::ptrdiff_t index_now(std::uint32_t id) const {
        const auto it = view_of.find(id);
        return it == view_of.end() ? -1 : static_cast<std::ptrdiff_t>(it->second);
    }

    Hull make_hull(std::uint32_t id) const {
        const auto spec = specs.find(id);
        return hull_for(spec != specs.end() ? &spec->second : nullptr);
    }

    /// The hull of a ship, kept for later frames (not from the worker threads: it may insert).
    Hull& hull(std::uint32_t id) {
        auto it = hulls.find(id);
        if (it != hulls.end()) return it->second;
        return hulls.emplace(id, make_hull(id)).first->second;
    }

    /// Whether the sightline from (a, ha) to (b, hb) passes clear of all land: Bullet's ray test
    /// against the walls of each land mass whose cells the line crosses.
    bool land_clear(Vec2 a, double ha, Vec2 b, double hb, Scratch& s) const {
        btTransform from, to;
        from.setIdentity();
        to.setIdentity();
        from.setOrigin(btVector3(a.x_m, a.y_m, ha));
        to.setOrigin(btVector3(b.x_m, b.y_m, hb));
        return !land_grid.walk(a, b, [&](std::uint32_t k) {
            if (s.land_stamp[k] == s.sightline) return false;
            s.land_stamp[k] = s.sightline;
            // Most land a line passes near; a millimetre's margin, so the test only ever lets more through.
            if (!segment_meets_box(a, b, land_boxes[k], 1e-3)) return false;
            FirstBlocker cb;
            btCollisionObject* o = walls_objects[k].get();
            btCollisionWorld::rayTestSingle(from, to, o, o->getCollisionShape(), o->getWorldTransform(), cb);
            return cb.hasHit();
        });
    }

    /// Whether the sightline from (a, ha) to (b, hb) passes clear of every hull but those of ships
    /// `skip_a` and `skip_b` (indices into placed, or -1) and of all land.
    bool clear(Vec2 a, double ha, Vec2 b, double hb, std::ptrdiff_t skip_a, std::ptrdiff_t skip_b, Scratch& s) const {
        s.next_sightline();
        // No hull taller than the line's lower end: none can block it (hull_blocks).
        const bool blocked = tallest_hull_m > std::min(ha, hb) && hull_grid.walk(a, b, [&](std::uint32_t k) {
            if (s.stamp[k] == s.sightline || static_cast<std::ptrdiff_t>(k) == skip_a ||
                static_cast<std::ptrdiff_t>(k) == skip_b) {
                return false;
            }
            s.stamp[k] = s.sightline;
            return hull_blocks(placed[k], a, ha, b, hb);
        });
        return !blocked && land_clear(a, ha, b, hb, s);
    }

    /// The pairs (i, j > i) within either's range and in sight of each other, into sightings[i].
    void sight_from(std::size_t i, std::span<const ShipState> ships, std::span<const Hull* const> hull_of, Scratch& s) {
        auto& found = sightings[i];
        found.clear();
        const ShipState& a = ships[i];
        range_grid.around(a.position, [&](std::uint32_t j) {
            if (j <= i) return;
            const ShipState& b = ships[j];
            const double d = distance(a.position, b.position);
            const bool i_sees = d <= hull_of[i]->sight.range_m;
            const bool j_sees = d <= hull_of[j]->sight.range_m;
            if (!i_sees && !j_sees) return;
            ++s.pairs_tested;
            if (clear(a.position, hull_of[i]->sight.height_m, b.position, hull_of[j]->sight.height_m,
                      static_cast<std::ptrdiff_t>(i), static_cast<std::ptrdiff_t>(j), s)) {
                found.push_back({j, i_sees, j_sees});
            }
        });
    }

    /// Observer i's view: its contacts, its tracks and its lost contacts (tracks[id] exists).
    void view_from(std::size_t i, double t, std::span<const ShipState> ships, std::span<const Hull* const> hull_of,
                   std::map<std::uint32_t, Track>& known, Scratch& s) {
        const ShipState& o = ships[i];
        ObserverView& v = views[i];
        v.observer = o.id;
        std::sort(seen[i].begin(), seen[i].end(), [&](auto x, auto y) { return ships[x].id < ships[y].id; });
        for (const std::uint32_t j : seen[i]) {
            const ShipState& c = ships[j];
            v.visible.push_back({c.id, c.position, c.heading_rad, c.speed_mps, distance(o.position, c.position)});
            known[c.id] = {c.position, c.heading_rad, c.speed_mps, t};
        }
        for (auto it = known.begin(); it != known.end();) {
            Track& tr = it->second;
            if (tr.seen_s == t) {
                ++it;
                continue;
            }
            if (t - tr.seen_s > options.lost_timeout_s) {
                it = known.erase(it);
                continue;
            }
            LostContact lost;
            lost.id = it->first;
            lost.projected = tr.position + heading_vector(tr.heading_rad) * (tr.speed_mps * (t - tr.seen_s));
            lost.heading_rad = tr.heading_rad;
            lost.speed_mps = tr.speed_mps;
            lost.last_seen_s = tr.seen_s;
            const auto cached = hulls.find(it->first);
            const double target_height = (cached != hulls.end() ? cached->second : make_hull(it->first)).sight.height_m;
            lost.projection_in_view = distance(o.position, lost.projected) <= hull_of[i]->sight.range_m &&
                                      clear(o.position, hull_of[i]->sight.height_m, lost.projected, target_height,
                                            static_cast<std::ptrdiff_t>(i), index_now(it->first), s);
            v.lost.push_back(lost);
            ++it;
        }
    }

    void update(double t, std::span<const ShipState> ships) {
        // The hulls where they are, in the cells their footprints' bounding boxes touch.
        std::vector<const Hull*> hull_of(ships.size());
        placed.resize(ships.size());
        std::vector<std::pair<Vec2, Vec2>> boxes(ships.size());
        Vec2 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
        Vec2 hi{-lo.x_m, -lo.y_m};
        double longest_range = 1.0;
        tallest_hull_m = 0.0;
        for (std::size_t i = 0; i < ships.size(); ++i) {
            const Hull& h = hull(ships[i].id);
            hull_of[i] = &h;
            PlacedHull& p = placed[i];
            p = place(h, ships[i].id, ships[i].position, ships[i].heading_rad);
            longest_range = std::max(longest_range, h.sight.range_m);
            tallest_hull_m = std::max(tallest_hull_m, p.height);
            const double ext_x = std::abs(p.fx) * p.half_length + std::abs(p.fy) * p.half_beam;
            const double ext_y = std::abs(p.fy) * p.half_length + std::abs(p.fx) * p.half_beam;
            boxes[i] = {{p.x - ext_x, p.y - ext_y}, {p.x + ext_x, p.y + ext_y}};
            lo = {std::min(lo.x_m, boxes[i].first.x_m), std::min(lo.y_m, boxes[i].first.y_m)};
            hi = {std::max(hi.x_m, boxes[i].second.x_m), std::max(hi.y_m, boxes[i].second.y_m)};
        }
        hull_grid.cell = kHullCell_m;
        hull_grid.build(lo, hi, boxes);
        for (Scratch& s : scratch) s.reset(ships.size(), walls_objects.size());

        // Pairs within range, through a grid of cells as large as the longest sensor range, each
        // observer's on one of the threads.
        range_grid.cell = longest_range;
        std::vector<std::pair<Vec2, Vec2>> points(ships.size());
        for (std::size_t i = 0; i < ships.size(); ++i) points[i] = {ships[i].position, ships[i].position};
        range_grid.build(lo, hi, points);
        sightings.resize(ships.size());
        parallel_for(ships.size(), scratch.size(),
                     [&](std::size_t thread, std::size_t i) { sight_from(i, ships, hull_of, scratch[thread]); });
        seen.resize(ships.size());
        for (auto& s : seen) s.clear();
        pairs_tested = 0;
        for (const Scratch& s : scratch) pairs_tested += s.pairs_tested;
        for (std::size_t i = 0; i < ships.size(); ++i) {
            for (const Sighting& f : sightings[i]) {
                if (f.observer_sees) seen[i].push_back(f.target);
                if (f.target_sees) seen[f.target].push_back(static_cast<std::uint32_t>(i));
            }
        }

        // Views and tracks (each observer's tracks made here, so the threads only touch their own).
        views.assign(ships.size(), {});
        view_of.clear();
        for (std::size_t i = 0; i < ships.size(); ++i) view_of[ships[i].id] = i;
        std::vector<std::map<std::uint32_t, Track>*> known(ships.size());
        for (std::size_t i = 0; i < ships.size(); ++i) known[i] = &tracks[ships[i].id];
        parallel_for(ships.size(), scratch.size(), [&](std::size_t thread, std::size_t i) {
            view_from(i, t, ships, hull_of, *known[i], scratch[thread]);
        });
    }
};

Visibility::Visibility(std::span<const LandMass> land, std::span<const AgentSpec> agents, VisibilityOptions options)
    : impl_(std::make_unique<Impl>(land, agents, options)) {}

Visibility::~Visibility() = default;

void Visibility::update(double sim_time_s, std::span<const ShipState> ships) { impl_->update(sim_time_s, ships); }

const std::vector<ObserverView>& Visibility::views() const { return impl_->views; }

const ObserverView* Visibility::view(std::uint32_t observer) const {
    const auto it = impl_->view_of.find(observer);
    return it == impl_->view_of.end() ? nullptr : &impl_->views[it->second];
}

bool Visibility::sees(std::uint32_t observer, std::uint32_t target) const {
    const ObserverView* v = view(observer);
    if (v == nullptr) return false;
    return std::any_of(v->visible.begin(), v->visible.end(), [target](const Contact& c) { return c.id == target; });
}

std::size_t Visibility::pairs_tested() const { return impl_->pairs_tested; }
std::size_t Visibility::land_polygons() const { return impl_->land_polygons; }

}  // namespace navint::visibility
