#include "navint/behaviours/behaviours.hpp"

#include "navint/common/error.hpp"

#include <algorithm>
#include <cmath>

namespace navint::behaviours {

namespace {

/// Starboard normal of a nautical heading: (cos h, -sin h).
Vec2 starboard(double heading_rad) { return {std::cos(heading_rad), -std::sin(heading_rad)}; }

double cruise(const BehaviourSpec& spec, const AgentSpec& actor, double fraction) {
    return spec.speed_mps.value_or(actor.max_speed_mps * fraction);
}

double lookahead_m(const AgentSpec& actor) { return std::max(150.0, 4.0 * actor.length_m); }

/// Keeps station on a moving point: line-of-sight guidance onto the point's track, speed from how far
/// the point is ahead along it.
Steer track_point(const ShipState& self, const AgentSpec& actor, Vec2 point, Vec2 point_velocity,
                  double max_speed_mps) {
    const double point_speed = norm(point_velocity);
    const Vec2 to_point = point - self.position;
    const double range = norm(to_point);
    Steer s;
    if (point_speed < 0.1 || range > 6.0 * lookahead_m(actor)) {
        // Far away or the point is still: head straight for it, slowing down on arrival.
        s.heading_rad = range > 1.0 ? bearing_rad(self.position, point) : self.heading_rad;
        s.speed_mps = std::clamp(0.02 * range + point_speed, 0.0, max_speed_mps);
        return s;
    }
    const Vec2 dir = point_velocity * (1.0 / point_speed);
    s.heading_rad = line_of_sight_heading(self.position, point, dir, lookahead_m(actor));
    const double along = dot(to_point, dir);  // > 0: the point is ahead, speed up
    s.speed_mps = std::clamp(point_speed + 0.02 * along, 0.0, max_speed_mps);
    return s;
}

/// Keeps station `range_m` from the target on our side of it (after an approach or an intercept).
Steer keep_station(const ShipState& self, const AgentSpec& actor, const ShipState& target, double range_m) {
    const Vec2 from_target = self.position - target.position;
    const double range = norm(from_target);
    const Vec2 u = range > 1e-6 ? from_target * (1.0 / range) : heading_vector(target.heading_rad);
    return track_point(self, actor, target.position + u * range_m, target.velocity(), actor.max_speed_mps);
}

/// Pass and overtake: line-of-sight guidance onto the track offset from the target's, opposite
/// (pass) or the same (overtake) course; complete once clear of the target.
class OffsetTrack final : public Behaviour {
public:
    OffsetTrack(const BehaviourSpec& spec, const AgentSpec& actor, bool same_course)
        : spec_(spec), actor_(actor), same_course_(same_course) {}
    std::optional<Steer> update(const ShipState& self, const Situation& situation) override {
        const ShipState* target = situation.find(spec_.target);
        if (target == nullptr) return std::nullopt;
        const Vec2 t_hat = heading_vector(target->heading_rad);
        const double along = dot(self.position - target->position, t_hat);  // actor ahead of the target: > 0
        const double clear_m = std::max({200.0, std::abs(spec_.offset_m), 2.0 * actor_.length_m});
        if (!complete() && (same_course_ ? along > clear_m : along < -clear_m)) mark_complete();
        Steer s;
        if (complete()) {
            s.heading_rad = self.heading_rad;  // carry on
            s.speed_mps = same_course_ ? overtaking_speed(*target) : cruise(spec_, actor_, 0.7);
            return s;
        }
        const Vec2 line_point = target->position + starboard(target->heading_rad) * spec_.offset_m;
        const Vec2 dir = same_course_ ? t_hat : t_hat * -1.0;
        s.heading_rad = line_of_sight_heading(self.position, line_point, dir, lookahead_m(actor_));
        s.speed_mps = same_course_ ? overtaking_speed(*target) : cruise(spec_, actor_, 0.7);
        return s;
    }

private:
    double overtaking_speed(const ShipState& target) const {
        return std::min(actor_.max_speed_mps, spec_.speed_mps.value_or(target.speed_mps + 3.0));
    }
    BehaviourSpec spec_;
    AgentSpec actor_;
    bool same_course_;
};

/// Follow and group join: keep a slot `distance_m` astern of the target (the leader) and
/// `offset_m` to its starboard (follow: no offset).
class Formation final : public Behaviour {
public:
    Formation(const BehaviourSpec& spec, const AgentSpec& actor) : spec_(spec), actor_(actor) {}
    std::optional<Steer> update(const ShipState& self, const Situation& situation) override {
        const ShipState* leader = situation.find(spec_.target);
        if (leader == nullptr) return std::nullopt;
        const Vec2 slot = leader->position - heading_vector(leader->heading_rad) * spec_.distance_m +
                          starboard(leader->heading_rad) * spec_.offset_m;
        return track_point(self, actor_, slot, leader->velocity(), cruise(spec_, actor_, 1.0));
    }

private:
    BehaviourSpec spec_;
    AgentSpec actor_;
};

/// Approach and intercept: close on the target until within `stop_range_m`, then keep station
/// there. An approach heads for where the target is (pure pursuit); an intercept for where it will
/// meet it (lead pursuit: constant bearing, decreasing range).
class CloseIn final : public Behaviour {
public:
    CloseIn(std::uint32_t target, double speed_mps, double stop_range_m, bool lead, const AgentSpec& actor)
        : target_(target), speed_(speed_mps), stop_range_m_(stop_range_m), lead_(lead), actor_(actor) {}
    std::optional<Steer> update(const ShipState& self, const Situation& situation) override {
        const ShipState* target = situation.find(target_);
        if (target == nullptr) return std::nullopt;
        if (!complete() && distance(self.position, target->position) <= stop_range_m_) mark_complete();
        if (complete()) return keep_station(self, actor_, *target, stop_range_m_);  // arrived; a blockade holds
        const auto meet =
            lead_ ? intercept_point(self.position, speed_, target->position, target->velocity()) : std::nullopt;
        Steer s;
        s.heading_rad = bearing_rad(self.position, meet.value_or(target->position));
        s.speed_mps = speed_;
        return s;
    }

private:
    std::uint32_t target_;
    double speed_;
    double stop_range_m_;
    bool lead_;
    AgentSpec actor_;
};

class Hide final : public Behaviour {
public:
    Hide(const BehaviourSpec& spec, const AgentSpec& actor, const AgentSpec& shield)
        : spec_(spec),
          actor_(actor),
          half_length_m_(shield.length_m / 2.0),
          half_beam_m_(shield.beam_m / 2.0),
          margin_m_(actor.length_m / 2.0 + 25.0) {}
    std::optional<Steer> update(const ShipState& self, const Situation& situation) override {
        const ShipState* watcher = situation.find(spec_.target);
        const ShipState* shield = situation.find(spec_.shield);
        if (watcher == nullptr || shield == nullptr) return std::nullopt;
        const Vec2 away = shield->position - watcher->position;
        const double d = norm(away);
        const Vec2 u = d > 1e-6 ? away * (1.0 / d) : starboard(shield->heading_rad);
        // Just outside the shield's hull on the far side from the watcher: where the ray from the
        // hull's centre along u leaves its length × beam rectangle, plus a margin.
        const double along = std::abs(dot(u, heading_vector(shield->heading_rad)));
        const double across = std::abs(dot(u, starboard(shield->heading_rad)));
        const double to_edge =
            std::min(along > 1e-9 ? half_length_m_ / along : 1e12, across > 1e-9 ? half_beam_m_ / across : 1e12);
        const Vec2 spot = shield->position + u * (to_edge + margin_m_);
        return track_point(self, actor_, spot, shield->velocity(), cruise(spec_, actor_, 1.0));
    }

private:
    BehaviourSpec spec_;
    AgentSpec actor_;
    double half_length_m_;
    double half_beam_m_;
    double margin_m_;
};

/// Loiter and transit: a route given once.
class Route final : public Behaviour {
public:
    Route(std::vector<Vec2> waypoints, bool loop, double speed_mps) {
        steer_.waypoints = std::move(waypoints);
        steer_.loop = loop;
        steer_.speed_mps = speed_mps;
    }
    std::optional<Steer> update(const ShipState& /*self*/, const Situation& /*situation*/) override { return steer_; }

private:
    Steer steer_;
};

std::vector<Vec2> circle(Vec2 centre, double radius_m) {
    std::vector<Vec2> points;
    for (int k = 0; k < 8; ++k) {
        const double a = kTwoPi * k / 8.0;
        points.push_back({centre.x_m + radius_m * std::sin(a), centre.y_m + radius_m * std::cos(a)});
    }
    return points;
}

}  // namespace

Situation::Situation(double sim_time_s, std::span<const ShipState> ships) : sim_time_s_(sim_time_s), ships_(ships) {
    index_.reserve(ships.size());
    for (std::size_t i = 0; i < ships.size(); ++i) index_.emplace_back(ships[i].id, i);
    std::sort(index_.begin(), index_.end());
}

const ShipState* Situation::find(std::uint32_t id) const {
    const auto it = std::lower_bound(index_.begin(), index_.end(), std::pair{id, std::size_t{0}});
    if (it == index_.end() || it->first != id) return nullptr;
    return &ships_[it->second];
}

double line_of_sight_heading(Vec2 self, Vec2 point, Vec2 direction, double lookahead_m) {
    const double s = dot(self - point, direction);
    const Vec2 aim = point + direction * (s + lookahead_m);
    return bearing_rad(self, aim);
}

std::optional<Vec2> intercept_point(Vec2 self, double speed_mps, Vec2 target, Vec2 target_velocity) {
    // |r + v τ| = s τ  →  (v·v − s²) τ² + 2 (r·v) τ + r·r = 0, smallest τ > 0.
    const Vec2 r = target - self;
    const double a = dot(target_velocity, target_velocity) - speed_mps * speed_mps;
    const double b = 2.0 * dot(r, target_velocity);
    const double c = dot(r, r);
    double tau = -1.0;
    if (std::abs(a) < 1e-9) {
        if (b < 0.0) tau = -c / b;
    } else {
        const double disc = b * b - 4.0 * a * c;
        if (disc >= 0.0) {
            const double sq = std::sqrt(disc);
            const double t1 = (-b - sq) / (2.0 * a);
            const double t2 = (-b + sq) / (2.0 * a);
            const double lo = std::min(t1, t2);
            const double hi = std::max(t1, t2);
            tau = lo > 0.0 ? lo : hi;
        }
    }
    if (!(tau > 0.0)) return std::nullopt;
    return target + target_velocity * tau;
}

std::unique_ptr<Behaviour> make_behaviour(const BehaviourSpec& spec, const AgentSpec& actor, const Scenario& scenario) {
    auto agent = [&](std::uint32_t id) -> const AgentSpec& {
        const AgentSpec* a = scenario.find_agent(id);
        if (a == nullptr)
            throw Error("behaviour of agent " + std::to_string(actor.id) + ": no agent " + std::to_string(id));
        return *a;
    };
    switch (spec.kind) {
        case Intention::approach:
            agent(spec.target);
            return std::make_unique<CloseIn>(spec.target, cruise(spec, actor, 0.8), spec.distance_m, false, actor);
        case Intention::pass:
            agent(spec.target);
            return std::make_unique<OffsetTrack>(spec, actor, false);
        case Intention::overtake:
            agent(spec.target);
            return std::make_unique<OffsetTrack>(spec, actor, true);
        case Intention::follow:
            agent(spec.target);
            return std::make_unique<Formation>(spec, actor);
        case Intention::intercept: {
            // Contact: half the two hulls plus a margin.
            const double contact_m = (actor.length_m + agent(spec.target).length_m) / 2.0 + 30.0;
            return std::make_unique<CloseIn>(spec.target, cruise(spec, actor, 1.0), contact_m, true, actor);
        }
        case Intention::hide:
            agent(spec.target);
            return std::make_unique<Hide>(spec, actor, agent(spec.shield));
        case Intention::group_join:
            agent(spec.target);
            return std::make_unique<Formation>(spec, actor);
        case Intention::loiter:
            return std::make_unique<Route>(circle(spec.centre, spec.radius_m), true, cruise(spec, actor, 0.3));
        case Intention::transit:
            return std::make_unique<Route>(spec.waypoints, spec.loop, cruise(spec, actor, 0.7));
    }
    throw Error("unknown behaviour kind");
}

Director::Director(Scenario scenario) : scenario_(std::move(scenario)), dt_s_(scenario_.time_step_s()) {
    for (const AgentPlan& plan : scenario_.plans) {
        const bool any =
            std::any_of(plan.orders.begin(), plan.orders.end(), [](const Order& o) { return o.behaviour.has_value(); });
        if (!any) continue;
        Running r;
        r.spec = scenario_.find_agent(plan.agent);
        if (r.spec == nullptr) throw Error("plan for unknown agent " + std::to_string(plan.agent));
        r.plan = &plan;
        agents_.emplace(plan.agent, std::move(r));
    }
}

void Director::resend(std::uint32_t agent) {
    if (const auto it = agents_.find(agent); it != agents_.end()) it->second.last_sent.reset();
}

void Director::close_label(Running& r, double at_s) {
    if (!r.label) return;
    labels_[*r.label].end_s = at_s;
    r.label.reset();
    labels_changed_ = true;
}

const std::vector<AgentCommand>& Director::update(double sim_time_s, std::span<const ShipState> ships) {
    changed_.clear();
    labels_changed_ = false;
    const Situation situation(sim_time_s, ships);
    for (auto& [id, r] : agents_) {
        // Orders due now (the same half-step slack as the simulator's own order handling).
        while (r.next_order < r.plan->orders.size() && r.plan->orders[r.next_order].at_s <= sim_time_s + dt_s_ / 2.0) {
            const Order& order = r.plan->orders[r.next_order++];
            close_label(r, sim_time_s);
            r.behaviour.reset();
            r.last_sent.reset();
            if (!order.behaviour) continue;  // a plain order: the simulator applies it itself
            r.behaviour = make_behaviour(*order.behaviour, *r.spec, scenario_);
            const std::uint32_t target =
                order.behaviour->kind == Intention::loiter || order.behaviour->kind == Intention::transit
                    ? 0
                    : order.behaviour->target;
            labels_.push_back({id, target, order.behaviour->kind, sim_time_s, std::nullopt});
            r.label = labels_.size() - 1;
            labels_changed_ = true;
        }
        if (!r.behaviour) continue;
        const ShipState* self = situation.find(id);
        if (self == nullptr) continue;
        auto steer = r.behaviour->update(*self, situation);
        if (r.behaviour->complete()) close_label(r, sim_time_s);
        if (!steer) continue;
        if (steer->heading_rad) *steer->heading_rad = wrap_two_pi(*steer->heading_rad);
        // Only what changed goes out: over DDS and in-process alike.
        const bool same =
            r.last_sent && r.last_sent->waypoints == steer->waypoints && r.last_sent->loop == steer->loop &&
            r.last_sent->heading_rad.has_value() == steer->heading_rad.has_value() &&
            r.last_sent->speed_mps.has_value() == steer->speed_mps.has_value() &&
            (!steer->heading_rad || std::abs(wrap_pi(*r.last_sent->heading_rad - *steer->heading_rad)) < 1e-4) &&
            (!steer->speed_mps || std::abs(*r.last_sent->speed_mps - *steer->speed_mps) < 1e-3);
        if (same) continue;
        r.last_sent = *steer;
        changed_.push_back({id, *steer});
    }
    return changed_;
}

}  // namespace navint::behaviours
