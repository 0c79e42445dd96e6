#include "navint/planner/planner.hpp"

#include "point_grid.hpp"

#include "navint/common/error.hpp"
#include "navint/common/helper_pool.hpp"
#include "navint/common/json_reader.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iterator>
#include <thread>
#include <unordered_map>
#include <unordered_set>

namespace navint::planner {

const char* to_string(PlannerAlert::Kind kind) {
    switch (kind) {
        case PlannerAlert::Kind::group_formed:
            return "group_formed";
        case PlannerAlert::Kind::group_broken:
            return "group_broken";
        case PlannerAlert::Kind::hiding:
            return "hiding";
        case PlannerAlert::Kind::plan_detected:
            return "plan_detected";
    }
    return "alert";
}

NetworkSet load_networks(const std::filesystem::path& dir) {
    if (!std::filesystem::is_directory(dir)) throw FileError(dir.string(), "", "not a directory of network files");
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        if (e.path().extension() == ".json") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    NetworkSet set;
    for (const auto& f : files) {
        const nlohmann::json document = read_json_file(f);
        NetworkSpec spec = network_from_json(document, f.string());
        if (document.is_object() && document.contains("hostile")) {
            if (set.threat) throw FileError(f.string(), "/hostile", "a second threat network (one per directory)");
            set.threat = std::move(spec);
        } else {
            set.plans.push_back(std::move(spec));
        }
    }
    if (set.plans.empty() && !set.threat) throw FileError(dir.string(), "", "no network files (*.json) here");
    return set;
}

namespace {

/// Per node of a network: the origin nodes it draws on (itself included), for the members of a plan.
std::vector<std::vector<std::size_t>> origin_ancestors(const NetworkSpec& spec) {
    std::vector<std::vector<std::size_t>> out(spec.nodes.size());
    for (const std::size_t n : spec.order) {  // predecessors come first
        if (spec.nodes[n].input) out[n].push_back(n);
        for (const LinkSpec& l : spec.links) {
            if (l.to == n) out[n].insert(out[n].end(), out[l.from].begin(), out[l.from].end());
        }
        std::sort(out[n].begin(), out[n].end());
        out[n].erase(std::unique(out[n].begin(), out[n].end()), out[n].end());
    }
    return out;
}

std::string plan_name(const NetworkSpec& spec, const NodeSpec& node) {
    return node.id == spec.name ? node.id : spec.name + "/" + node.id;
}

/// The ids for an alert's text, the first `shown` of them and how many more: a group of thousands
/// (at 10,000 ships) would make every alert sample as long; the alert's member list keeps them all.
/// (Appended, not streamed: a frame at thousands of ships raises hundreds of alerts, and a string
/// stream's set-up was a third of writing their texts.)
std::string join(const std::vector<std::uint32_t>& ids, std::size_t shown = 12) {
    std::string s;
    for (std::size_t i = 0; i < ids.size() && i < shown; ++i) {
        if (i > 0) s += ", ";
        s += std::to_string(ids[i]);
    }
    if (ids.size() > shown) s += " and " + std::to_string(ids.size() - shown) + " more";
    return s;
}

}  // namespace

struct Planner::Impl {
    struct Template {
        const NetworkSpec* spec = nullptr;
        bool threat = false;
        std::vector<std::vector<std::size_t>> ancestors;
        std::vector<std::string> node_names;  // "network/node"
        std::vector<std::string> plan_names;  // per node, for detect nodes
        std::optional<std::size_t> threat_node;
    };
    /// The ships that fed one node within the member memory, each with the last time it did, sorted
    /// by ship: a flat list, as every frame reads all of it to let the lapsed go (a map's walk was a
    /// fifth of a step at 20,000 ships).
    struct Evidence {
        std::vector<std::pair<std::uint32_t, double>> last;  // (ship, when last seen), sorted by ship
        double oldest = 0.0;  // no entry is older (a bound: an entry fed again may be newer now)

