#include "navint/simulator/world.hpp"

#include "navint/common/error.hpp"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>
#include <set>
#include <unordered_map>
#include <utility>

namespace navint::sim {

namespace {

// Hulls are boxes taller than the land sheet, so any overlap in the plane crosses the land's
// triangles at z = 0 (a hull fully inside an island still touches the sheet).
constexpr double kHullHalfHeight_m = 5.0;
constexpr int kShipGroup = 1;
constexpr int kLandGroup = 2;

struct Navigation {
    std::vector<Vec2> route;
    std::size_t next = 0;
    bool loop = false;
    std::optional<double> hold_heading_rad;
    double desired_speed_mps = 0.0;
    std::size_t next_order = 0;                    // index into the agent's scripted orders
    std::optional<std::size_t> running_behaviour;  // order index of the behaviour the controller runs
};

std::uint64_t fnv1a(std::uint64_t hash, double value) {
    const auto bits = std::bit_cast<std::uint64_t>(value);
    for (int i = 0; i < 8; ++i) {
        hash ^= (bits >> (8 * i)) & 0xffU;
        hash *= 0x100000001b3ULL;
    }
    return hash;
}

bool finite(Vec2 p) { return std::isfinite(p.x_m) && std::isfinite(p.y_m); }

// Bullet's dynamic AABB tree widens each leaf by a margin and moves a leaf only when its hull's box
// leaves it. Its default (0.05 m, for rigid bodies at 60 Hz) is less than a ship's 0.1-0.5 m a step,
// so every hull was taken out of the tree and put back every step: most of a step at 20,000 ships.
// At 10 m a leaf moves once in 20 or more steps; pairs whose leaves overlap (hulls within about
// 20 m) go to the narrow phase, which alone says whether they touch (detect_collisions() keeps no
// contact from an earlier step), so the events do not depend on the margin. It is a global of
// Bullet's (gDbvtMargin), hence set once per process.
constexpr double kBroadphaseMargin_m = 10.0;

void widen_broadphase_leaves() {
    static std::once_flag once;
    std::call_once(once, [] { gDbvtMargin = kBroadphaseMargin_m; });
}

}  // namespace

const char* to_string(EventKind kind) {
    switch (kind) {
        case EventKind::restricted_zone:
            return "restricted_zone";
        case EventKind::wake_zone:
            return "wake_zone";
        case EventKind::collision:
            return "collision";
        case EventKind::aground:
            return "aground";
    }
    return "unknown";
}

struct World::Impl {
    Scenario scenario;
    double dt_s = 1.0 / 30.0;
    std::uint64_t frame = 0;
    std::vector<AgentState> states;
    std::vector<Navigation> nav;
    std::vector<const AgentPlan*> plan_of;  // per agent, may be null
    std::map<std::uint32_t, std::size_t> index;
    std::vector<std::size_t> navy;      // indices of naval vessels
    std::vector<std::size_t> civilian;  // indices of everyone else
    std::vector<Event> events;

    std::mutex command_mutex;
    std::vector<std::pair<std::size_t, Command>> pending;

    // Per agent, the naval vessels (indices) whose restricted / wake zone it is in now: tiny lists,
    // so the per-pair check is a distance and, only near a naval vessel, a short scan.
    std::vector<std::vector<std::size_t>> in_restricted, in_wake;
    std::vector<std::pair<std::int64_t, std::size_t>> navy_cells;  // check_rules(): (cell, naval vessel), sorted
    std::unordered_map<std::int64_t, std::pair<std::size_t, std::size_t>> navy_cell_ranges;  // cell -> its navy_cells
    std::vector<std::pair<std::size_t, std::size_t>> zone_pairs;  // check_rules(): (naval vessel, civilian)
    std::set<std::pair<std::uint32_t, std::uint32_t>> colliding;

    // Bullet collision world.
    btDefaultCollisionConfiguration config;
    btCollisionDispatcher dispatcher{&config};
    btDbvtBroadphase broadphase;
    btCollisionWorld collision_world{&dispatcher, &broadphase, &config};
    std::vector<std::unique_ptr<btTriangleMesh>> land_meshes;
    std::vector<std::unique_ptr<btCollisionShape>> shapes;
    std::vector<std::unique_ptr<btCollisionObject>> land_objects;
    std::vector<std::unique_ptr<btCollisionObject>> hulls;

