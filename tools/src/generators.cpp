#include "generators.hpp"

#include "navint/common/error.hpp"
#include "navint/common/random.hpp"
#include "navint/simulator/runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace navint::tools {

namespace {

/// The platform-independent generator, plus rounding to a centimetre / a hundredth so files stay readable.
class Random : public SplitMix64 {
public:
    using SplitMix64::SplitMix64;
    double nice(double lo, double hi) { return std::round(uniform(lo, hi) * 100.0) / 100.0; }
};

AgentSpec make_ship(std::uint32_t id, const std::string& name, AgentClass cls, Random& rng) {
    AgentSpec a;
    a.id = id;
    a.name = name;
    a.agent_class = cls;
    a.length_m = rng.nice(30.0, 120.0);
    a.beam_m = std::round(a.length_m / 6.0 * 100.0) / 100.0;
    a.max_speed_mps = rng.nice(11.0, 14.0);
    a.max_accel_mps2 = rng.nice(0.15, 0.4);
    a.max_turn_rate_deg_s = rng.nice(3.0, 6.0);
    return a;
}

/// Position in the target's frame: `along` metres ahead of the target, `across` to its starboard.
Vec2 relative(double target_heading_rad, double along, double across) {
    const Vec2 ahead = heading_vector(target_heading_rad);
    const Vec2 starboard{std::cos(target_heading_rad), -std::sin(target_heading_rad)};
    return ahead * along + starboard * across;
}

double round2(double v) { return std::round(v * 100.0) / 100.0; }

}  // namespace

std::vector<Intention> generated_intentions() {
    return {Intention::approach, Intention::pass, Intention::overtake, Intention::follow, Intention::intercept};
}

std::string generated_file_name(Intention intention, std::uint64_t seed) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_%06llu.json", std::string(to_string(intention)).c_str(),
                  static_cast<unsigned long long>(seed));
    return name;
}

