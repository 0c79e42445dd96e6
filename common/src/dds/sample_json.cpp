#include "navint/dds/sample_json.hpp"

#include "idl_sources.hpp"

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>
#include <functional>
#include <map>

namespace navint::dds {

namespace {

using nlohmann::json;

json vec2(const msg::Vec2& v) { return {{"x_m", v.x_m()}, {"y_m", v.y_m()}}; }

template <class Seq, class Fn>
json list(const Seq& seq, Fn&& fn) {
    json out = json::array();
    for (const auto& x : seq) out.push_back(fn(x));
    return out;
}

/// A sample's string as JSON text must be: valid UTF-8, each byte that starts no valid sequence
/// replaced by U+FFFD (a name from a foreign writer may be Latin-1, or garbage).
std::string utf8(const std::string& in) {
    std::string out;
    out.reserve(in.size());
    const auto* p = reinterpret_cast<const unsigned char*>(in.data());
    const std::size_t n = in.size();
    for (std::size_t i = 0; i < n;) {
        const unsigned char c = p[i];
        std::size_t len = 0;
        std::uint32_t cp = 0;
        if (c < 0x80) {
            len = 1;
            cp = c;
        } else if ((c & 0xE0) == 0xC0) {
            len = 2;
            cp = c & 0x1FU;
        } else if ((c & 0xF0) == 0xE0) {
            len = 3;
            cp = c & 0x0FU;
        } else if ((c & 0xF8) == 0xF0) {
            len = 4;
            cp = c & 0x07U;
        }
        bool ok = len > 0 && i + len <= n;
        for (std::size_t k = 1; ok && k < len; ++k) {
            ok = (p[i + k] & 0xC0) == 0x80;
            cp = (cp << 6U) | (p[i + k] & 0x3FU);
        }
        // No overlong forms, surrogates or code points past U+10FFFF.
        static constexpr std::uint32_t kMin[] = {0, 0, 0x80, 0x800, 0x10000};
        ok = ok && cp >= kMin[len] && cp <= 0x10FFFF && (cp < 0xD800 || cp > 0xDFFF);
        if (ok) {
            out.append(in, i, len);
            i += len;
        } else {
            out += "\xEF\xBF\xBD";
            ++i;
        }
    }
    return out;
}

const char* class_name(msg::AgentClass c) {
    static const char* names[] = {"unknown", "navy",       "merchant", "tanker",  "passenger",
                                  "fishing", "small_boat", "tug",      "pleasure"};
    const auto i = static_cast<std::size_t>(c);
    return i < std::size(names) ? names[i] : "unknown";
}

const char* intention_name(msg::Intention i) {
    static const char* names[] = {"none", "approach", "pass", "overtake", "follow", "intercept"};
    const auto k = static_cast<std::size_t>(i);
    return k < std::size(names) ? names[k] : "none";
}

const char* alert_name(msg::AlertKind k) {
    static const char* names[] = {"restricted_zone", "wake_zone",    "collision", "aground",
                                  "group_formed",    "group_broken", "hiding",    "plan_detected"};
    const auto i = static_cast<std::size_t>(k);
    return i < std::size(names) ? names[i] : "alert";
}

/// One navint type: how to decode it and, if keyed, its key.
struct Codec {
    std::function<std::optional<json>(eprosima::fastrtps::rtps::SerializedPayload_t&)> decode;
    std::function<bool(eprosima::fastrtps::rtps::SerializedPayload_t&, eprosima::fastrtps::rtps::InstanceHandle_t&)>
        key;
};

template <class Sample, class TypeSupport>
Codec codec() {
    Codec c;
    c.decode = [](eprosima::fastrtps::rtps::SerializedPayload_t& p) -> std::optional<json> {
        TypeSupport type;
        Sample s;
        try {
            if (!type.deserialize(&p, &s)) return std::nullopt;
        } catch (const std::exception&) {
            return std::nullopt;  // fastcdr throws on truncated input
        }
        return to_json(s);
    };
    c.key = [](eprosima::fastrtps::rtps::SerializedPayload_t& p, eprosima::fastrtps::rtps::InstanceHandle_t& h) {
        TypeSupport type;
        if (!type.m_isGetKeyDefined) return false;
        Sample s;
        try {
            if (!type.deserialize(&p, &s)) return false;
        } catch (const std::exception&) {
            return false;
        }
        return type.getKey(&s, &h, false);
    };
    return c;
}

const std::map<std::string, Codec>& codecs() {
    namespace m = ::navint::msg;
    static const std::map<std::string, Codec> table{
        {"navint::msg::WorldMap", codec<m::WorldMap, m::WorldMapPubSubType>()},
        {"navint::msg::AgentInfoList", codec<m::AgentInfoList, m::AgentInfoListPubSubType>()},
        {"navint::msg::WorldState", codec<m::WorldState, m::WorldStatePubSubType>()},
        {"navint::msg::Views", codec<m::Views, m::ViewsPubSubType>()},
        {"navint::msg::LowLevelIntents", codec<m::LowLevelIntents, m::LowLevelIntentsPubSubType>()},
        {"navint::msg::HighLevelIntents", codec<m::HighLevelIntents, m::HighLevelIntentsPubSubType>()},
        {"navint::msg::Alert", codec<m::Alert, m::AlertPubSubType>()},
        {"navint::msg::GroundTruth", codec<m::GroundTruth, m::GroundTruthPubSubType>()},
        {"navint::msg::Command", codec<m::Command, m::CommandPubSubType>()},
        {"navint::msg::FrameAck", codec<m::FrameAck, m::FrameAckPubSubType>()},
    };
    return table;
}

eprosima::fastrtps::rtps::SerializedPayload_t payload_of(std::span<const std::uint8_t> cdr) {
    eprosima::fastrtps::rtps::SerializedPayload_t p(static_cast<std::uint32_t>(cdr.size()));
    if (!cdr.empty()) std::memcpy(p.data, cdr.data(), cdr.size());
    p.length = static_cast<std::uint32_t>(cdr.size());
    return p;
}

}  // namespace

json to_json(const msg::WorldMap& m) {
    return {{"scenario", utf8(m.scenario())},
            {"bounds_min", vec2(m.bounds_min())},
            {"bounds_max", vec2(m.bounds_max())},
            {"land", list(m.land(), [](const msg::LandMass& l) {
                 return json{{"name", utf8(l.name())}, {"outline", list(l.outline(), vec2)}};
             })}};
}

json to_json(const msg::AgentInfoList& m) {
    return {{"scenario", utf8(m.scenario())}, {"agents", list(m.agents(), [](const msg::AgentInfo& a) {
                                                   return json{{"id", a.id()},
                                                               {"name", utf8(a.name())},
                                                               {"class", class_name(a.agent_class())},
                                                               {"length_m", a.length_m()},
                                                               {"beam_m", a.beam_m()},
                                                               {"max_speed_mps", a.max_speed_mps()},
                                                               {"max_accel_mps2", a.max_accel_mps2()},
                                                               {"max_turn_rate_radps", a.max_turn_rate_radps()}};
                                               })}};
}

json to_json(const msg::WorldState& m) {
    json j{
        {"frame", m.frame()}, {"sim_time_s", m.sim_time_s()}, {"agents", list(m.agents(), [](const msg::AgentState& a) {
                                                                   return json{{"id", a.id()},
                                                                               {"x_m", a.x_m()},
                                                                               {"y_m", a.y_m()},
                                                                               {"heading_rad", a.heading_rad()},
                                                                               {"speed_mps", a.speed_mps()},
                                                                               {"turn_rate_radps", a.turn_rate_radps()},
                                                                               {"aground", a.aground()}};
                                                               })}};
    if (m.lockstep()) j["lockstep"] = true;
    return j;
}

json to_json(const msg::Views& m) {
    return {{"frame", m.frame()},
            {"sim_time_s", m.sim_time_s()},
            {"views", list(m.views(), [](const msg::ObserverView& v) {
                 return json{
                     {"observer", v.observer()},
                     {"visible",
                      list(v.visible(),
                           [](const msg::Contact& c) {
                               return json{{"id", c.id()}, {"range_m", c.range_m()}, {"bearing_rad", c.bearing_rad()}};
                           })},
                     {"lost", list(v.lost(), [](const msg::LostContact& l) {
                          return json{{"id", l.id()},
                                      {"projected", vec2(l.projected())},
                                      {"heading_rad", l.heading_rad()},
                                      {"speed_mps", l.speed_mps()},
                                      {"last_seen_sim_time_s", l.last_seen_sim_time_s()},
                                      {"projection_in_view", l.projection_in_view()}};
                      })}};
             })}};
}

json to_json(const msg::LowLevelIntents& m) {
    return {{"shard", m.shard()},
            {"shard_count", m.shard_count()},
            {"frame", m.frame()},
            {"sim_time_s", m.sim_time_s()},
            {"dropped_frames", m.dropped_frames()},
            {"pairs", list(m.pairs(), [](const msg::PairIntent& p) {
                 json j{{"actor", p.actor()},
                        {"target", p.target()},
                        {"intention", intention_name(p.intention())},
                        {"confidence", p.confidence()}};
                 if (!p.log_likelihood().empty()) {
                     json ll = json::array();
                     for (float v : p.log_likelihood()) ll.push_back(std::isfinite(v) ? json(v) : json(nullptr));
                     j["log_likelihood"] = ll;
                 }
                 return j;
             })}};
}

json to_json(const msg::HighLevelIntents& m) {
    return {{"frame", m.frame()},
            {"sim_time_s", m.sim_time_s()},
            {"nodes",
             list(m.nodes(),
                  [](const msg::NodeActivation& n) {
                      return json{{"node", utf8(n.node())}, {"target", n.target()}, {"activation", n.activation()}};
                  })},
            {"plans", list(m.plans(),
                           [](const msg::DetectedPlan& p) {
                               return json{{"plan", utf8(p.plan())},
                                           {"target", p.target()},
                                           {"members", p.members()},
                                           {"activation", p.activation()}};
                           })},
            {"threats", list(m.threats(), [](const msg::ThreatLevel& t) {
                 return json{{"vessel", t.vessel()}, {"level", t.level()}};
             })}};
}

json to_json(const msg::Alert& m) {
    return {{"sequence_number", m.sequence_number()},
            {"frame", m.frame()},
            {"sim_time_s", m.sim_time_s()},
            {"kind", alert_name(m.kind())},
            {"active", m.active()},
            {"subject", m.subject()},
            {"other", m.other()},
            {"members", m.members()},
            {"distance_m", m.distance_m()},
            {"speed_mps", m.speed_mps()},
            {"text", utf8(m.text())}};
}

json to_json(const msg::GroundTruth& m) {
    return {
        {"frame", m.frame()}, {"sim_time_s", m.sim_time_s()}, {"labels", list(m.labels(), [](const msg::TruthLabel& l) {
                                                                   json j{{"actor", l.actor()},
                                                                          {"target", l.target()},
                                                                          {"intention", utf8(l.intention())},
                                                                          {"start_sim_time_s", l.start_sim_time_s()},
                                                                          {"open", l.open()}};
                                                                   if (!l.open())
                                                                       j["end_sim_time_s"] = l.end_sim_time_s();
                                                                   return j;
                                                               })}};
}

json to_json(const msg::Command& m) {
    json j{{"agent", m.agent()},
           {"sequence_number", m.sequence_number()},
           {"source", utf8(m.source())},
           {"waypoints", list(m.waypoints(), vec2)},
           {"loop", m.loop()}};
    if (m.has_heading()) j["heading_rad"] = m.heading_rad();
    if (m.has_speed()) j["speed_mps"] = m.speed_mps();
    return j;
}

json to_json(const msg::FrameAck& m) {
    json j{{"service", utf8(m.service())}, {"frame", m.frame()}};
    if (m.intents_frame() >= 0) j["intents_frame"] = m.intents_frame();
    if (m.follows_intents()) j["follows_intents"] = true;
    if (m.commands() > 0) j["commands"] = m.commands();
    return j;
}

std::string idl_schema(const std::string& type_name) {
    static const std::map<std::string, std::string> file_of{
        {"navint::msg::WorldMap", "world.idl"},         {"navint::msg::AgentInfoList", "world.idl"},
        {"navint::msg::WorldState", "world.idl"},       {"navint::msg::Views", "visibility.idl"},
        {"navint::msg::LowLevelIntents", "intent.idl"}, {"navint::msg::HighLevelIntents", "intent.idl"},
        {"navint::msg::Alert", "alerts.idl"},           {"navint::msg::GroundTruth", "truth.idl"},
        {"navint::msg::Command", "control.idl"},        {"navint::msg::FrameAck", "control.idl"}};
    const auto f = file_of.find(type_name);
    if (f == file_of.end()) return {};
    const auto& sources = msg::idl_sources();
    std::string out;
    std::string text = sources.at(f->second);
    // Inline the includes (only geometry.idl is ever included), drop the directives.
    std::string body;
    std::size_t pos = 0;
    while (pos < text.size()) {
        const auto end = text.find('\n', pos);
        const std::string line = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos + 1);
        if (line.rfind("#include", 0) == 0) {
            const auto q1 = line.find('"'), q2 = line.rfind('"');
            if (q1 != std::string::npos && q2 > q1) out += sources.at(line.substr(q1 + 1, q2 - q1 - 1)) + "\n";
        } else {
            body += line;
        }
        if (end == std::string::npos) break;
        pos = end + 1;
    }
    return out + body;
}

std::vector<std::string> navint_type_names() {
    std::vector<std::string> out;
    for (const auto& [name, unused] : codecs()) out.push_back(name);
    return out;
}

bool is_navint_type(const std::string& type_name) { return codecs().count(type_name) != 0; }

std::optional<nlohmann::json> decode_json(const std::string& type_name, std::span<const std::uint8_t> cdr) {
    const auto it = codecs().find(type_name);
    if (it == codecs().end() || cdr.size() < 4) return std::nullopt;
    auto p = payload_of(cdr);
    return it->second.decode(p);
}

bool instance_key(const std::string& type_name, std::span<const std::uint8_t> cdr, std::uint8_t (&key)[16]) {
    const auto it = codecs().find(type_name);
    if (it == codecs().end() || cdr.size() < 4) return false;
    auto p = payload_of(cdr);
    eprosima::fastrtps::rtps::InstanceHandle_t h;
    if (!it->second.key(p, h)) return false;
    std::memcpy(key, h.value, 16);
    return true;
}

}  // namespace navint::dds