    explicit Impl(Scenario s) : scenario(std::move(s)), dt_s(scenario.time_step_s()) {
        states.reserve(scenario.agents.size());
        nav.resize(scenario.agents.size());
        plan_of.assign(scenario.agents.size(), nullptr);
        for (std::size_t i = 0; i < scenario.agents.size(); ++i) {
            const AgentSpec& a = scenario.agents[i];
            if (!index.emplace(a.id, i).second)
                throw Error("scenario '" + scenario.name + "': duplicate agent id " + std::to_string(a.id));
            states.push_back(
                {a.start_position, wrap_two_pi(deg_to_rad(a.start_heading_deg)), a.start_speed_mps, 0.0, false});
            nav[i].hold_heading_rad = states.back().heading_rad;
            nav[i].desired_speed_mps = a.start_speed_mps;
            (a.agent_class == AgentClass::navy ? navy : civilian).push_back(i);
        }
        for (const AgentPlan& plan : scenario.plans) {
            const auto it = index.find(plan.agent);
            if (it == index.end())
                throw Error("scenario '" + scenario.name + "': plan for unknown agent " + std::to_string(plan.agent));
            plan_of[it->second] = &plan;
        }
        in_restricted.resize(states.size());
        in_wake.resize(states.size());
        widen_broadphase_leaves();
        build_collision_world();
    }

    Impl(const Impl&) = delete;
    Impl& operator=(const Impl&) = delete;

    ~Impl() {
        for (auto& o : hulls) collision_world.removeCollisionObject(o.get());
        for (auto& o : land_objects) collision_world.removeCollisionObject(o.get());
    }

    void build_collision_world() {
        for (std::size_t l = 0; l < scenario.land.size(); ++l) {
            const Polygon& outline = scenario.land[l].outline;
            const auto triangles = triangulate(outline);
            auto mesh = std::make_unique<btTriangleMesh>();
            for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
                auto v = [&](std::size_t k) {
                    const Vec2 p = outline[triangles[t + k]];
                    return btVector3(p.x_m, p.y_m, 0.0);
                };
                mesh->addTriangle(v(0), v(1), v(2));
            }
            if (mesh->getNumTriangles() == 0) continue;
            auto shape = std::make_unique<btBvhTriangleMeshShape>(mesh.get(), true);
            auto object = std::make_unique<btCollisionObject>();
            object->setCollisionShape(shape.get());
            object->setUserIndex(-1 - static_cast<int>(l));
            collision_world.addCollisionObject(object.get(), kLandGroup, kShipGroup);
            land_meshes.push_back(std::move(mesh));
            shapes.push_back(std::move(shape));
            land_objects.push_back(std::move(object));
        }
        for (std::size_t i = 0; i < scenario.agents.size(); ++i) {
            const AgentSpec& a = scenario.agents[i];
            auto shape = std::make_unique<btBoxShape>(btVector3(a.length_m / 2.0, a.beam_m / 2.0, kHullHalfHeight_m));
            auto object = std::make_unique<btCollisionObject>();
            object->setCollisionShape(shape.get());
            object->setUserIndex(static_cast<int>(i));
            place_hull(*object, states[i]);
            collision_world.addCollisionObject(object.get(), kShipGroup, kShipGroup | kLandGroup);
            shapes.push_back(std::move(shape));
            hulls.push_back(std::move(object));
        }
    }

    static void place_hull(btCollisionObject& object, const AgentState& s) {
        // The box's local x axis is the hull's length; nautical heading h points along (sin h, cos h),
        // a rotation of π/2 - h about z.
        btTransform t;
        t.setIdentity();
        t.setOrigin(btVector3(s.position.x_m, s.position.y_m, 0.0));
        t.setRotation(btQuaternion(btVector3(0, 0, 1), std::numbers::pi / 2.0 - s.heading_rad));
        object.setWorldTransform(t);
    }

    void apply(std::size_t i, const Command& c) {
        Navigation& n = nav[i];
        const AgentSpec& a = scenario.agents[i];
        if (!c.waypoints.empty()) {
            n.route = c.waypoints;
            n.next = 0;
            n.loop = c.loop;
            n.hold_heading_rad.reset();
        } else if (c.heading_rad) {
            n.route.clear();
            n.next = 0;
            n.loop = false;
            n.hold_heading_rad = wrap_two_pi(*c.heading_rad);
        }
        if (c.speed_mps) n.desired_speed_mps = std::clamp(*c.speed_mps, 0.0, a.max_speed_mps);
    }