Scenario generate_scenario(Intention intention, std::uint64_t seed) {
    if (!is_low_level(intention)) {
        throw ConfigError("no generator for '" + std::string(to_string(intention)) +
                          "' (generators exist for approach, pass, overtake, follow, intercept)");
    }
    // One stream per (intention, seed): the same seed gives unrelated scenarios for two intentions.
    Random rng(seed * 0x100000001b3ULL + static_cast<std::uint64_t>(intention) + 1);
    Scenario s;
    s.name = std::string(to_string(intention)) + "-" + std::to_string(seed);
    s.description =
        "Generated: ship 2 " + std::string(to_string(intention)) + "s ship 1 (seed " + std::to_string(seed) + ")";
    s.seed = seed;
    s.bounds_min = {-20000.0, -20000.0};
    s.bounds_max = {20000.0, 20000.0};

    AgentSpec target = make_ship(1, "target", AgentClass::merchant, rng);
    const double target_heading_deg = rng.nice(0.0, 360.0);
    const double th = deg_to_rad(target_heading_deg);
    target.start_position = {0.0, 0.0};
    target.start_heading_deg = target_heading_deg;
    target.start_speed_mps = rng.nice(3.0, 6.0);

    const AgentClass actor_class = std::array{AgentClass::merchant, AgentClass::fishing, AgentClass::small_boat,
                                              AgentClass::passenger}[rng.next() % 4];
    AgentSpec actor = make_ship(2, "actor", actor_class, rng);
    BehaviourSpec b;
    b.kind = intention;
    b.target = 1;
    Vec2 at;
    double heading_deg = 0.0;
    double speed = 0.0;
    switch (intention) {
        case Intention::approach: {
            const double range = rng.uniform(1500.0, 3500.0);
            const double bearing = rng.uniform(0.0, kTwoPi);
            at = Vec2{std::sin(bearing), std::cos(bearing)} * range;
            heading_deg = rad_to_deg(wrap_two_pi(bearing + std::numbers::pi + deg_to_rad(rng.uniform(-60.0, 60.0))));
            speed = rng.nice(4.0, 8.0);
            // Fast enough to close from astern too.
            b.speed_mps = rng.nice(std::max(speed, target.start_speed_mps + 4.5), actor.max_speed_mps);
            b.distance_m = rng.nice(100.0, 250.0);
            break;
        }
        case Intention::pass: {
            b.offset_m = rng.sign() * rng.nice(100.0, 400.0);
            at = relative(th, rng.uniform(3000.0, 5000.0), b.offset_m + rng.uniform(-300.0, 300.0));
            heading_deg = wrap_two_pi(th + std::numbers::pi + deg_to_rad(rng.uniform(-20.0, 20.0)));
            heading_deg = rad_to_deg(heading_deg);
            speed = rng.nice(4.0, 9.0);
            b.speed_mps = speed;
            break;
        }
        case Intention::overtake: {
            b.offset_m = rng.sign() * rng.nice(100.0, 300.0);
            at = relative(th, -rng.uniform(1000.0, 2000.0), b.offset_m + rng.uniform(-200.0, 200.0));
            heading_deg = rad_to_deg(wrap_two_pi(th + deg_to_rad(rng.uniform(-15.0, 15.0))));
            b.speed_mps = round2(std::min(actor.max_speed_mps, target.start_speed_mps + rng.uniform(3.0, 5.0)));
            speed = *b.speed_mps;
            break;
        }
        case Intention::follow: {
            // Already near the station astern: a ship still closing from far behind at full speed is
            // approaching, not yet following, and labelling that phase "follow" would teach the
            // follow model an approach from astern.
            b.distance_m = rng.nice(200.0, 500.0);
            at = relative(th, -b.distance_m * rng.uniform(1.0, 1.6), rng.uniform(-150.0, 150.0));
            heading_deg = rad_to_deg(wrap_two_pi(th + deg_to_rad(rng.uniform(-15.0, 15.0))));
            speed = round2(target.start_speed_mps + rng.uniform(-0.5, 1.0));
            break;
        }
        case Intention::intercept: {
            const double range = rng.uniform(2500.0, 4500.0);
            // From ahead (but not dead ahead, where it is a head-on approach) or abeam: an intercept
            // from astern would be indistinguishable from a chase.
            const double rel_bearing = rng.sign() * deg_to_rad(rng.uniform(10.0, 150.0));
            at = heading_vector(th + rel_bearing) * range;
            heading_deg = rad_to_deg(wrap_two_pi(bearing_rad(at, {0, 0}) + deg_to_rad(rng.uniform(-45.0, 45.0))));
            speed = rng.nice(5.0, 9.0);
            b.speed_mps = rng.nice(std::max(speed, target.start_speed_mps + 3.0), actor.max_speed_mps);
            break;
        }
        default:
            break;
    }
    if (intention == Intention::intercept && rng.uniform(0.0, 1.0) < 0.5) {
        // Half the intercepts get under way for it: they start at up to 30% of their speed (boats
        // lying in wait, loitering) and speed up onto the lead course. Else the only ships in the
        // training set that change speed early would be the backgrounds', and a boat gathering way
        // toward its target would not look like an intercept until it was up to speed.
        speed = round2(speed * rng.uniform(0.0, 0.3));
    }
    actor.start_position = {round2(at.x_m), round2(at.y_m)};
    actor.start_heading_deg = round2(heading_deg);
    actor.start_speed_mps = std::clamp(speed, 0.0, actor.max_speed_mps);
    s.agents = {target, actor};
    Order order;
    order.behaviour = b;
    s.plans.push_back({2, {order}});

    // Run it once to find when the behaviour completes (follow never does: it runs 10 minutes).
    constexpr double kLongest_s = 1200.0;
    s.duration_s = kLongest_s;
    sim::Runner runner(s);
    const auto frames = static_cast<std::uint64_t>(kLongest_s * s.physics_hz);
    std::optional<double> ended;
    for (std::uint64_t i = 0; i < frames; ++i) {
        runner.step();
        const auto& labels = runner.director().labels();
        if (!labels.empty() && labels[0].end_s) {
            ended = labels[0].end_s;
            break;
        }
        if (intention == Intention::follow && runner.world().sim_time_s() >= 600.0) break;
    }
    // Approach and intercept end when they arrive; pass and overtake show half a minute of drawing
    // clear, which is what tells them apart from the others.
    const double tail_s = intention == Intention::pass || intention == Intention::overtake ? 30.0 : 5.0;
    s.duration_s = ended ? std::ceil(*ended) + tail_s : std::min(kLongest_s, std::ceil(runner.world().sim_time_s()));
    TruthLabel truth;
    truth.actor = 2;
    truth.target = 1;
    truth.intention = intention;
    truth.start_s = 0.0;
    truth.end_s = ended ? *ended : s.duration_s;
    s.truth = {truth};
    return s;
}