        void fed(std::uint32_t ship, double t) {
            const auto it = std::lower_bound(last.begin(), last.end(), ship,
                                             [](const auto& e, std::uint32_t s) { return e.first < s; });
            if (it != last.end() && it->first == ship) {
                it->second = t;
            } else {
                if (last.empty()) oldest = t;
                last.insert(it, {ship, t});
            }
        }
        /// Drops the ships last seen more than memory_s before t (the list is walked only when its
        /// oldest entry may be one).
        void forget_before(double t, double memory_s) {
            if (last.empty() || t - oldest <= memory_s) return;
            std::erase_if(last, [&](const auto& e) { return t - e.second > memory_s; });
            oldest = t;
            for (const auto& e : last) oldest = std::min(oldest, e.second);
        }
    };
    struct Instance {
        const Template* tmpl;
        ActivationNetwork network;
        std::vector<Evidence> evidence;  // per node
        std::vector<std::uint8_t> detected;
        explicit Instance(const Template& t)
            : tmpl(&t), network(*t.spec), evidence(t.spec->nodes.size()), detected(t.spec->nodes.size(), 0) {}
    };

    NetworkSet networks;
    PlannerOptions options;
    std::vector<Template> templates;
    std::map<std::uint32_t, std::string> names;
    std::map<std::uint32_t, std::vector<Instance>> instances;  // per naval vessel
    HidingTracker hiding;
    // The keys of instances (set_agents), hashed: a lookup per recognized pair, before the networks'
    // threads start (a binary search over the sorted vessels was 0.3 ms of a step at 16,000 ships,
    // 7,560 pairs).
    std::unordered_set<std::uint32_t> vessels;
    bool groups_are_evidence = false;  // some network reads group_formed or group_broken (the shipped ones do not)
    // Frames in a row recognized, per (actor, target, intention), sorted by that key: a sorted
    // vector, not a map (hundreds of thousands of pairs a frame at thousands of ships).
    std::vector<std::pair<std::tuple<std::uint32_t, std::uint32_t, Intention>, int>> streaks;
    GroupTracker groups;
    PlannerOutput out;

    Impl(NetworkSet n, PlannerOptions o) : networks(std::move(n)), options(o) {
        auto add = [this](const NetworkSpec& spec, bool threat) {
            Template t;
            t.spec = &spec;
            t.threat = threat;
            t.ancestors = origin_ancestors(spec);
            for (const NodeSpec& node : spec.nodes) {
                t.node_names.push_back(spec.name + "/" + node.id);
                t.plan_names.push_back(plan_name(spec, node));
                if (node.input && (node.input->evidence == "group_formed" || node.input->evidence == "group_broken"))
                    groups_are_evidence = true;
            }
            if (threat) t.threat_node = spec.node("threat");
            templates.push_back(std::move(t));
        };
        for (const NetworkSpec& spec : networks.plans) add(spec, false);
        if (networks.threat) add(*networks.threat, true);
        for (const Template& t : templates) {
            nodes_per_vessel += t.spec->nodes.size();
            if (t.threat_node) ++threats_per_vessel;
        }
        const auto cores = static_cast<int>(std::thread::hardware_concurrency());
        threads = options.threads > 0 ? options.threads : std::clamp(cores, 1, 8);
    }

    std::string name(std::uint32_t id) const {
        const auto it = names.find(id);
        return it == names.end() ? "ship " + std::to_string(id) : it->second + " (" + std::to_string(id) + ")";
    }

    void alert(PlannerAlert::Kind kind, bool active, std::uint32_t subject, std::uint32_t other,
               std::vector<std::uint32_t> members, std::string text) {
        out.alerts.push_back({kind, active, subject, other, std::move(members), std::move(text)});
    }