    void apply_due_orders(double now_s) {
        for (std::size_t i = 0; i < nav.size(); ++i) {
            const AgentPlan* plan = plan_of[i];
            if (plan == nullptr) continue;
            Navigation& n = nav[i];
            // Orders due by the end of this step's start time; half a step of slack so that an order at
            // t = k·dt is not missed by rounding.
            while (n.next_order < plan->orders.size() && plan->orders[n.next_order].at_s <= now_s + dt_s / 2.0) {
                const std::size_t order_index = n.next_order++;
                const Order& o = plan->orders[order_index];
                n.running_behaviour.reset();
                if (o.behaviour) {
                    // The controller steers from here on; until its first command, hold course and speed.
                    n.running_behaviour = order_index;
                    Command hold;
                    hold.heading_rad = states[i].heading_rad;
                    apply(i, hold);
                    continue;
                }
                Command c;
                c.waypoints = o.waypoints;
                c.loop = o.loop;
                if (o.heading_deg) c.heading_rad = deg_to_rad(*o.heading_deg);
                c.speed_mps = o.speed_mps;
                apply(i, c);
            }
        }
    }

    double arrival_radius_m(std::size_t i) const {
        // Large enough that the ship can always turn onto the waypoint: 1.2 turning radii.
        const AgentSpec& a = scenario.agents[i];
        const double turn_radius_m = std::max(states[i].speed_mps, 0.5) / deg_to_rad(a.max_turn_rate_deg_s);
        return std::max(a.length_m, 1.2 * turn_radius_m);
    }

    double desired_heading(std::size_t i) {
        Navigation& n = nav[i];
        AgentState& s = states[i];
        if (n.route.empty()) return n.hold_heading_rad.value_or(s.heading_rad);
        while (n.next < n.route.size() && distance(s.position, n.route[n.next]) <= arrival_radius_m(i)) {
            ++n.next;
            if (n.next == n.route.size() && n.loop) n.next = 0;
            if (n.route.size() == 1 && n.loop) break;
        }
        if (n.next >= n.route.size()) {
            // Route finished: stop and keep the last heading.
            n.route.clear();
            n.hold_heading_rad = s.heading_rad;
            n.desired_speed_mps = 0.0;
            return s.heading_rad;
        }
        return bearing_rad(s.position, n.route[n.next]);
    }

    void integrate(std::size_t i) {
        AgentState& s = states[i];
        const AgentSpec& a = scenario.agents[i];
        if (s.aground) {
            s.speed_mps = 0.0;
            s.turn_rate_radps = 0.0;
            return;
        }
        const double want_heading = desired_heading(i);
        const double max_turn_rad = deg_to_rad(a.max_turn_rate_deg_s) * dt_s;
        const double turn = std::clamp(wrap_pi(want_heading - s.heading_rad), -max_turn_rad, max_turn_rad);
        s.heading_rad = wrap_two_pi(s.heading_rad + turn);
        s.turn_rate_radps = turn / dt_s;
        const double max_dv = a.max_accel_mps2 * dt_s;
        const double want_speed = std::clamp(nav[i].desired_speed_mps, 0.0, a.max_speed_mps);
        s.speed_mps =
            std::clamp(s.speed_mps + std::clamp(want_speed - s.speed_mps, -max_dv, max_dv), 0.0, a.max_speed_mps);
        s.position = s.position + heading_vector(s.heading_rad) * (s.speed_mps * dt_s);
    }

    void detect_collisions() {
        for (std::size_t i = 0; i < hulls.size(); ++i) place_hull(*hulls[i], states[i]);
        // Only this step's contacts: a manifold keeps its points while the pair stays in the
        // broadphase, and a point left from an earlier step can still read as touching after the
        // hulls have parted (with the wide leaves below, for many steps).
        for (int m = 0; m < dispatcher.getNumManifolds(); ++m)
            dispatcher.getManifoldByIndexInternal(m)->clearManifold();
        collision_world.performDiscreteCollisionDetection();
        std::set<std::pair<std::uint32_t, std::uint32_t>> now_colliding;
        const int manifolds = dispatcher.getNumManifolds();
        for (int m = 0; m < manifolds; ++m) {
            const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
            bool touching = false;
            for (int c = 0; c < manifold->getNumContacts() && !touching; ++c) {
                touching = manifold->getContactPoint(c).getDistance() <= 0.0;
            }
            if (!touching) continue;
            const int a = manifold->getBody0()->getUserIndex();
            const int b = manifold->getBody1()->getUserIndex();
            if (a >= 0 && b >= 0) {
                const std::uint32_t ida = scenario.agents[static_cast<std::size_t>(a)].id;
                const std::uint32_t idb = scenario.agents[static_cast<std::size_t>(b)].id;
                now_colliding.emplace(std::min(ida, idb), std::max(ida, idb));
            } else if (a >= 0 || b >= 0) {
                const auto ship = static_cast<std::size_t>(a >= 0 ? a : b);
                if (!states[ship].aground) {
                    states[ship].aground = true;
                    states[ship].speed_mps = 0.0;
                    events.push_back({EventKind::aground, true, scenario.agents[ship].id, 0, 0.0, 0.0});
                }
            }
        }
        for (const auto& pair : now_colliding) {
            if (!colliding.contains(pair)) {
                const auto ia = index.at(pair.first);
                const auto ib = index.at(pair.second);
                events.push_back({EventKind::collision, true, pair.first, pair.second,
                                  distance(states[ia].position, states[ib].position), 0.0});
            }
        }
        for (const auto& pair : colliding) {
            if (!now_colliding.contains(pair)) {
                const auto ia = index.at(pair.first);
                const auto ib = index.at(pair.second);
                events.push_back({EventKind::collision, false, pair.first, pair.second,
                                  distance(states[ia].position, states[ib].position), 0.0});
            }
        }
        colliding = std::move(now_colliding);
    }

