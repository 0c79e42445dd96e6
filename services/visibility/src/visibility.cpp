#include "navint/visibility/visibility.hpp"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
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

/// The first thing a sightline hits, other than the two ships at its ends.
struct FirstBlocker final : btCollisionWorld::RayResultCallback {
    const btCollisionObject* skip_a = nullptr;
    const btCollisionObject* skip_b = nullptr;
    bool needsCollision(btBroadphaseProxy* proxy) const override {
        const auto* o = static_cast<const btCollisionObject*>(proxy->m_clientObject);
        if (o == skip_a || o == skip_b) return false;
        return RayResultCallback::needsCollision(proxy);
    }
    btScalar addSingleResult(btCollisionWorld::LocalRayResult& r, bool) override {
        m_collisionObject = r.m_collisionObject;
        m_closestHitFraction = 0.0;  // one blocker is enough: prune the rest
        return 0.0;
    }
};

struct Hull {
    SightClass sight;
    std::unique_ptr<btBoxShape> shape;
    std::unique_ptr<btCollisionObject> object;
    bool in_world = false;
};

struct Track {
    Vec2 position;
    double heading_rad = 0.0;
    double speed_mps = 0.0;
    double seen_s = 0.0;
};

std::int64_t cell_key(std::int64_t cx, std::int64_t cy) { return cx * 2654435761LL ^ cy; }

}  // namespace

struct Visibility::Impl {
    VisibilityOptions options;
    btDefaultCollisionConfiguration config;
    btCollisionDispatcher dispatcher{&config};
    btDbvtBroadphase broadphase;
    btCollisionWorld world{&dispatcher, &broadphase, &config};
    std::unique_ptr<btTriangleMesh> walls;
    std::unique_ptr<btBvhTriangleMeshShape> walls_shape;
    std::unique_ptr<btCollisionObject> walls_object;
    std::size_t land_polygons = 0;
    std::map<std::uint32_t, AgentSpec> specs;
    std::unordered_map<std::uint32_t, Hull> hulls;
    std::map<std::uint32_t, std::map<std::uint32_t, Track>> tracks;  // observer → target → last seen
    std::vector<ObserverView> views;
    std::unordered_map<std::uint32_t, std::size_t> view_of;
    std::vector<std::vector<std::uint8_t>> seen;  // per ship index: sees ship index j (this frame)
    std::size_t pairs_tested = 0;

    Impl(std::span<const LandMass> land, std::span<const AgentSpec> agents, VisibilityOptions o) : options(o) {
        for (const AgentSpec& a : agents) specs[a.id] = a;
        walls = std::make_unique<btTriangleMesh>();
        for (const LandMass& l : land) {
            const auto& p = l.outline;
            if (p.size() < 2) continue;
            ++land_polygons;
            for (std::size_t i = 0; i < p.size(); ++i) {
                const Vec2 a = p[i];
                const Vec2 b = p[(i + 1) % p.size()];
                const btVector3 a0(a.x_m, a.y_m, kWallBottom_m), a1(a.x_m, a.y_m, kWallTop_m);
                const btVector3 b0(b.x_m, b.y_m, kWallBottom_m), b1(b.x_m, b.y_m, kWallTop_m);
                walls->addTriangle(a0, b0, b1);
                walls->addTriangle(a0, b1, a1);
            }
        }
        if (walls->getNumTriangles() > 0) {
            walls_shape = std::make_unique<btBvhTriangleMeshShape>(walls.get(), true);
            walls_object = std::make_unique<btCollisionObject>();
            walls_object->setCollisionShape(walls_shape.get());
            world.addCollisionObject(walls_object.get());
        }
    }
    ~Impl() {
        for (auto& [id, h] : hulls) {
            if (h.in_world) world.removeCollisionObject(h.object.get());
        }
        if (walls_object) world.removeCollisionObject(walls_object.get());
    }

    Hull& hull(std::uint32_t id) {
        auto it = hulls.find(id);
        if (it != hulls.end()) return it->second;
        const auto spec = specs.find(id);
        const AgentClass c = spec != specs.end() ? spec->second.agent_class : AgentClass::unknown;
        const double length = spec != specs.end() && spec->second.length_m > 0 ? spec->second.length_m : 20.0;
        const double beam = spec != specs.end() && spec->second.beam_m > 0 ? spec->second.beam_m : 5.0;
        Hull h;
        h.sight = default_sight(c);
        h.shape = std::make_unique<btBoxShape>(btVector3(length / 2.0, beam / 2.0, h.sight.height_m / 2.0));
        h.object = std::make_unique<btCollisionObject>();
        h.object->setCollisionShape(h.shape.get());
        return hulls.emplace(id, std::move(h)).first->second;
    }