    void update_hiding(const PlannerFrame& f) {
        if (!f.views) return;
        for (const HidingEvent& e : hiding.update(f.sim_time_s, f.poses, *f.views, vessels)) {
            std::string text = name(e.ship);
            switch (e.why) {
                case HidingEvent::Why::projection_in_view:
                    text += " hides from " + name(e.vessel) + ": its projected position is in view, the ship is not";
                    break;
                case HidingEvent::Why::into_cover:
                    text += " hides from " + name(e.vessel) + ": it makes for the cover of " + name(e.cover);
                    break;
                case HidingEvent::Why::seen:
                    text += " is in view of " + name(e.vessel) + " again, not making for cover";
                    break;
                case HidingEvent::Why::gone:
                    text += " is gone";
                    break;
            }
            alert(PlannerAlert::Kind::hiding, e.started, e.ship, e.vessel, {e.ship}, std::move(text));
        }
    }

    /// The follow groups' events: their alerts appended to `alerts`, and their abnormal behaviours to
    /// `abnormal`, which is null where no network reads them. Counts the follows and the events in
    /// `times` (step() writes its other fields only after the groups are done).
    void update_groups(const PlannerFrame& f, std::span<const Recognized> recognized, std::vector<Abnormal>* abnormal,
                       std::vector<PlannerAlert>& alerts) {
        std::vector<std::pair<std::uint32_t, std::uint32_t>> follows;
        for (const Recognized& r : recognized) {
            if (r.intention == Intention::follow) follows.emplace_back(r.actor, r.target);
        }
        const std::vector<GroupEvent> events = groups.update(follows);
        times.follows = follows.size();
        times.group_events = events.size();
        if (events.empty()) return;
        // As evidence only where a network reads it (the shipped ones do not: alerts only).
        PointGrid vessel_grid(options.group_radius_m);  // the vessels where they are
        std::vector<std::uint32_t> vessel_ids;
        for (auto it = instances.begin(); abnormal && it != instances.end(); ++it) {
            const auto vp = f.poses.find(it->first);
            if (vp == f.poses.end()) continue;
            vessel_grid.add(vp->second.position);
            vessel_ids.push_back(it->first);
        }
        std::vector<std::uint8_t> near(vessel_ids.size(), 0);
        for (const GroupEvent& e : events) {
            const bool formed = e.kind == GroupEvent::Kind::formed;
            alerts.push_back({formed ? PlannerAlert::Kind::group_formed : PlannerAlert::Kind::group_broken, formed,
                              e.ships.empty() ? 0 : e.ships.front(), 0, e.members,
                              (formed ? "group formed: " : "group broke up: ") + join(e.members) +
                                  (formed ? " (joined: " : " (left: ") + join(e.ships) + ")"});
            if (!abnormal) continue;
            // The vessels near a member: those in the cells around each member's, within the radius.
            std::fill(near.begin(), near.end(), 0);
            for (const std::uint32_t m : e.members) {
                const auto p = f.poses.find(m);
                if (p != f.poses.end()) vessel_grid.near(p->second.position, [&near](std::size_t k) { near[k] = 1; });
            }
            for (std::size_t k = 0; k < near.size(); ++k) {
                if (!near[k]) continue;
                const std::uint32_t vessel = vessel_ids[k];
                for (const std::uint32_t ship : e.ships) {
                    abnormal->push_back({formed ? "group_formed" : "group_broken", ship, vessel});
                }
            }
        }
    }

    /// One vessel's share of a step: its plans and alerts (concatenated in vessel order after the
    /// step, so that the output is the same at any thread count) and its scratch.
    struct VesselWork {
        std::uint32_t vessel = 0;
        std::vector<Instance>* instances = nullptr;
        std::vector<PlanDetection> plans;
        std::vector<PlannerAlert> alerts;
        std::vector<std::vector<std::uint32_t>> actors;  // per node: the ships that showed its evidence
    };
    std::vector<VesselWork> work;  // per vessel, in vessel order (set_agents)
    std::size_t nodes_per_vessel = 0;
    std::size_t threats_per_vessel = 0;
    bool nodes_named = false;  // out.nodes' names and targets are those of this layout (set_agents)
    int threads = 1;
    std::optional<HelperPool> pool;  // threads - 1 helpers, from the first step with many vessels
    PlannerStepTimes times;