    /// Zone entries and exits for every naval vessel × civilian pair that is near (within the outer
    /// range on both axes) or was inside a zone: naval vessels found through a grid of cells twice
    /// the outer range (at 10,000 ships the pair loop was most of a step), so the square within the
    /// outer range of a civilian covers at most 2 × 2 cells, each looked up in a hash of the occupied
    /// cells; the pairs are then taken in the order of the full loop (naval vessel, then civilian),
    /// so the events come in the same order.
    void check_rules() {
        const Rules& r = scenario.rules;
        const double outer_m = std::max(r.restricted_range_m, r.wake_range_m);
        if (navy.empty() || civilian.empty()) return;
        const double cell_m = outer_m > 0.0 ? 2.0 * outer_m : 1.0;
        const auto cell_of = [cell_m](double v) { return static_cast<std::int64_t>(std::floor(v / cell_m)); };
        const auto key = [](std::int64_t cx, std::int64_t cy) { return (cx << 32) ^ (cy & 0xFFFFFFFF); };
        navy_cells.clear();
        for (const std::size_t n : navy)
            navy_cells.emplace_back(key(cell_of(states[n].position.x_m), cell_of(states[n].position.y_m)), n);
        std::sort(navy_cells.begin(), navy_cells.end());
        navy_cell_ranges.clear();
        for (std::size_t b = 0, e = 0; b < navy_cells.size(); b = e) {
            for (e = b + 1; e < navy_cells.size() && navy_cells[e].first == navy_cells[b].first;) ++e;
            navy_cell_ranges.emplace(navy_cells[b].first, std::pair{b, e});
        }
        zone_pairs.clear();
        for (const std::size_t o : civilian) {
            const Vec2 p = states[o].position;
            const std::int64_t x0 = cell_of(p.x_m - outer_m), x1 = cell_of(p.x_m + outer_m);
            const std::int64_t y0 = cell_of(p.y_m - outer_m), y1 = cell_of(p.y_m + outer_m);
            for (std::int64_t cx = x0; cx <= x1; ++cx) {
                for (std::int64_t cy = y0; cy <= y1; ++cy) {
                    const auto cell = navy_cell_ranges.find(key(cx, cy));
                    if (cell == navy_cell_ranges.end()) continue;
                    for (std::size_t k = cell->second.first; k < cell->second.second; ++k) {
                        const std::size_t n = navy_cells[k].second;
                        const Vec2 d_vec = p - states[n].position;
                        if (std::abs(d_vec.x_m) <= outer_m && std::abs(d_vec.y_m) <= outer_m)
                            zone_pairs.emplace_back(n, o);
                    }
                }
            }
            for (const std::size_t n : in_restricted[o]) zone_pairs.emplace_back(n, o);
            for (const std::size_t n : in_wake[o]) zone_pairs.emplace_back(n, o);
        }
        std::sort(zone_pairs.begin(), zone_pairs.end());
        zone_pairs.erase(std::unique(zone_pairs.begin(), zone_pairs.end()), zone_pairs.end());
        for (const auto& [n, o] : zone_pairs) {
            const double d = norm(states[o].position - states[n].position);
            const double v = states[o].speed_mps;
            update_zone(in_restricted[o], EventKind::restricted_zone, d <= r.restricted_range_m, o, n, d, v);
            update_zone(in_wake[o], EventKind::wake_zone, d <= r.wake_range_m && v > r.wake_speed_mps, o, n, d, v);
        }
    }

