#include "navint/controller/policy.hpp"

#include "navint/common/json_reader.hpp"

namespace navint::controller {

Policy load_policy(const std::filesystem::path& path) {
    const std::string file = path.string();
    const nlohmann::json doc = read_json_file(path);
    JsonObject root(doc, "", file);
    const auto version = root.unsigned_integer("navint_policy");
    if (version != 1) root.fail("navint_policy", "unsupported format version " + std::to_string(version));
    Policy policy;
    const auto& rules = root.array("rules");
    for (std::size_t i = 0; i < rules.size(); ++i) {
        JsonObject o(rules[i], "/rules/" + std::to_string(i), file);
        ReactionRule r;
        r.name = o.string_or("name", "rule " + std::to_string(i));
        if (o.has("vessel_class")) {
            const std::string cls = o.string("vessel_class");
            r.vessel_class = agent_class_from_string(cls);
            if (!r.vessel_class)
                o.fail("vessel_class", "unknown class '" + cls + "' (expected one of " + agent_class_names() + ")");
        }
        if (o.has("when_intention")) {
            const std::string name = o.string("when_intention");
            r.when_intention = intention_from_string(name);
            if (!r.when_intention || !is_low_level(*r.when_intention)) {
                o.fail("when_intention",
                       "unknown intention '" + name + "' (expected approach, pass, overtake, follow or intercept)");
            }
        }
        r.min_confidence = o.number_or("min_confidence", r.min_confidence);
        if (r.min_confidence < 0.0 || r.min_confidence > 1.0) o.fail("min_confidence", "must be within [0, 1]");
        r.when_threat_above = o.optional_number("when_threat_above");
        if (r.when_threat_above && (*r.when_threat_above < 0.0 || *r.when_threat_above > 1.0)) {
            o.fail("when_threat_above", "must be within [0, 1]");
        }
        if (!r.when_intention && !r.when_threat_above) o.fail("", "a rule needs when_intention or when_threat_above");
        r.turn_away = o.boolean_or("turn_away", r.turn_away);
        r.speed_mps = o.optional_number("speed_mps");
        if (r.speed_mps && *r.speed_mps < 0.0) o.fail("speed_mps", "must be >= 0");
        r.hold_s = o.number_or("hold_s", r.hold_s);
        if (!(r.hold_s > 0.0)) o.fail("hold_s", "must be > 0");
        o.finish();
        policy.rules.push_back(std::move(r));
    }
    root.finish();
    return policy;
}

}  // namespace navint::controller