    /// One vessel's instances: their evidence and activation, node levels and threat written in its
    /// own places of out.nodes and out.threats, its plans and alerts into w.
    void step_vessel(VesselWork& w, std::size_t index, const PlannerFrame& f, std::span<const Recognized> theirs,
                     std::span<const Abnormal> their_abnormal) {
        std::size_t node = index * nodes_per_vessel;
        std::size_t threat = index * threats_per_vessel;
        for (Instance& inst : *w.instances) {
            const Template& t = *inst.tmpl;
            const NetworkSpec& spec = *t.spec;
            const auto inputs = origin_inputs(spec, w.vessel, theirs, their_abnormal, f.poses, &w.actors);
            inst.network.step(inputs);
            for (std::size_t n = 0; n < spec.nodes.size(); ++n) {
                if (inputs[n] > 0.0) {
                    for (const std::uint32_t a : w.actors[n]) inst.evidence[n].fed(a, f.sim_time_s);
                }
                inst.evidence[n].forget_before(f.sim_time_s, options.member_memory_s);
                // In place: the same nodes in the same order every frame, named once per layout
                // (a copy of each name was most of the allocations of a step).
                NodeLevel& level = out.nodes[node++];
                if (!nodes_named) {
                    level.node = t.node_names[n];
                    level.target = w.vessel;
                }
                level.activation = inst.network.activation(n);
            }
            if (t.threat_node) out.threats[threat++] = {w.vessel, inst.network.activation(*t.threat_node)};
            for (std::size_t n = 0; n < spec.nodes.size(); ++n) {
                if (!spec.nodes[n].detect_threshold) continue;
                const bool now = inst.network.detected(n);
                const bool was = inst.detected[n] != 0;
                if (!now && !was) continue;  // the members are wanted only for a detection or its end
                // The ships of its origin nodes' evidence (each list sorted by ship), merged.
                std::vector<std::uint32_t> m;
                std::size_t members = 0;
                for (const std::size_t o : t.ancestors[n]) members += inst.evidence[o].last.size();
                m.reserve(members);
                for (const std::size_t o : t.ancestors[n]) {
                    for (const auto& [ship, when] : inst.evidence[o].last) m.push_back(ship);
                }
                if (t.ancestors[n].size() > 1) {
                    std::sort(m.begin(), m.end());
                    m.erase(std::unique(m.begin(), m.end()), m.end());
                }
                if (now) w.plans.push_back({t.plan_names[n], w.vessel, m, inst.network.activation(n)});
                if (now != was) {
                    std::string text = t.plan_names[n] + (now ? " against " : " no longer against ") + name(w.vessel) +
                                       (m.empty() ? std::string() : " by " + join(m));
                    const std::uint32_t first = m.empty() ? 0 : m.front();
                    w.alerts.push_back(
                        {PlannerAlert::Kind::plan_detected, now, first, w.vessel, std::move(m), std::move(text)});
                    inst.detected[n] = now ? 1 : 0;
                }
            }
        }
    }

    /// Whether this step's networks run on several threads.
    bool parallel() const { return threads > 1 && work.size() >= kParallelVessels; }