    void update_zone(std::vector<std::size_t>& active_with, EventKind kind, bool inside, std::size_t subject,
                     std::size_t navy_index, double d, double v) {
        const auto it = std::find(active_with.begin(), active_with.end(), navy_index);
        const bool was = it != active_with.end();
        if (inside == was) return;
        if (inside) {
            active_with.push_back(navy_index);
        } else {
            active_with.erase(it);
        }
        events.push_back({kind, inside, scenario.agents[subject].id, scenario.agents[navy_index].id, d, v});
    }

    void step() {
        events.clear();
        const double now_s = static_cast<double>(frame) * dt_s;
        apply_due_orders(now_s);
        {
            std::lock_guard lock(command_mutex);
            for (auto& [i, c] : pending) apply(i, c);
            pending.clear();
        }
        for (std::size_t i = 0; i < states.size(); ++i) integrate(i);
        ++frame;
        detect_collisions();
        check_rules();
    }
};

World::World(Scenario scenario) : impl_(std::make_unique<Impl>(std::move(scenario))) {}
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;
World::~World() = default;

bool World::command(std::uint32_t agent_id, const Command& command) {
    const auto i = index_of(agent_id);
    if (!i) return false;
    if (!std::all_of(command.waypoints.begin(), command.waypoints.end(), finite)) return false;
    if (command.heading_rad && !std::isfinite(*command.heading_rad)) return false;
    if (command.speed_mps && !(std::isfinite(*command.speed_mps) && *command.speed_mps >= 0.0)) return false;
    std::lock_guard lock(impl_->command_mutex);
    impl_->pending.emplace_back(*i, command);
    return true;
}

void World::step() { impl_->step(); }
std::uint64_t World::frame() const { return impl_->frame; }
double World::sim_time_s() const { return static_cast<double>(impl_->frame) * impl_->dt_s; }
double World::time_step_s() const { return impl_->dt_s; }
const Scenario& World::scenario() const { return impl_->scenario; }
std::span<const AgentState> World::states() const { return impl_->states; }
std::span<const Event> World::events() const { return impl_->events; }

std::optional<std::size_t> World::index_of(std::uint32_t agent_id) const {
    const auto it = impl_->index.find(agent_id);
    if (it == impl_->index.end()) return std::nullopt;
    return it->second;
}

std::uint64_t World::state_hash() const {
    std::uint64_t hash = 0xcbf29ce484222325ULL;
    for (const AgentState& s : impl_->states) {
        hash = fnv1a(hash, s.position.x_m);
        hash = fnv1a(hash, s.position.y_m);
        hash = fnv1a(hash, s.heading_rad);
        hash = fnv1a(hash, s.speed_mps);
    }
    return hash;
}

Scenario World::snapshot() const {
    const Impl& w = *impl_;
    Scenario s = w.scenario;
    const double now_s = sim_time_s();
    s.duration_s = s.duration_s > 0.0 ? std::max(0.0, s.duration_s - now_s) : 0.0;
    s.plans.clear();
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
        AgentSpec& a = s.agents[i];
        const AgentState& st = w.states[i];
        const Navigation& n = w.nav[i];
        a.start_position = st.position;
        a.start_heading_deg = rad_to_deg(st.heading_rad);
        a.start_speed_mps = std::min(st.speed_mps, a.max_speed_mps);
        AgentPlan plan;
        plan.agent = a.id;
        Order current;
        current.speed_mps = std::clamp(n.desired_speed_mps, 0.0, a.max_speed_mps);
        if (!n.route.empty()) {
            current.waypoints.assign(n.route.begin() + static_cast<std::ptrdiff_t>(n.next), n.route.end());
            if (n.loop)
                current.waypoints.insert(current.waypoints.end(), n.route.begin(),
                                         n.route.begin() + static_cast<std::ptrdiff_t>(n.next));
            current.loop = n.loop;
        } else if (n.hold_heading_rad) {
            current.heading_deg = rad_to_deg(*n.hold_heading_rad);
        }
        plan.orders.push_back(current);
        if (const AgentPlan* scripted = w.plan_of[i]; scripted != nullptr && n.running_behaviour) {
            Order o = scripted->orders[*n.running_behaviour];  // the behaviour goes on from here
            o.at_s = 0.0;
            plan.orders.push_back(std::move(o));
        }
        if (const AgentPlan* scripted = w.plan_of[i]) {
            for (std::size_t k = n.next_order; k < scripted->orders.size(); ++k) {
                Order o = scripted->orders[k];
                o.at_s = std::max(0.0, o.at_s - now_s);
                plan.orders.push_back(std::move(o));
            }
        }
        s.plans.push_back(std::move(plan));
    }
    return s;
}

}  // namespace navint::sim
