#include "navint/common/scenario.hpp"

#include "navint/common/ais.hpp"

#include "navint/common/json_reader.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <map>

namespace navint {

namespace {

constexpr std::array<std::pair<AgentClass, std::string_view>, 9> kClassNames{{
    {AgentClass::unknown, "unknown"},
    {AgentClass::navy, "navy"},
    {AgentClass::merchant, "merchant"},
    {AgentClass::tanker, "tanker"},
    {AgentClass::passenger, "passenger"},
    {AgentClass::fishing, "fishing"},
    {AgentClass::small_boat, "small_boat"},
    {AgentClass::tug, "tug"},
    {AgentClass::pleasure, "pleasure"},
}};

constexpr int kFormatVersion = 1;

std::string fmt_number(double v) { return nlohmann::json(v).dump(); }

bool inside_bounds(const Scenario& s, Vec2 p) {
    return p.x_m >= s.bounds_min.x_m && p.x_m <= s.bounds_max.x_m && p.y_m >= s.bounds_min.y_m &&
           p.y_m <= s.bounds_max.y_m;
}

std::string describe_point(Vec2 p) { return "[" + fmt_number(p.x_m) + ", " + fmt_number(p.y_m) + "]"; }

double positive(JsonObject& o, std::string_view key) {
    const double v = o.number(key);
    if (!(v > 0.0)) o.fail(key, "must be > 0, got " + fmt_number(v));
    return v;
}

/// `geo`: where the outline may be given in degrees ("outline_deg": [longitude, latitude] pairs).
LandMass parse_land(const nlohmann::json& value, const std::string& ptr, const std::string& file, std::size_t index,
                    const ais::Projection* geo) {
    JsonObject o(value, ptr, file);
    LandMass land;
    land.name = o.string_or("name", "land " + std::to_string(index));
    const bool degrees = o.has("outline_deg");
    if (degrees && geo == nullptr) o.fail("outline_deg", "needs an \"ais\" section with an origin");
    const std::string key = degrees ? "outline_deg" : "outline";
    const auto& outline = o.array(key);
    for (std::size_t i = 0; i < outline.size(); ++i) {
        const Vec2 p = json_point(outline[i], o.pointer(key) + "/" + std::to_string(i), file);
        if (degrees && !(std::abs(p.x_m) <= 180.0 && std::abs(p.y_m) <= 90.0))
            o.fail(key, "point " + std::to_string(i) + " is not a longitude and latitude");
        land.outline.push_back(degrees ? geo->to_local(p.y_m, p.x_m) : p);
    }
    if (land.outline.size() < 3) {
        o.fail(key, "a polygon needs at least 3 points, got " + std::to_string(land.outline.size()));
    }
    if (const auto hit = find_self_intersection(land.outline)) {
        o.fail(key, "polygon intersects itself: edge " + std::to_string(hit->first) + " crosses edge " +
                        std::to_string(hit->second));
    }
    if (std::abs(signed_area(land.outline)) <= 0.0) o.fail(key, "polygon has zero area");
    o.finish();
    return land;
}

AgentSpec parse_agent(const nlohmann::json& value, const std::string& ptr, const std::string& file) {
    JsonObject o(value, ptr, file);
    AgentSpec a;
    a.id = static_cast<std::uint32_t>(o.unsigned_integer("id", UINT32_MAX));
    a.name = o.string("name");
    const std::string cls = o.string("class");
    const auto parsed = agent_class_from_string(cls);
    if (!parsed) o.fail("class", "unknown class '" + cls + "' (expected one of " + agent_class_names() + ")");
    a.agent_class = *parsed;
    a.length_m = positive(o, "length_m");
    a.beam_m = o.has("beam_m") ? positive(o, "beam_m") : a.length_m / 6.0;
    a.max_speed_mps = positive(o, "max_speed_mps");
    a.max_accel_mps2 = positive(o, "max_accel_mps2");
    a.max_turn_rate_deg_s = positive(o, "max_turn_rate_deg_s");
    JsonObject start = o.object("start");
    a.start_position = start.point("position");
    a.start_heading_deg = start.number_or("heading_deg", 0.0);
    a.start_speed_mps = start.number_or("speed_mps", 0.0);
    if (a.start_speed_mps < 0.0 || a.start_speed_mps > a.max_speed_mps) {
        start.fail("speed_mps", "must be within [0, max_speed_mps = " + fmt_number(a.max_speed_mps) + "], got " +
                                    fmt_number(a.start_speed_mps));
    }
    start.finish();
    o.finish();
    return a;
}

BehaviourSpec parse_behaviour(JsonObject o, const AgentSpec& agent, const Scenario& s) {
    BehaviourSpec b;
    const std::string type = o.string("type");
    const auto kind = intention_from_string(type);
    if (!kind) o.fail("type", "unknown behaviour '" + type + "' (expected one of " + intention_names() + ")");
    b.kind = *kind;
    auto agent_ref = [&](std::string_view key) {
        const auto id = static_cast<std::uint32_t>(o.unsigned_integer(key, UINT32_MAX));
        if (s.find_agent(id) == nullptr) o.fail(key, "no agent with id " + std::to_string(id));
        if (id == agent.id) o.fail(key, "an agent cannot " + type + " itself");
        return id;
    };
    const bool needs_target = b.kind != Intention::loiter && b.kind != Intention::transit;
    if (needs_target) b.target = agent_ref("target");
    if (b.kind == Intention::hide) {
        b.shield = agent_ref("shield");
        if (b.shield == b.target) o.fail("shield", "the shield must differ from the watcher (target)");
    }
    b.speed_mps = o.optional_number("speed_mps");
    if (b.speed_mps && (*b.speed_mps <= 0.0 || *b.speed_mps > agent.max_speed_mps)) {
        o.fail("speed_mps", "must be within (0, max_speed_mps = " + fmt_number(agent.max_speed_mps) + "] of agent " +
                                std::to_string(agent.id) + ", got " + fmt_number(*b.speed_mps));
    }
    const bool lateral = b.kind == Intention::pass || b.kind == Intention::overtake || b.kind == Intention::group_join;
    if (lateral) b.offset_m = o.number_or("offset_m", b.kind == Intention::group_join ? 0.0 : 150.0);
    const bool astern = b.kind == Intention::follow || b.kind == Intention::group_join || b.kind == Intention::approach;
    if (astern) {
        b.distance_m = o.number_or("distance_m", b.kind == Intention::approach ? 150.0 : 300.0);
        if (b.distance_m < 0.0) o.fail("distance_m", "must be >= 0, got " + fmt_number(b.distance_m));
    }
    if (b.kind == Intention::loiter) {
        b.centre = o.point("centre");
        b.radius_m = o.number("radius_m");
        if (!(b.radius_m > 0.0)) o.fail("radius_m", "must be > 0, got " + fmt_number(b.radius_m));
    }
    if (b.kind == Intention::transit) {
        const auto& wps = o.array("waypoints");
        for (std::size_t i = 0; i < wps.size(); ++i) {
            b.waypoints.push_back(json_point(wps[i], o.pointer("waypoints") + "/" + std::to_string(i), o.file()));
        }
        if (b.waypoints.empty()) o.fail("waypoints", "transit needs at least one waypoint");
        b.loop = o.boolean_or("loop", false);
    }
    o.finish();
    return b;
}

Order parse_order(const nlohmann::json& value, const std::string& ptr, const std::string& file, const AgentSpec& agent,
                  const Scenario& s) {
    JsonObject o(value, ptr, file);
    Order order;
    order.at_s = o.number_or("at_s", 0.0);
    if (order.at_s < 0.0) o.fail("at_s", "must be >= 0, got " + fmt_number(order.at_s));
    if (const nlohmann::json* wps = o.find("waypoints")) {
        if (!wps->is_array()) o.fail("waypoints", "expected an array of points, got " + json_type_name(*wps));
        for (std::size_t i = 0; i < wps->size(); ++i) {
            const std::string wp_ptr = o.pointer("waypoints") + "/" + std::to_string(i);
            const Vec2 p = json_point((*wps)[i], wp_ptr, file);
            if (!inside_bounds(s, p))
                throw FileError(file, wp_ptr, "waypoint " + describe_point(p) + " is outside the world bounds");
            order.waypoints.push_back(p);
        }
    }
    order.loop = o.boolean_or("loop", false);
    order.speed_mps = o.optional_number("speed_mps");
    if (order.speed_mps && (*order.speed_mps < 0.0 || *order.speed_mps > agent.max_speed_mps)) {
        o.fail("speed_mps", "must be within [0, max_speed_mps = " + fmt_number(agent.max_speed_mps) + "] of agent " +
                                std::to_string(agent.id) + ", got " + fmt_number(*order.speed_mps));
    }
    order.heading_deg = o.optional_number("heading_deg");
    if (order.heading_deg && !order.waypoints.empty()) {
        o.fail("heading_deg", "an order holds a heading or follows waypoints, not both");
    }
    if (o.has("behaviour")) {
        if (!order.waypoints.empty() || order.heading_deg || order.speed_mps || order.loop) {
            o.fail("behaviour", "an order starts a behaviour or gives waypoints/heading/speed, not both");
        }
        order.behaviour = parse_behaviour(o.object("behaviour"), agent, s);
    }
    if (order.loop && order.waypoints.empty()) o.fail("loop", "loop needs waypoints");
    if (order.waypoints.empty() && !order.speed_mps && !order.heading_deg && !order.behaviour) {
        o.fail("", "an order needs waypoints, speed_mps, heading_deg or a behaviour");
    }
    o.finish();
    return order;
}

}  // namespace

std::string_view to_string(AgentClass agent_class) {
    for (const auto& [cls, name] : kClassNames) {
        if (cls == agent_class) return name;
    }
    return "unknown";
}

std::optional<AgentClass> agent_class_from_string(std::string_view name) {
    for (const auto& [cls, cls_name] : kClassNames) {
        if (cls_name == name) return cls;
    }
    return std::nullopt;
}

std::string agent_class_names() {
    std::string names;
    for (const auto& [cls, name] : kClassNames) {
        if (!names.empty()) names += ", ";
        names += name;
    }
    return names;
}

const AgentSpec* Scenario::find_agent(std::uint32_t id) const {
    const auto it = std::find_if(agents.begin(), agents.end(), [id](const AgentSpec& a) { return a.id == id; });
    return it == agents.end() ? nullptr : &*it;
}

Scenario scenario_from_json(const nlohmann::json& document, const std::string& source) {
    JsonObject root(document, "", source);
    Scenario s;
    const auto version = root.unsigned_integer("navint_scenario");
    if (version != kFormatVersion) {
        root.fail("navint_scenario", "unsupported format version " + std::to_string(version) + " (this navint reads " +
                                         std::to_string(kFormatVersion) + ")");
    }
    s.name = root.string("name");
    s.description = root.string_or("description", "");
    s.physics_hz = root.number_or("physics_hz", 30.0);
    if (!(s.physics_hz > 0.0 && s.physics_hz <= 1000.0)) {
        root.fail("physics_hz", "must be within (0, 1000], got " + fmt_number(s.physics_hz));
    }
    s.duration_s = root.number_or("duration_s", 0.0);
    if (s.duration_s < 0.0) root.fail("duration_s", "must be >= 0, got " + fmt_number(s.duration_s));
    s.seed = root.unsigned_integer_or("seed", 0);

    std::optional<ais::Projection> geo;  // an AIS scenario's frame: its region and land may be in degrees
    bool bounds_from_region = false;
    if (root.has("ais")) {
        JsonObject ais = root.object("ais");
        AisSource a;
        a.file = ais.string("file");
        a.path = std::filesystem::path(a.file).is_absolute() ? std::filesystem::path(a.file)
                                                             : std::filesystem::path(source).parent_path() / a.file;
        std::error_code error;  // the non-throwing overload: a name too long for the system is just not there
        if (!std::filesystem::is_regular_file(a.path, error)) ais.fail("file", "no such file: " + a.path.string());
        if (ais.has("origin")) {
            JsonObject origin = ais.object("origin");
            a.origin_lat_deg = origin.number("lat_deg");
            a.origin_lon_deg = origin.number("lon_deg");
            if (!(std::abs(*a.origin_lat_deg) < 85.0)) origin.fail("lat_deg", "must be within (-85, 85)");
            if (!(std::abs(*a.origin_lon_deg) <= 180.0)) origin.fail("lon_deg", "must be within [-180, 180]");
            origin.finish();
            geo.emplace(*a.origin_lat_deg, *a.origin_lon_deg);
        }
        if (ais.has("region_deg")) {
            if (!a.origin_lat_deg) ais.fail("region_deg", "needs an origin");
            JsonObject region = ais.object("region_deg");
            const Vec2 lo = region.point("min"), hi = region.point("max");  // [longitude, latitude]
            if (!(lo.x_m < hi.x_m && lo.y_m < hi.y_m)) region.fail("max", "must be east and north of min");
            region.finish();
            const Vec2 sw = geo->to_local(lo.y_m, lo.x_m), ne = geo->to_local(hi.y_m, hi.x_m);
            const Vec2 nw = geo->to_local(hi.y_m, lo.x_m), se = geo->to_local(lo.y_m, hi.x_m);
            s.bounds_min = {std::min(sw.x_m, nw.x_m), std::min(sw.y_m, se.y_m)};
            s.bounds_max = {std::max(ne.x_m, se.x_m), std::max(ne.y_m, nw.y_m)};
            bounds_from_region = true;
        }
        a.start_s = ais.number_or("start_s", 0.0);
        if (a.start_s < 0.0) ais.fail("start_s", "must be >= 0");
        ais.finish();
        s.ais = std::move(a);
    }

    if (root.has("bounds") || !bounds_from_region) {
        JsonObject bounds = root.object("bounds");
        s.bounds_min = bounds.point("min");
        s.bounds_max = bounds.point("max");
        if (!(s.bounds_min.x_m < s.bounds_max.x_m && s.bounds_min.y_m < s.bounds_max.y_m)) {
            bounds.fail("max", "must be greater than min in both x and y");
        }
        bounds.finish();
    }

    if (root.has("rules")) {
        JsonObject rules = root.object("rules");
        s.rules.restricted_range_m = rules.number_or("restricted_range_m", s.rules.restricted_range_m);
        s.rules.wake_range_m = rules.number_or("wake_range_m", s.rules.wake_range_m);
        s.rules.wake_speed_mps = rules.number_or("wake_speed_mps", s.rules.wake_speed_mps);
        if (s.rules.restricted_range_m < 0.0) rules.fail("restricted_range_m", "must be >= 0");
        if (s.rules.wake_range_m < 0.0) rules.fail("wake_range_m", "must be >= 0");
        if (s.rules.wake_speed_mps < 0.0) rules.fail("wake_speed_mps", "must be >= 0");
        rules.finish();
    }

    if (const nlohmann::json* land = root.find("land")) {
        if (!land->is_array()) root.fail("land", "expected an array, got " + json_type_name(*land));
        for (std::size_t i = 0; i < land->size(); ++i) {
            s.land.push_back(parse_land((*land)[i], "/land/" + std::to_string(i), source, i, geo ? &*geo : nullptr));
        }
    }

    const auto& agents = root.array("agents");
    if (s.ais && !agents.empty()) root.fail("agents", "a scenario replaying AIS takes its ships from the recording");
    std::map<std::uint32_t, std::size_t> index_of;
    for (std::size_t i = 0; i < agents.size(); ++i) {
        const std::string ptr = "/agents/" + std::to_string(i);
        AgentSpec a = parse_agent(agents[i], ptr, source);
        if (const auto [it, inserted] = index_of.emplace(a.id, i); !inserted) {
            throw FileError(
                source, ptr + "/id",
                "duplicate agent id " + std::to_string(a.id) + " (also /agents/" + std::to_string(it->second) + ")");
        }
        if (!inside_bounds(s, a.start_position)) {
            throw FileError(source, ptr + "/start/position",
                            "start " + describe_point(a.start_position) + " is outside the world bounds");
        }
        for (const LandMass& land : s.land) {
            if (contains(land.outline, a.start_position)) {
                throw FileError(source, ptr + "/start/position",
                                "agent " + std::to_string(a.id) + " starts on land ('" + land.name + "')");
            }
        }
        s.agents.push_back(std::move(a));
    }

    if (const nlohmann::json* plans = root.find("plans")) {
        if (!plans->is_array()) root.fail("plans", "expected an array, got " + json_type_name(*plans));
        std::map<std::uint32_t, std::size_t> plan_of;
        for (std::size_t i = 0; i < plans->size(); ++i) {
            const std::string ptr = "/plans/" + std::to_string(i);
            JsonObject o((*plans)[i], ptr, source);
            AgentPlan plan;
            plan.agent = static_cast<std::uint32_t>(o.unsigned_integer("agent", UINT32_MAX));
            const AgentSpec* agent = s.find_agent(plan.agent);
            if (agent == nullptr) o.fail("agent", "no agent with id " + std::to_string(plan.agent));
            if (const auto [it, inserted] = plan_of.emplace(plan.agent, i); !inserted) {
                o.fail("agent", "agent " + std::to_string(plan.agent) + " already has a plan (/plans/" +
                                    std::to_string(it->second) + ")");
            }
            const auto& orders = o.array("orders");
            for (std::size_t k = 0; k < orders.size(); ++k) {
                const std::string order_ptr = o.pointer("orders") + "/" + std::to_string(k);
                Order order = parse_order(orders[k], order_ptr, source, *agent, s);
                if (!plan.orders.empty() && order.at_s < plan.orders.back().at_s) {
                    throw FileError(source, order_ptr + "/at_s", "orders must be sorted by at_s");
                }
                plan.orders.push_back(std::move(order));
            }
            o.finish();
            s.plans.push_back(std::move(plan));
        }
    }
    if (const nlohmann::json* truth = root.find("truth")) {
        if (!truth->is_array()) root.fail("truth", "expected an array, got " + json_type_name(*truth));
        for (std::size_t i = 0; i < truth->size(); ++i) {
            JsonObject o((*truth)[i], "/truth/" + std::to_string(i), source);
            TruthLabel label;
            label.actor = static_cast<std::uint32_t>(o.unsigned_integer("actor", UINT32_MAX));
            if (s.find_agent(label.actor) == nullptr)
                o.fail("actor", "no agent with id " + std::to_string(label.actor));
            label.target = static_cast<std::uint32_t>(o.unsigned_integer_or("target", 0, UINT32_MAX));
            if (label.target != 0 && s.find_agent(label.target) == nullptr) {
                o.fail("target", "no agent with id " + std::to_string(label.target));
            }
            const std::string name = o.string("intention");
            const auto intention = intention_from_string(name);
            if (!intention)
                o.fail("intention", "unknown intention '" + name + "' (expected one of " + intention_names() + ")");
            label.intention = *intention;
            label.start_s = o.number("start_s");
            label.end_s = o.optional_number("end_s");
            if (label.start_s < 0.0) o.fail("start_s", "must be >= 0");
            if (label.end_s && *label.end_s < label.start_s) o.fail("end_s", "must not be before start_s");
            o.finish();
            s.truth.push_back(label);
        }
    }
    root.finish();
    return s;
}

Scenario load_scenario(const std::filesystem::path& path) {
    return scenario_from_json(read_json_file(path), path.string());
}

namespace {
nlohmann::json behaviour_to_json(const BehaviourSpec& b) {
    nlohmann::json j = {{"type", std::string(to_string(b.kind))}};
    if (b.kind != Intention::loiter && b.kind != Intention::transit) j["target"] = b.target;
    if (b.kind == Intention::hide) j["shield"] = b.shield;
    if (b.speed_mps) j["speed_mps"] = *b.speed_mps;
    if (b.kind == Intention::pass || b.kind == Intention::overtake || b.kind == Intention::group_join) {
        j["offset_m"] = b.offset_m;
    }
    if (b.kind == Intention::follow || b.kind == Intention::group_join || b.kind == Intention::approach) {
        j["distance_m"] = b.distance_m;
    }
    if (b.kind == Intention::loiter) {
        j["centre"] = {b.centre.x_m, b.centre.y_m};
        j["radius_m"] = b.radius_m;
    }
    if (b.kind == Intention::transit) {
        nlohmann::json wps = nlohmann::json::array();
        for (Vec2 w : b.waypoints) wps.push_back({w.x_m, w.y_m});
        j["waypoints"] = wps;
        if (b.loop) j["loop"] = true;
    }
    return j;
}
}  // namespace

nlohmann::json scenario_to_json(const Scenario& s) {
    using nlohmann::json;
    auto point = [](Vec2 p) { return json::array({p.x_m, p.y_m}); };
    json doc = json::object();
    doc["navint_scenario"] = kFormatVersion;
    doc["name"] = s.name;
    if (!s.description.empty()) doc["description"] = s.description;
    doc["physics_hz"] = s.physics_hz;
    if (s.duration_s > 0.0) doc["duration_s"] = s.duration_s;
    doc["seed"] = s.seed;
    doc["bounds"] = {{"min", point(s.bounds_min)}, {"max", point(s.bounds_max)}};
    doc["rules"] = {{"restricted_range_m", s.rules.restricted_range_m},
                    {"wake_range_m", s.rules.wake_range_m},
                    {"wake_speed_mps", s.rules.wake_speed_mps}};
    json land = json::array();
    for (const LandMass& l : s.land) {
        json outline = json::array();
        for (Vec2 p : l.outline) outline.push_back(point(p));
        land.push_back({{"name", l.name}, {"outline", outline}});
    }
    doc["land"] = land;
    json agents = json::array();
    for (const AgentSpec& a : s.agents) {
        agents.push_back({{"id", a.id},
                          {"name", a.name},
                          {"class", std::string(to_string(a.agent_class))},
                          {"length_m", a.length_m},
                          {"beam_m", a.beam_m},
                          {"max_speed_mps", a.max_speed_mps},
                          {"max_accel_mps2", a.max_accel_mps2},
                          {"max_turn_rate_deg_s", a.max_turn_rate_deg_s},
                          {"start",
                           {{"position", point(a.start_position)},
                            {"heading_deg", a.start_heading_deg},
                            {"speed_mps", a.start_speed_mps}}}});
    }
    doc["agents"] = agents;
    if (s.ais) {
        json ais = {{"file", s.ais->file}};
        if (s.ais->origin_lat_deg && s.ais->origin_lon_deg)
            ais["origin"] = {{"lat_deg", *s.ais->origin_lat_deg}, {"lon_deg", *s.ais->origin_lon_deg}};
        if (s.ais->start_s > 0.0) ais["start_s"] = s.ais->start_s;
        doc["ais"] = ais;
    }
    json plans = json::array();
    for (const AgentPlan& p : s.plans) {
        json orders = json::array();
        for (const Order& o : p.orders) {
            json order = {{"at_s", o.at_s}};
            if (!o.waypoints.empty()) {
                json wps = json::array();
                for (Vec2 w : o.waypoints) wps.push_back(point(w));
                order["waypoints"] = wps;
            }
            if (o.loop) order["loop"] = true;
            if (o.speed_mps) order["speed_mps"] = *o.speed_mps;
            if (o.heading_deg) order["heading_deg"] = *o.heading_deg;
            if (o.behaviour) order["behaviour"] = behaviour_to_json(*o.behaviour);
            orders.push_back(order);
        }
        plans.push_back({{"agent", p.agent}, {"orders", orders}});
    }
    doc["plans"] = plans;
    if (!s.truth.empty()) {
        json truth = json::array();
        for (const TruthLabel& l : s.truth) {
            json label = {
                {"actor", l.actor}, {"intention", std::string(to_string(l.intention))}, {"start_s", l.start_s}};
            if (l.target != 0) label["target"] = l.target;
            if (l.end_s) label["end_s"] = *l.end_s;
            truth.push_back(label);
        }
        doc["truth"] = truth;
    }
    return doc;
}

void save_scenario(const Scenario& scenario, const std::filesystem::path& path) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw FileError(path.string(), "", "cannot open for writing");
    out << scenario_to_json(scenario).dump(2) << '\n';
    if (!out) throw FileError(path.string(), "", "write failed");
}

}  // namespace navint