    /// Every vessel's instances; with `beside`, that too, as the first item of the threads' list
    /// (the caller takes it first: it runs beside the vessels that helpers take).
    void step_instances(const PlannerFrame& f, std::span<const Recognized> recognized, std::vector<Abnormal>& abnormal,
                        const std::function<void()>& beside = {}) {
        // The intentions toward naval vessels, by vessel: each vessel's evidence is one run of them.
        std::vector<Recognized> toward_vessels;
        for (const Recognized& r : recognized) {
            if (vessels.count(r.target)) toward_vessels.push_back(r);
        }
        const auto by_target = [](const Recognized& a, const Recognized& b) { return a.target < b.target; };
        std::stable_sort(toward_vessels.begin(), toward_vessels.end(), by_target);
        // Likewise the abnormal behaviours (group events alone can be thousands a step at thousands
        // of ships: each vessel's networks read only their own).
        const auto about = [](const Abnormal& a, const Abnormal& b) { return a.target < b.target; };
        std::stable_sort(abnormal.begin(), abnormal.end(), about);
        if (out.nodes.size() != work.size() * nodes_per_vessel) nodes_named = false;
        out.nodes.resize(work.size() * nodes_per_vessel);
        out.threats.resize(work.size() * threats_per_vessel);
        const auto step_one = [&](std::size_t i) {
            VesselWork& w = work[i];
            w.plans.clear();
            w.alerts.clear();
            Recognized key;
            key.target = w.vessel;
            const auto toward = std::equal_range(toward_vessels.begin(), toward_vessels.end(), key, by_target);
            Abnormal akey;
            akey.target = w.vessel;
            const auto concern = std::equal_range(abnormal.begin(), abnormal.end(), akey, about);
            step_vessel(w, i, f, {toward.first, toward.second}, {concern.first, concern.second});
        };
        times.networks_threads = parallel() ? threads : 1;
        if (times.networks_threads > 1) {
            if (!pool) pool.emplace(static_cast<std::size_t>(threads - 1));
            // Each vessel's instances, evidence and output places are its own; names, poses and the
            // frame's intentions are only read.
            const std::size_t first = beside ? 1 : 0;
            pool->run(first + work.size(), 16, [&](std::size_t i) {
                if (i < first) {
                    beside();
                } else {
                    step_one(i - first);
                }
            });
        } else {
            if (beside) beside();
            for (std::size_t i = 0; i < work.size(); ++i) step_one(i);
        }
        nodes_named = true;
        for (VesselWork& w : work) {
            std::move(w.plans.begin(), w.plans.end(), std::back_inserter(out.plans));
            std::move(w.alerts.begin(), w.alerts.end(), std::back_inserter(out.alerts));
        }
    }
};

Planner::Planner(NetworkSet networks, PlannerOptions options)
    : impl_(std::make_unique<Impl>(std::move(networks), options)) {}

Planner::~Planner() = default;

void Planner::set_agents(std::span<const AgentSpec> agents) {
    auto& d = *impl_;
    d.names.clear();
    d.hiding.set_agents(agents);
    std::unordered_set<std::uint32_t>& vessels = d.vessels;
    vessels.clear();
    vessels.max_load_factor(0.5F);
    for (const AgentSpec& a : agents) {
        d.names[a.id] = a.name;
        if (a.agent_class == AgentClass::navy) vessels.insert(a.id);
    }
    for (auto it = d.instances.begin(); it != d.instances.end();) {
        it = vessels.count(it->first) ? std::next(it) : d.instances.erase(it);
    }
    for (const std::uint32_t v : vessels) {
        if (d.instances.count(v)) continue;
        auto& list = d.instances[v];
        list.reserve(d.templates.size());
        for (const auto& t : d.templates) list.emplace_back(t);
    }
    d.work.clear();
    for (auto& [vessel, list] : d.instances) d.work.push_back({vessel, &list, {}, {}, {}});
    d.nodes_named = false;
}

const PlannerOutput& Planner::step(const PlannerFrame& f) {
    auto& d = *impl_;
    // How long each intention has held (the frame's own held_steps are ignored: the planner counts).
    // In key order (a recognizer publishes its pairs actor-major, so one shard's already are): the
    // streaks are found by walking this and the last frame's sorted list side by side.
    using Clock = std::chrono::steady_clock;
    const auto seconds = [](Clock::time_point a, Clock::time_point b) {
        return std::chrono::duration<double>(b - a).count();
    };
    const auto started = Clock::now();
    std::vector<Recognized> recognized = f.recognized;
    const auto key_of = [](const Recognized& r) { return std::tuple(r.actor, r.target, r.intention); };
    const auto by_key = [&key_of](const Recognized& a, const Recognized& b) { return key_of(a) < key_of(b); };
    if (!std::is_sorted(recognized.begin(), recognized.end(), by_key))
        std::sort(recognized.begin(), recognized.end(), by_key);
    decltype(d.streaks) streaks;
    streaks.reserve(recognized.size());
    auto before = d.streaks.begin();
    for (Recognized& r : recognized) {
        const auto key = key_of(r);
        while (before != d.streaks.end() && before->first < key) ++before;
        r.held_steps = (before != d.streaks.end() && before->first == key ? before->second : 0) + 1;
        if (streaks.empty() || streaks.back().first != key) streaks.emplace_back(key, r.held_steps);
    }
    d.streaks = std::move(streaks);
    // The last frame's output, emptied (out.nodes and out.threats are rewritten in place by
    // step_instances).
    d.out.plans.clear();
    d.out.alerts.clear();
    d.out.frame = f.frame;
    d.out.sim_time_s = f.sim_time_s;
    const auto counted = Clock::now();
    d.update_hiding(f);
    const std::size_t hiding_alerts = d.out.alerts.size();
    const auto hidden = Clock::now();
    std::vector<Abnormal> abnormal;
    // Where no network reads the groups (the shipped ones do not) and the networks run on several
    // threads, the groups are found beside them; else before them, their events gathered with the
    // other abnormal behaviours. Their alerts go after the hiding alerts, before the vessels'.
    const bool groups_beside = !d.groups_are_evidence && d.parallel();
    std::vector<PlannerAlert> group_alerts;
    double groups_s = 0.0;
    const auto find_groups = [&] {
        const auto from = Clock::now();
        d.update_groups(f, recognized, d.groups_are_evidence ? &abnormal : nullptr, group_alerts);
        groups_s = seconds(from, Clock::now());
    };
    if (!groups_beside) find_groups();
    for (const auto& [vessel, ship] : d.hiding.hiding()) abnormal.push_back({"hiding", ship, vessel});
    for (const LawViolation& v : f.violations) {
        // The kind as the list of abnormal behaviours spells it (static): networks read no other.
        const auto kinds = abnormal_behaviours();
        const auto kind = std::find(kinds.begin(), kinds.end(), v.kind);
        if (kind != kinds.end()) abnormal.push_back({*kind, v.subject, v.vessel});
    }
    const auto gathered = Clock::now();
    d.step_instances(f, recognized, abnormal, groups_beside ? std::function<void()>(find_groups) : nullptr);
    d.out.alerts.insert(d.out.alerts.begin() + static_cast<std::ptrdiff_t>(hiding_alerts),
                        std::make_move_iterator(group_alerts.begin()), std::make_move_iterator(group_alerts.end()));
    const auto stepped = Clock::now();
    d.times.intentions_s = seconds(started, counted);
    d.times.hiding_s = seconds(counted, hidden);
    d.times.groups_s = groups_beside ? groups_s : seconds(hidden, gathered);
    d.times.networks_s = seconds(gathered, stepped);  // with the groups beside them, theirs included
    d.times.groups_beside_networks = groups_beside;
    return d.out;
}

const NetworkSet& Planner::networks() const { return impl_->networks; }

std::vector<std::uint32_t> Planner::vessels() const {
    std::vector<std::uint32_t> out;
    for (const auto& [v, unused] : impl_->instances) out.push_back(v);
    return out;
}

const PlannerOutput& Planner::latest() const { return impl_->out; }

const PlannerStepTimes& Planner::last_step_times() const { return impl_->times; }

int Planner::threads() const { return impl_->threads; }

}  // namespace navint::planner