    static void place(btCollisionObject& object, const ShipState& s, double height_m) {
        btTransform t;
        t.setIdentity();
        t.setOrigin(btVector3(s.position.x_m, s.position.y_m, height_m / 2.0));
        t.setRotation(btQuaternion(btVector3(0, 0, 1), std::numbers::pi / 2.0 - s.heading_rad));
        object.setWorldTransform(t);
    }

    /// Whether nothing but the two given objects stands between the two points.
    bool clear(const btVector3& from, const btVector3& to, const btCollisionObject* a, const btCollisionObject* b) {
        FirstBlocker cb;
        cb.skip_a = a;
        cb.skip_b = b;
        world.rayTest(from, to, cb);
        return !cb.hasHit();
    }

    void update(double t, std::span<const ShipState> ships) {
        // Hulls of the ships present, in the world at their poses; the others out of it.
        std::unordered_map<std::uint32_t, bool> present;
        for (const ShipState& s : ships) present[s.id] = true;
        for (auto& [id, h] : hulls) {
            if (h.in_world && !present.count(id)) {
                world.removeCollisionObject(h.object.get());
                h.in_world = false;
            }
        }
        std::vector<Hull*> hull_of(ships.size());
        for (std::size_t i = 0; i < ships.size(); ++i) {
            Hull& h = hull(ships[i].id);
            place(*h.object, ships[i], h.sight.height_m);
            if (!h.in_world) {
                world.addCollisionObject(h.object.get());
                h.in_world = true;
            }
            hull_of[i] = &h;
        }
        world.updateAabbs();

        // Pairs within range, through a grid of cells as large as the longest sensor range.
        double cell = 1.0;
        for (const Hull* h : hull_of) cell = std::max(cell, h->sight.range_m);
        std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
        const auto cx = [&](const ShipState& s) { return static_cast<std::int64_t>(std::floor(s.position.x_m / cell)); };
        const auto cy = [&](const ShipState& s) { return static_cast<std::int64_t>(std::floor(s.position.y_m / cell)); };
        for (std::size_t i = 0; i < ships.size(); ++i) grid[cell_key(cx(ships[i]), cy(ships[i]))].push_back(i);
        seen.assign(ships.size(), std::vector<std::uint8_t>(ships.size(), 0));
        pairs_tested = 0;
        for (std::size_t i = 0; i < ships.size(); ++i) {
            const ShipState& a = ships[i];
            for (std::int64_t dx = -1; dx <= 1; ++dx) {
                for (std::int64_t dy = -1; dy <= 1; ++dy) {
                    const auto it = grid.find(cell_key(cx(a) + dx, cy(a) + dy));
                    if (it == grid.end()) continue;
                    for (std::size_t j : it->second) {
                        if (j <= i) continue;
                        const ShipState& b = ships[j];
                        const double d = distance(a.position, b.position);
                        const bool a_in = d <= hull_of[i]->sight.range_m;
                        const bool b_in = d <= hull_of[j]->sight.range_m;
                        if (!a_in && !b_in) continue;
                        ++pairs_tested;
                        const bool los = clear(btVector3(a.position.x_m, a.position.y_m, hull_of[i]->sight.height_m),
                                               btVector3(b.position.x_m, b.position.y_m, hull_of[j]->sight.height_m),
                                               hull_of[i]->object.get(), hull_of[j]->object.get());
                        seen[i][j] = los && a_in;
                        seen[j][i] = los && b_in;
                    }
                }
            }
        }

        // Views and tracks.
        views.assign(ships.size(), {});
        view_of.clear();
        std::vector<std::size_t> order(ships.size());
        for (std::size_t i = 0; i < ships.size(); ++i) order[i] = i;
        std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return ships[x].id < ships[y].id; });
        for (std::size_t i = 0; i < ships.size(); ++i) {
            const ShipState& o = ships[i];
            ObserverView& v = views[i];
            v.observer = o.id;
            view_of[o.id] = i;
            auto& known = tracks[o.id];
            for (std::size_t j : order) {
                if (!seen[i][j]) continue;
                const ShipState& s = ships[j];
                v.visible.push_back({s.id, s.position, s.heading_rad, s.speed_mps, distance(o.position, s.position)});
                known[s.id] = {s.position, s.heading_rad, s.speed_mps, t};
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
                const Hull& target = hull(it->first);
                lost.projection_in_view =
                    distance(o.position, lost.projected) <= hull_of[i]->sight.range_m &&
                    clear(btVector3(o.position.x_m, o.position.y_m, hull_of[i]->sight.height_m),
                          btVector3(lost.projected.x_m, lost.projected.y_m, target.sight.height_m),
                          hull_of[i]->object.get(), target.object.get());
                v.lost.push_back(lost);
                ++it;
            }
        }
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
