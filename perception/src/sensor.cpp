#include "navint/perception/sensor.hpp"

#include "navint/common/error.hpp"
#include "navint/common/json_reader.hpp"
#include "navint/common/random.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#ifndef NAVINT_SOURCE_SCENARIOS_DIR
#error "NAVINT_SOURCE_SCENARIOS_DIR must name the scenarios folder (perception/CMakeLists.txt)"
#endif

namespace navint::perception {

namespace {

constexpr double kKnot = 1852.0 / 3600.0;  // m/s

/// A stream of its own per (seed, observer, contact, purpose): the same draws whatever else the
/// sensor measures, and in whatever order the ships come.
std::uint64_t stream_seed(std::uint64_t seed, std::uint32_t observer, std::uint32_t contact) {
    SplitMix64 mix(seed ^ (static_cast<std::uint64_t>(observer) << 32 | contact));
    mix.next();
    return mix.next();
}

void set_cov(double out[3], double xx, double xy, double yy) {
    out[0] = xx;
    out[1] = xy;
    out[2] = yy;
}

/// The covariance of a velocity given as speed and course (nautical) with σ of each.
void polar_cov(double out[3], double speed, double course_rad, double speed_sigma, double course_sigma_rad) {
    const double s = std::sin(course_rad), c = std::cos(course_rad);
    // Along the course (s, c): speed's error; across it (c, −s): speed × course's error.
    const double along = speed_sigma * speed_sigma;
    const double across = std::max(speed * course_sigma_rad, 1e-3);
    const double cross2 = across * across;
    set_cov(out, along * s * s + cross2 * c * c, (along - cross2) * s * c, along * c * c + cross2 * s * s);
}

double quantize(double value, double step) { return step > 0.0 ? std::round(value / step) * step : value; }

SensorKind kind_from(const JsonObject& o, const std::string& name) {
    if (name == "perfect") return SensorKind::perfect;
    if (name == "periodic") return SensorKind::periodic;
    if (name == "ais") return SensorKind::ais;
    if (name == "radar") return SensorKind::radar;
    o.fail("kind", "unknown sensor kind '" + name + "' (perfect, periodic, ais, radar)");
}

double non_negative(JsonObject& o, std::string_view key, double fallback) {
    const double v = o.number_or(key, fallback);
    if (v < 0.0) o.fail(key, "must be ≥ 0, got " + std::to_string(v));
    return v;
}

double positive(JsonObject& o, std::string_view key, double fallback) {
    const double v = o.number_or(key, fallback);
    if (!(v > 0.0)) o.fail(key, "must be > 0, got " + std::to_string(v));
    return v;
}

}  // namespace

std::string_view to_string(SensorKind kind) {
    switch (kind) {
        case SensorKind::perfect:
            return "perfect";
        case SensorKind::periodic:
            return "periodic";
        case SensorKind::ais:
            return "ais";
        case SensorKind::radar:
            return "radar";
    }
    return "?";
}

std::vector<std::string> builtin_sensor_names() { return {"perfect", "ais", "radar"}; }

SensorProfile resolve_sensor(const std::string& name_or_file) {
    const auto names = builtin_sensor_names();
    if (std::find(names.begin(), names.end(), name_or_file) != names.end()) {
        return load_sensor_profile(std::filesystem::path(NAVINT_SOURCE_SCENARIOS_DIR) / "sensors" /
                                   (name_or_file + ".json"));
    }
    if (name_or_file.find('/') == std::string::npos && name_or_file.find(".json") == std::string::npos) {
        throw ConfigError("--sensor '" + name_or_file +
                          "': neither a shipped profile (perfect, ais, radar) nor a file");
    }
    return load_sensor_profile(name_or_file);
}

SensorProfile load_sensor_profile(const std::filesystem::path& path) {
    return sensor_profile_from_json(read_json_file(path), path.string());
}

SensorProfile sensor_profile_from_json(const nlohmann::json& document, const std::string& source) {
    if (!document.is_object()) throw FileError(source, "", "a sensor profile must be a JSON object");
    JsonObject o(document, "", source);
    if (o.unsigned_integer("navint_sensor") != 1) o.fail("navint_sensor", "unsupported format version (expected 1)");
    SensorProfile p;
    p.source = source;
    p.name = o.string("name");
    if (p.name.empty()) o.fail("name", "must not be empty");
    p.kind = kind_from(o, o.string("kind"));
    const auto only_for = [&](std::string_view key, std::initializer_list<SensorKind> kinds) {
        if (o.has(key) && std::find(kinds.begin(), kinds.end(), p.kind) == kinds.end()) {
            o.fail(key, "not a field of a " + std::string(to_string(p.kind)) + " sensor");
        }
    };
    using K = SensorKind;
    only_for("interval_s", {K::periodic});
    only_for("course_sigma_deg", {K::periodic});
    only_for("speed_sigma_mps", {K::periodic});
    only_for("position_sigma_m", {K::periodic, K::ais});
    for (const char* k : {"sog_sigma_mps", "sog_resolution_kn", "cog_sigma_deg", "heading_sigma_deg", "class_b"})
        only_for(k, {K::ais});
    for (const char* k : {"range_sigma_m", "bearing_sigma_deg", "scan_period_s", "max_range_m", "station"})
        only_for(k, {K::radar});
    only_for("loss", {K::periodic, K::ais, K::radar});
    only_for("tracker", {K::periodic, K::ais, K::radar});

    p.interval_s = non_negative(o, "interval_s", 0.0);
    p.course_sigma_deg = non_negative(o, "course_sigma_deg", 0.0);
    p.speed_sigma_mps = non_negative(o, "speed_sigma_mps", 0.0);
    p.position_sigma_m = non_negative(o, "position_sigma_m", p.kind == K::ais ? 10.0 : 0.0);
    p.sog_sigma_mps = non_negative(o, "sog_sigma_mps", p.sog_sigma_mps);
    p.sog_resolution_kn = non_negative(o, "sog_resolution_kn", p.sog_resolution_kn);
    p.cog_sigma_deg = non_negative(o, "cog_sigma_deg", p.cog_sigma_deg);
    p.heading_sigma_deg = non_negative(o, "heading_sigma_deg", p.heading_sigma_deg);
    if (const nlohmann::json* classes = o.find("class_b")) {
        if (!classes->is_array())
            o.fail("class_b", "must be an array of agent classes, got " + json_type_name(*classes));
        for (std::size_t i = 0; i < classes->size(); ++i) {
            const auto& v = (*classes)[i];
            const auto c = v.is_string() ? agent_class_from_string(v.get<std::string>()) : std::nullopt;
            if (!c) {
                throw FileError(source, o.pointer("class_b") + "/" + std::to_string(i),
                                "must be one of " + agent_class_names() + ", got " + v.dump());
            }
            p.class_b.push_back(*c);
        }
    } else if (p.kind == K::ais) {
        p.class_b = {AgentClass::small_boat, AgentClass::pleasure};
    }
    p.range_sigma_m = non_negative(o, "range_sigma_m", p.range_sigma_m);
    p.bearing_sigma_deg = non_negative(o, "bearing_sigma_deg", p.bearing_sigma_deg);
    p.scan_period_s = positive(o, "scan_period_s", p.scan_period_s);
    p.max_range_m = non_negative(o, "max_range_m", 0.0);
    if (o.has("station")) p.station = o.point("station");
    if (o.has("models")) {
        const std::string m = o.string("models");
        if (m.empty()) o.fail("models", "must name a model file");
        const bool path = m.find('/') != std::string::npos || m.ends_with(".json");
        p.models = path ? std::filesystem::path(source).parent_path() / m
                        : std::filesystem::path(NAVINT_SOURCE_SCENARIOS_DIR) / "models" / (m + ".json");
        if (!std::filesystem::is_regular_file(p.models)) o.fail("models", "no model file " + p.models.string());
    }
    p.loss = non_negative(o, "loss", 0.0);
    if (p.loss >= 1.0) o.fail("loss", "must be below 1 (the fraction of reports lost), got " + std::to_string(p.loss));
    if (o.has("tracker")) {
        JsonObject t = o.object("tracker");
        TrackerConfig& c = p.tracker;
        c.cv_accel_mps2 = positive(t, "cv_accel_mps2", c.cv_accel_mps2);
        c.ct_accel_mps2 = positive(t, "ct_accel_mps2", c.ct_accel_mps2);
        c.ct_turn_accel_deg_s2 = positive(t, "ct_turn_accel_deg_s2", c.ct_turn_accel_deg_s2);
        c.cv_sojourn_s = positive(t, "cv_sojourn_s", c.cv_sojourn_s);
        c.ct_sojourn_s = positive(t, "ct_sojourn_s", c.ct_sojourn_s);
        c.initial_speed_sigma_mps = positive(t, "initial_speed_sigma_mps", c.initial_speed_sigma_mps);
        c.drop_after_s = positive(t, "drop_after_s", c.drop_after_s);
        c.confirm_updates = static_cast<int>(t.unsigned_integer_or("confirm_updates", 2, 100));
        if (c.confirm_updates < 1) t.fail("confirm_updates", "must be at least 1");
        t.finish();
    } else if (p.kind == K::ais) {
        // A Class B transponder below 2 kn reports every 3 minutes: its track keeps until the next.
        p.tracker.drop_after_s = 200.0;
        p.tracker.confirm_updates = 1;  // a report carries SOG and COG: its velocity is known
    } else if (p.kind == K::radar) {
        p.tracker.drop_after_s = 4.0 * p.scan_period_s + 0.5;
    }
    o.finish();
    return p;
}

nlohmann::json sensor_profile_to_json(const SensorProfile& p) {
    nlohmann::json j{{"navint_sensor", 1}, {"name", p.name}, {"kind", to_string(p.kind)}};
    switch (p.kind) {
        case SensorKind::perfect:
            return j;
        case SensorKind::periodic:
            j["interval_s"] = p.interval_s;
            j["position_sigma_m"] = p.position_sigma_m;
            j["course_sigma_deg"] = p.course_sigma_deg;
            j["speed_sigma_mps"] = p.speed_sigma_mps;
            break;
        case SensorKind::ais: {
            j["position_sigma_m"] = p.position_sigma_m;
            j["sog_sigma_mps"] = p.sog_sigma_mps;
            j["sog_resolution_kn"] = p.sog_resolution_kn;
            j["cog_sigma_deg"] = p.cog_sigma_deg;
            j["heading_sigma_deg"] = p.heading_sigma_deg;
            auto& classes = j["class_b"] = nlohmann::json::array();
            for (AgentClass c : p.class_b) classes.push_back(to_string(c));
            break;
        }
        case SensorKind::radar:
            j["range_sigma_m"] = p.range_sigma_m;
            j["bearing_sigma_deg"] = p.bearing_sigma_deg;
            j["scan_period_s"] = p.scan_period_s;
            j["max_range_m"] = p.max_range_m;
            if (p.station) j["station"] = {p.station->x_m, p.station->y_m};
            break;
    }
    j["loss"] = p.loss;
    if (!p.models.empty()) j["models"] = std::filesystem::absolute(p.models).string();
    const TrackerConfig& c = p.tracker;
    j["tracker"] = {{"cv_accel_mps2", c.cv_accel_mps2},
                    {"ct_accel_mps2", c.ct_accel_mps2},
                    {"ct_turn_accel_deg_s2", c.ct_turn_accel_deg_s2},
                    {"cv_sojourn_s", c.cv_sojourn_s},
                    {"ct_sojourn_s", c.ct_sojourn_s},
                    {"initial_speed_sigma_mps", c.initial_speed_sigma_mps},
                    {"drop_after_s", c.drop_after_s},
                    {"confirm_updates", c.confirm_updates}};
    return j;
}

SensorProfile noise_profile(double position_m, double heading_deg, double speed_mps, double drop) {
    SensorProfile p;
    p.name = "noise";
    p.source = "--position-noise-m, --heading-noise-deg, --speed-noise-mps, --drop-frames";
    p.kind = SensorKind::periodic;
    p.interval_s = 0.0;
    p.position_sigma_m = position_m;
    p.course_sigma_deg = heading_deg;
    p.speed_sigma_mps = speed_mps;
    p.loss = std::min(drop, 0.99);
    p.tracker.drop_after_s = 10.0;
    p.tracker.confirm_updates = 1;
    return p;
}

double ais_cog_sigma_rad(const SensorProfile& p, double speed_mps) {
    return std::min(3.0, std::hypot(deg_to_rad(p.cog_sigma_deg), p.sog_sigma_mps / std::max(speed_mps, 0.05)));
}

Measurement ais_measurement(const SensorProfile& p, std::uint32_t mmsi, double time_s, Vec2 position,
                            std::optional<double> sog_mps, std::optional<double> cog_rad,
                            std::optional<double> heading_rad) {
    Measurement m;
    m.contact = mmsi;
    m.time_s = time_s;
    m.position = position;
    const double sp2 = std::max(p.position_sigma_m * p.position_sigma_m, 1.0);
    set_cov(m.position_cov, sp2, 0.0, sp2);
    if (sog_mps && cog_rad) {
        const double speed = std::max(*sog_mps, 0.0);
        const double sog_sigma = std::max(p.sog_sigma_mps, 0.5 * p.sog_resolution_kn * kKnot);
        m.has_velocity = true;
        m.velocity = heading_vector(*cog_rad) * speed;
        polar_cov(m.velocity_cov, std::max(speed, 0.05), *cog_rad, sog_sigma, ais_cog_sigma_rad(p, speed));
    }
    m.heading_rad = heading_rad;
    return m;
}

double ais_report_interval_s(bool class_b, double speed_mps, bool changing_course) {
    const double kn = speed_mps / kKnot;
    if (class_b) return kn <= 2.0 ? 180.0 : 30.0;  // Table 2, Class B "CS"
    // Table 1, Class A, under way (the simulator's ships are never at anchor or moored, whose 3 min
    // applies to navigational status 1 and 5 only).
    if (kn > 23.0) return 2.0;
    if (kn > 14.0) return changing_course ? 2.0 : 6.0;
    return changing_course ? 10.0 / 3.0 : 10.0;
}

Sensor::Sensor(SensorProfile profile, std::uint64_t seed, std::uint32_t observer_id)
    : profile_(std::move(profile)), seed_(seed), observer_id_(observer_id) {
    SplitMix64 r(stream_seed(seed_, observer_id_, 0xffffffffu));
    antenna_phase_ = r.uniform();
}

Sensor::Contact& Sensor::contact(std::uint32_t id, double time_s) {
    auto [it, fresh] = contacts_.try_emplace(id);
    if (fresh) {
        it->second.stream = stream_seed(seed_, observer_id_, id);
        it->second.last_time_s = time_s;
    }
    return it->second;
}

void Sensor::observe(double time_s, std::span<const TrueState> ships, Vec2 observer, std::vector<Measurement>& out) {
    if (profile_.perfect()) return;
    for (const TrueState& s : ships) {
        if (profile_.kind == SensorKind::radar && s.id == observer_id_ && observer_id_ != 0) continue;
        Contact& c = contact(s.id, time_s);
        switch (profile_.kind) {
            case SensorKind::ais:
                measure_ais(s, c, time_s, out);
                break;
            case SensorKind::radar:
                measure_radar(s, c, time_s, observer, out);
                break;
            case SensorKind::periodic:
                measure_periodic(s, c, time_s, out);
                break;
            case SensorKind::perfect:
                break;
        }
    }
}

void Sensor::measure_ais(const TrueState& s, Contact& c, double t, std::vector<Measurement>& out) {
    SplitMix64 r(c.stream);
    const bool class_b =
        std::find(profile_.class_b.begin(), profile_.class_b.end(), s.agent_class) != profile_.class_b.end();
    // "Changing course": a heading change of more than 5° in 30 s (IMO Res. A.917(22), the rate of
    // turn an AIS derives from its heading sensor), held as a rate smoothed over about 10 s.
    if (t > c.last_time_s) {
        const double dt = t - c.last_time_s;
        const double rate = rad_to_deg(wrap_pi(s.heading_rad - c.last_heading_rad)) / dt;
        const double k = std::min(1.0, dt / 10.0);
        c.turn_rate_deg_s += k * (rate - c.turn_rate_deg_s);
    }
    c.last_heading_rad = s.heading_rad;
    c.last_time_s = t;
    const bool turning = !class_b && std::abs(c.turn_rate_deg_s) > 5.0 / 30.0;
    const double interval = ais_report_interval_s(class_b, s.speed_mps, turning);
    if (!c.scheduled) {
        c.scheduled = true;
        // The first report at a random point of the first interval: transponders are not in phase.
        c.next_report_s = t + r.uniform() * std::min(interval, 10.0);
        c.stream = r.next();
        return;
    }
    // A faster rate applies at once: the next report is due an interval after the last one.
    c.next_report_s = std::min(c.next_report_s, t + interval);
    if (t + 1e-9 < c.next_report_s) return;
    c.next_report_s = t + interval;
    const bool lost = r.uniform() < profile_.loss;
    const double sp = profile_.position_sigma_m;
    const Vec2 position{s.position.x_m + sp * r.normal(), s.position.y_m + sp * r.normal()};
    // SOG: the GNSS speed with its error, to the report's 0.1 kn. COG: the GNSS course, its error
    // growing as the speed falls.
    const double sog =
        std::max(0.0, quantize(s.speed_mps + profile_.sog_sigma_mps * r.normal(), profile_.sog_resolution_kn * kKnot));
    const double cog =
        wrap_two_pi(quantize(s.heading_rad + ais_cog_sigma_rad(profile_, s.speed_mps) * r.normal(), deg_to_rad(0.1)));
    std::optional<double> heading;
    if (!class_b) {
        heading =
            wrap_two_pi(std::round(rad_to_deg(s.heading_rad + deg_to_rad(profile_.heading_sigma_deg) * r.normal())) *
                        deg_to_rad(1.0));
    }
    c.stream = r.next();
    if (!lost) out.push_back(ais_measurement(profile_, s.id, t, position, sog, cog, heading));
}

void Sensor::measure_radar(const TrueState& s, Contact& c, double t, Vec2 observer, std::vector<Measurement>& out) {
    // The antenna sweeps clockwise once a scan; a contact is painted when the beam crosses its
    // bearing, so contacts at different bearings are measured at different times.
    const Vec2 r = s.position - observer;
    const double range = norm(r);
    if (profile_.max_range_m > 0.0 && range > profile_.max_range_m) return;
    const double bearing = bearing_rad(observer, s.position);
    const double period = profile_.scan_period_s;
    const double sweep = (bearing / kTwoPi + antenna_phase_) * period;  // the beam's time on it, mod period
    const double k = std::floor((t - sweep) / period);                  // the latest crossing: sweep + k·period
    const double crossing = sweep + k * period;
    if (c.scheduled && crossing <= c.next_report_s + 1e-9) return;  // this crossing done already
    const bool first = !c.scheduled;
    c.scheduled = true;
    c.next_report_s = crossing;
    if (first && t - crossing > 1e-9) return;  // came into sight after the beam had passed
    SplitMix64 g(c.stream);
    const bool missed = g.uniform() < profile_.loss;
    const double rm = std::max(0.0, range + profile_.range_sigma_m * g.normal());
    const double bm = bearing + deg_to_rad(profile_.bearing_sigma_deg) * g.normal();
    c.stream = g.next();
    if (missed) return;
    Measurement m;
    m.contact = s.id;
    m.time_s = t;
    m.position = observer + heading_vector(bm) * rm;
    // Range error along the line of sight, range × bearing error across it.
    const double along = profile_.range_sigma_m * profile_.range_sigma_m;
    const double across = std::max(rm * deg_to_rad(profile_.bearing_sigma_deg), 0.1);
    const double sb = std::sin(bm), cb = std::cos(bm), across2 = across * across;
    set_cov(m.position_cov, along * sb * sb + across2 * cb * cb, (along - across2) * sb * cb,
            along * cb * cb + across2 * sb * sb);
    out.push_back(m);
}

void Sensor::measure_periodic(const TrueState& s, Contact& c, double t, std::vector<Measurement>& out) {
    if (c.scheduled && t + 1e-9 < c.next_report_s) return;
    c.scheduled = true;
    c.next_report_s = t + profile_.interval_s;
    SplitMix64 r(c.stream);
    const bool lost = r.uniform() < profile_.loss;
    Measurement m;
    m.contact = s.id;
    m.time_s = t;
    const double sp = profile_.position_sigma_m;
    m.position = {s.position.x_m + sp * r.normal(), s.position.y_m + sp * r.normal()};
    set_cov(m.position_cov, std::max(sp * sp, 1e-4), 0.0, std::max(sp * sp, 1e-4));
    const double course = wrap_two_pi(s.heading_rad + deg_to_rad(profile_.course_sigma_deg) * r.normal());
    const double speed = std::max(0.0, s.speed_mps + profile_.speed_sigma_mps * r.normal());
    m.has_velocity = true;
    m.velocity = heading_vector(course) * speed;
    polar_cov(m.velocity_cov, std::max(speed, 0.05), course, std::max(profile_.speed_sigma_mps, 0.01),
              std::max(deg_to_rad(profile_.course_sigma_deg), 1e-3));
    c.stream = r.next();
    if (!lost) out.push_back(m);
}

}  // namespace navint::perception
