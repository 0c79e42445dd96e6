#include "navint/planner/activation.hpp"

#include "navint/common/error.hpp"
#include "navint/common/json_reader.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

namespace navint::planner {

namespace {

constexpr std::array<std::string_view, 5> kAbnormal{"hiding", "group_formed", "group_broken", "restricted_zone",
                                                    "wake_zone"};

bool known_evidence(std::string_view e) {
    if (const auto i = intention_from_string(e); i && is_low_level(*i)) return true;
    return std::find(kAbnormal.begin(), kAbnormal.end(), e) != kAbnormal.end();
}

std::string evidence_names() {
    std::string out;
    for (int i = 0; i < kLowLevelIntentionCount; ++i) {
        out += std::string(to_string(static_cast<Intention>(i))) + ", ";
    }
    for (std::size_t k = 0; k < kAbnormal.size(); ++k)
        out += std::string(kAbnormal[k]) + (k + 1 < kAbnormal.size() ? ", " : "");
    return out;
}

double finite_at_least(JsonObject& o, std::string_view key, double lo, double fallback) {
    const double v = o.number_or(key, fallback);
    if (v < lo) o.fail(key, "must be at least " + std::to_string(lo) + ", got " + std::to_string(v));
    return v;
}

/// Kahn's algorithm; empty when the graph has a cycle.
std::vector<std::size_t> topological_order(std::size_t nodes, std::span<const LinkSpec> links) {
    std::vector<int> in(nodes, 0);
    for (const LinkSpec& l : links) ++in[l.to];
    std::vector<std::size_t> ready, order;
    for (std::size_t n = 0; n < nodes; ++n) {
        if (in[n] == 0) ready.push_back(n);
    }
    while (!ready.empty()) {
        const std::size_t n = ready.front();
        ready.erase(ready.begin());
        order.push_back(n);
        for (const LinkSpec& l : links) {
            if (l.from == n && --in[l.to] == 0) ready.push_back(l.to);
        }
    }
    if (order.size() != nodes) order.clear();
    return order;
}

}  // namespace

std::span<const std::string_view> abnormal_behaviours() { return kAbnormal; }

std::optional<std::size_t> NetworkSpec::node(std::string_view id) const {
    for (std::size_t n = 0; n < nodes.size(); ++n) {
        if (nodes[n].id == id) return n;
    }
    return std::nullopt;
}

NetworkSpec network_from_json(const nlohmann::json& document, const std::string& source) {
    JsonObject root(document, "", source);
    const auto version = root.unsigned_integer("navint_network");
    if (version != 1) root.fail("navint_network", "unsupported version " + std::to_string(version) + " (expected 1)");
    NetworkSpec spec;
    spec.name = root.string("name");
    spec.description = root.string_or("description", "");
    spec.decay = root.number_or("decay", 0.9);
    if (!(spec.decay > 0.0 && spec.decay <= 1.0)) root.fail("decay", "must be in (0, 1]");
    if (root.has("hostile")) {
        // A threat network, generated from its list of hostile evidence.
        const auto& list = root.array("hostile");
        std::vector<std::pair<std::string, double>> hostile;
        for (std::size_t k = 0; k < list.size(); ++k) {
            JsonObject o(list[k], root.pointer("hostile") + "/" + std::to_string(k), source);
            const std::string e = o.string("evidence");
            if (!known_evidence(e))
                o.fail("evidence", "unknown evidence '" + e + "' (expected one of " + evidence_names() + ")");
            hostile.emplace_back(e, o.number_or("weight", 1.0));
            o.finish();
        }
        if (hostile.empty()) root.fail("hostile", "a threat network needs at least one hostile item");
        root.finish();
        NetworkSpec generated = threat_network(hostile, spec.decay);
        generated.name = spec.name;
        generated.description = spec.description;
        return generated;
    }
    const auto& nodes = root.array("nodes");
    if (nodes.empty()) root.fail("nodes", "a network needs at least one node");
    std::map<std::string, std::size_t, std::less<>> index;
    for (std::size_t n = 0; n < nodes.size(); ++n) {
        JsonObject o(nodes[n], root.pointer("nodes") + "/" + std::to_string(n), source);
        NodeSpec node;
        node.id = o.string("id");
        if (node.id.empty()) o.fail("id", "must not be empty");
        if (index.count(node.id)) o.fail("id", "duplicate node id '" + node.id + "'");
        node.description = o.string_or("description", "");
        node.fire_threshold = finite_at_least(o, "fire", 0.0, 0.0);
        if (const auto d = o.optional_number("detect")) node.detect_threshold = *d;
        if (const auto d = o.optional_number("decay")) {
            if (!(*d > 0.0 && *d <= 1.0)) o.fail("decay", "must be in (0, 1]");
            node.decay = *d;
        }
        node.ordered = o.boolean_or("ordered", false);
        if (o.has("input")) {
            JsonObject in = o.object("input");
            OriginInput input;
            input.evidence = in.string("evidence");
            if (!known_evidence(input.evidence)) {
                in.fail("evidence",
                        "unknown evidence '" + input.evidence + "' (expected one of " + evidence_names() + ")");
            }
            input.min_actors = static_cast<int>(in.unsigned_integer_or("min_actors", 1, 1000));
            if (input.min_actors < 1) in.fail("min_actors", "must be at least 1");
            input.min_steps = static_cast<int>(in.unsigned_integer_or("min_steps", 1, 1000));
            if (input.min_steps < 1) in.fail("min_steps", "must be at least 1");
            const std::string aspect = in.string_or("aspect", "any");
            if (aspect == "any") {
                input.aspect = Aspect::any;
            } else if (aspect == "ahead") {
                input.aspect = Aspect::ahead;
            } else if (aspect == "abeam") {
                input.aspect = Aspect::abeam;
            } else if (aspect == "astern") {
                input.aspect = Aspect::astern;
            } else {
                in.fail("aspect", "unknown aspect '" + aspect + "' (expected any, ahead, abeam or astern)");
            }
            input.gain = in.number_or("gain", 1.0);
            input.per_actor = in.boolean_or("per_actor", false);
            in.finish();
            node.input = input;
        }
        o.finish();
        index.emplace(node.id, n);
        spec.nodes.push_back(std::move(node));
    }
    const auto& links = root.array("links");
    for (std::size_t k = 0; k < links.size(); ++k) {
        JsonObject o(links[k], root.pointer("links") + "/" + std::to_string(k), source);
        LinkSpec link;
        const std::string from = o.string("from");
        const std::string to = o.string("to");
        const auto f = index.find(from);
        if (f == index.end()) o.fail("from", "no node '" + from + "'");
        const auto t = index.find(to);
        if (t == index.end()) o.fail("to", "no node '" + to + "'");
        if (f->second == t->second) o.fail("to", "a node cannot link to itself");
        link.from = f->second;
        link.to = t->second;
        link.weight = o.number_or("weight", 1.0);
        o.finish();
        spec.links.push_back(link);
    }
    root.finish();
    spec.order = topological_order(spec.nodes.size(), spec.links);
    if (spec.order.empty()) root.fail("links", "the links form a cycle: activation networks must be acyclic");
    for (std::size_t n = 0; n < spec.nodes.size(); ++n) {
        const bool has_incoming =
            std::any_of(spec.links.begin(), spec.links.end(), [n](const LinkSpec& l) { return l.to == n; });
        if (!spec.nodes[n].input && !has_incoming) {
            root.fail("nodes", "node '" + spec.nodes[n].id + "' has neither an input nor an incoming link");
        }
        if (spec.nodes[n].ordered && !has_incoming) {
            root.fail("nodes", "node '" + spec.nodes[n].id + "' is ordered but has no incoming links");
        }
    }
    return spec;
}

NetworkSpec load_network(const std::filesystem::path& path) {
    return network_from_json(read_json_file(path), path.string());
}

NetworkSpec threat_network(std::span<const std::pair<std::string, double>> hostile, double decay) {
    NetworkSpec spec;
    spec.name = "threat";
    spec.description = "general threat level of a naval vessel, from hostile intentions and abnormal behaviours";
    spec.decay = decay;
    for (const auto& [evidence, weight] : hostile) {
        if (!known_evidence(evidence)) throw ConfigError("threat network: unknown evidence '" + evidence + "'");
        NodeSpec n;
        n.id = evidence;
        n.input = OriginInput{evidence, 1, 1, Aspect::any, 1.0, true};
        n.fire_threshold = 0.5;
        spec.nodes.push_back(n);
    }
    NodeSpec threat;
    threat.id = "threat";
    threat.fire_threshold = std::numeric_limits<double>::max();  // the level itself; it feeds nothing
    spec.nodes.push_back(threat);
    for (std::size_t k = 0; k < hostile.size(); ++k) spec.links.push_back({k, hostile.size(), hostile[k].second});
    spec.order = topological_order(spec.nodes.size(), spec.links);
    return spec;
}

ActivationNetwork::ActivationNetwork(const NetworkSpec& spec) : spec_(&spec) {
    incoming_.resize(spec.nodes.size());
    for (std::size_t k = 0; k < spec.links.size(); ++k) incoming_[spec.links[k].to].push_back(k);
    reset();
}

void ActivationNetwork::reset() {
    activation_.assign(spec_->nodes.size(), 0.0);
    fired_.assign(spec_->nodes.size(), 0);
    latched_.assign(spec_->nodes.size(), {});
    for (std::size_t n = 0; n < spec_->nodes.size(); ++n) latched_[n].assign(incoming_[n].size(), 0);
}

void ActivationNetwork::step(std::span<const double> inputs) {
    std::fill(fired_.begin(), fired_.end(), 0);
    for (const std::size_t n : spec_->order) {
        const NodeSpec& node = spec_->nodes[n];
        double incoming = node.input && n < inputs.size() ? inputs[n] : 0.0;
        auto& latched = latched_[n];
        if (node.ordered) {
            // Inputs latch in sequence: the k-th only once the ones before it have.
            bool earlier = true;
            for (std::size_t k = 0; k < incoming_[n].size(); ++k) {
                if (earlier && fired_[spec_->links[incoming_[n][k]].from] != 0) latched[k] = 1;
                earlier = earlier && latched[k] != 0;
            }
        }
        const bool open = !node.ordered || std::all_of(latched.begin(), latched.end(), [](auto l) { return l != 0; });
        if (open) {
            for (const std::size_t k : incoming_[n]) {
                const LinkSpec& link = spec_->links[k];
                if (fired_[link.from] != 0) incoming += activation_[link.from] * link.weight;
            }
        }
        const double decay = node.decay.value_or(spec_->decay);
        activation_[n] = std::max((activation_[n] + incoming) * decay, 0.0);
        fired_[n] = activation_[n] > node.fire_threshold ? 1 : 0;
    }
}

bool ActivationNetwork::detected(std::size_t node) const {
    const auto& t = spec_->nodes[node].detect_threshold;
    return t && activation_[node] >= *t;
}

}  // namespace navint::planner
