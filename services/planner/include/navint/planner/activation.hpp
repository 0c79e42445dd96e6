#pragma once
// Spreading-activation networks (the thesis's plan recognizer), no DDS. A network is a directed
// acyclic graph: each node i has an activation A_i, a firing threshold F_i and optionally a
// detection threshold; each link i → j a weight W_ij; the network a decay D (per node overridable).
// Every frame, in topological order, each node takes what reaches it — its origin input (evidence
// from the low-level intentions and abnormal behaviours recognized that frame) plus A_i·W_ij from
// every predecessor that fired this frame — and decays: A_j ← max((A_j + incoming)·D_j, 0). It then
// fires, once per frame at most, when A_j > F_j. Activation so accumulates across frames until what
// comes in balances the decay (A = in·D/(1 − D) under a constant input). A plan is detected while its
// node's activation reaches its detection threshold.
//
// An ordered node needs its predecessors in sequence (the order of its links in the file): each
// latches when it fires after the ones before it have latched, and the node takes activation from
// its predecessors only once all have latched — e.g. hammer and anvil needs the blockade first,
// then the approach from astern; an approach from astern before any blockade does not count.
//
// Networks are files (scenarios/networks/*.json, format in scenarios/networks/README.md), templates
// over a target vessel: the planner instantiates one per naval vessel and fills its origin inputs
// from the intentions toward that vessel.

#include "navint/common/intention.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace navint::planner {

/// Where the actor is seen from the target (an origin input may ask for one).
enum class Aspect { any, ahead, abeam, astern };

/// Evidence that feeds an origin node, counted over the actors toward one target vessel.
struct OriginInput {
    std::string evidence;  // a low-level intention ("intercept"), or an abnormal behaviour ("hiding", ...)
    int min_actors = 1;    // the input is on while at least this many distinct actors show it
    int min_steps = 1;     // a low-level intention counts once recognized this many frames in a row
    Aspect aspect = Aspect::any;
    double gain = 1.0;  // activation added per frame while on (× the number of actors when per_actor)
    bool per_actor = false;
};

struct NodeSpec {
    std::string id;
    std::string description;
    std::optional<OriginInput> input;
    double fire_threshold = 0.0;
    std::optional<double> detect_threshold;  // a plan node: detected at or above
    std::optional<double> decay;             // overrides the network's
    bool ordered = false;
};

struct LinkSpec {
    std::size_t from = 0;
    std::size_t to = 0;
    double weight = 1.0;
};

struct NetworkSpec {
    std::string name;
    std::string description;
    double decay = 0.9;
    std::vector<NodeSpec> nodes;
    std::vector<LinkSpec> links;     // in file order (an ordered node's inputs in that order)
    std::vector<std::size_t> order;  // topological order of the nodes

    std::optional<std::size_t> node(std::string_view id) const;
};

/// The abnormal behaviours an origin node may name besides the low-level intentions.
std::span<const std::string_view> abnormal_behaviours();

/// Reads and checks a network: unknown fields, unknown evidence, missing nodes, duplicate ids,
/// cycles, weights and thresholds that are not finite, a decay outside (0, 1] — each a FileError
/// naming the file, the field and the problem.
NetworkSpec load_network(const std::filesystem::path& path);
NetworkSpec network_from_json(const nlohmann::json& document, const std::string& source);

/// The general threat network of a naval vessel, generated from a list of hostile evidence with
/// weights: one origin node per item, all feeding one "threat" node (no decay override).
NetworkSpec threat_network(std::span<const std::pair<std::string, double>> hostile, double decay);

/// One instance of a network (for one target vessel).
class ActivationNetwork {
public:
    explicit ActivationNetwork(const NetworkSpec& spec);

    /// One frame: `inputs[n]` is the origin input of node n this frame (ignored for other nodes).
    void step(std::span<const double> inputs);

    const NetworkSpec& spec() const { return *spec_; }
    std::span<const double> activation() const { return activation_; }
    double activation(std::size_t node) const { return activation_[node]; }
    bool fired(std::size_t node) const { return fired_[node] != 0; }
    /// A plan node at or above its detection threshold.
    bool detected(std::size_t node) const;
    void reset();

private:
    const NetworkSpec* spec_;
    std::vector<std::vector<std::size_t>> incoming_;  // per node: its links, in file order
    std::vector<double> activation_;
    std::vector<std::uint8_t> fired_;
    std::vector<std::vector<std::uint8_t>> latched_;  // ordered nodes: per input, fired in sequence
};

}  // namespace navint::planner