Scenario generate_background(std::uint64_t seed) {
    Random rng(seed * 0x100000001b3ULL + 977);
    Scenario s;
    s.name = "background-" + std::to_string(seed);
    s.description = "Generated: two ships with no intention toward each other (seed " + std::to_string(seed) + ")";
    s.seed = seed;
    s.bounds_min = {-20000.0, -20000.0};
    s.bounds_max = {20000.0, 20000.0};
    s.duration_s = 600.0;
    AgentSpec one = make_ship(1, "ship one", AgentClass::merchant, rng);
    one.start_heading_deg = rng.nice(0.0, 360.0);
    one.start_speed_mps = rng.nice(2.0, 7.0);
    AgentSpec two = make_ship(2, "ship two", AgentClass::fishing, rng);
    // Every other pair is crossing traffic: ship two holds a course across ship one's and closes at
    // a steady bearing, but would pass 600 m to 3 km off (what harbour lanes are full of, and what
    // an intercept looks like from afar before it turns onto a collision course). It ends at the
    // closest point: what follows, two ships drawing apart, the other pairs show.
    const bool crossing = seed % 2 == 0;
    if (crossing) {
        two.start_speed_mps = rng.nice(2.0, std::min(10.0, two.max_speed_mps));
        const double h1 = deg_to_rad(one.start_heading_deg);
        const double h2 = h1 + rng.sign() * deg_to_rad(rng.uniform(40.0, 140.0));
        two.start_heading_deg = round2(rad_to_deg(wrap_two_pi(h2)));
        const Vec2 relative_velocity = heading_vector(deg_to_rad(two.start_heading_deg)) * two.start_speed_mps -
                                       heading_vector(h1) * one.start_speed_mps;
        const double vr = std::max(0.5, norm(relative_velocity));
        const Vec2 along = relative_velocity * (1.0 / vr);
        const Vec2 across{along.y_m, -along.x_m};
        const double t_cpa = std::round(rng.uniform(150.0, 450.0));
        const Vec2 at = across * (rng.sign() * rng.uniform(600.0, 3000.0)) - relative_velocity * t_cpa;
        two.start_position = {round2(at.x_m), round2(at.y_m)};
        s.duration_s = t_cpa;
    } else {
        const double range = rng.uniform(1500.0, 5000.0);
        const double bearing = rng.uniform(0.0, kTwoPi);
        two.start_position = {round2(range * std::sin(bearing)), round2(range * std::cos(bearing))};
        two.start_heading_deg = rng.nice(0.0, 360.0);
        two.start_speed_mps = rng.nice(1.0, 8.0);
    }
    s.agents = {one, two};
    // Half the pairs get under way at the start: each ship from 10-60% of its speed up to it, on its
    // course (ships leaving an anchorage, a fishing ground, a harbour). Without them the only ships
    // in the training set that gather way would be the intercepts that do, and every ship getting
    // under way toward a naval vessel would look like one (Hormuz's trawlers, its speedboats).
    const bool under_way = rng.uniform(0.0, 1.0) < 0.5;
    for (AgentSpec& a : s.agents) {
        AgentPlan plan;
        plan.agent = a.id;
        const double speed = a.start_speed_mps;
        if (under_way) {
            a.start_speed_mps = round2(speed * rng.uniform(0.1, 0.6));
            Order go;
            go.at_s = 0.0;
            go.speed_mps = speed;
            go.heading_deg = a.start_heading_deg;
            plan.orders.push_back(go);
        }
        if (!crossing) {  // else straight courses
            Order turn;
            turn.at_s = std::round(rng.uniform(100.0, 400.0));
            turn.heading_deg = rng.nice(0.0, 360.0);
            turn.speed_mps = round2(std::min(a.max_speed_mps, speed * rng.uniform(0.6, 1.4)));
            plan.orders.push_back(turn);
        }
        if (!plan.orders.empty()) s.plans.push_back(std::move(plan));
    }
    TruthLabel truth;
    truth.actor = 2;
    truth.intention = Intention::transit;
    truth.start_s = 0.0;
    truth.end_s = s.duration_s;
    s.truth = {truth};
    return s;
}

}  // namespace navint::tools
