#include "highlevel.hpp"

#include "navint/kernels/frame_recognizer.hpp"
#include "navint/simulator/runner.hpp"
#include "navint/visibility/visibility.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace navint::tools {

bool observe_frame(kernels::FrameRecognizer& recognizer, visibility::Visibility* sight, double sim_time_s,
                   std::span<const kernels::AgentSample> agents, std::span<const visibility::ShipState> ships) {
    if (sight == nullptr) return recognizer.observe(sim_time_s, agents);
    sight->update(sim_time_s, ships);
    return recognizer.observe(
        sim_time_s, agents, [sight](std::uint32_t actor, std::uint32_t target) { return sight->sees(target, actor); });
}

std::vector<planner::VesselView> vessel_views(const visibility::Visibility& sight,
                                              std::span<const std::uint32_t> vessels) {
    std::vector<planner::VesselView> views;
    for (const std::uint32_t v : vessels) {
        const visibility::ObserverView* view = sight.view(v);
        if (view == nullptr) continue;
        planner::VesselView pv;
        pv.observer = v;
        for (const auto& c : view->visible) pv.visible.push_back(c.id);
        for (const auto& l : view->lost) pv.lost.push_back({l.id, l.projected, l.projection_in_view});
        views.push_back(std::move(pv));
    }
    return views;
}

std::vector<PipelineStep> run_pipeline(const Scenario& scenario, const ModelSet& models,
                                       const planner::NetworkSet& networks, const PipelineOptions& options,
                                       const std::function<void(const PipelineStep&)>& on_step) {
    sim::Runner runner(scenario);
    kernels::FrameRecognizer recognizer(models, kernels::CoreKind::cpu);
    recognizer.set_symbol_phase(options.symbol_phase_s);
    std::optional<visibility::Visibility> sight;
    if (options.visibility) sight.emplace(scenario.land, scenario.agents);
    planner::Planner planner(networks);
    planner.set_agents(scenario.agents);
    const std::vector<std::uint32_t> navy = planner.vessels();

    std::vector<PipelineStep> steps;
    std::vector<kernels::AgentSample> agents;
    std::vector<visibility::ShipState> ships;
    std::map<std::tuple<int, std::uint32_t, std::uint32_t>, planner::LawViolation> violations;
    std::set<std::pair<std::uint32_t, std::uint32_t>> hiding;
    const auto frames = static_cast<std::uint64_t>(std::llround(scenario.duration_s * scenario.physics_hz));
    for (std::uint64_t f = 0; f <= frames; ++f) {
        if (f > 0) runner.step();
        const sim::World& world = runner.world();
        for (const sim::Event& e : world.events()) {
            if (e.kind != sim::EventKind::restricted_zone && e.kind != sim::EventKind::wake_zone) continue;
            const auto key = std::tuple(static_cast<int>(e.kind), e.subject, e.other);
            if (e.active) {
                violations[key] = {e.kind == sim::EventKind::restricted_zone ? "restricted_zone" : "wake_zone",
                                   e.subject, e.other};
            } else {
                violations.erase(key);
            }
        }
        const auto states = world.states();
        const double t = world.sim_time_s();
        agents.resize(states.size());
        ships.resize(states.size());
        for (std::size_t i = 0; i < states.size(); ++i) {
            const std::uint32_t id = scenario.agents[i].id;
            agents[i] = {id, {states[i].position, states[i].heading_rad, states[i].speed_mps}};
            ships[i] = {id, states[i].position, states[i].heading_rad, states[i].speed_mps};
        }
        if (!observe_frame(recognizer, sight ? &*sight : nullptr, t, agents, ships)) continue;

        planner::PlannerFrame frame;
        frame.frame = world.frame();
        frame.sim_time_s = t;
        for (const auto& a : agents)
            frame.poses[a.id] = {a.kinematics.position, a.kinematics.heading_rad, a.kinematics.speed_mps};
        for (const auto& r : recognizer.recognitions()) {
            frame.recognized.push_back(
                {r.actor, r.target, models.models[static_cast<std::size_t>(r.result.model)].intention});
        }
        if (sight) frame.views = vessel_views(*sight, navy);
        for (const auto& [key, v] : violations) frame.violations.push_back(v);

        PipelineStep step;
        step.time_s = t;
        step.recognized = frame.recognized;
        step.planner = planner.step(frame);
        for (const planner::PlannerAlert& a : step.planner.alerts) {
            if (a.kind != planner::PlannerAlert::Kind::hiding) continue;
            if (a.active) {
                hiding.insert({a.other, a.subject});
            } else {
                hiding.erase({a.other, a.subject});
            }
        }
        step.hiding = hiding;
        if (on_step) on_step(step);
        steps.push_back(std::move(step));
    }
    return steps;
}

bool key_recognized(const TruthLabel& label, const PipelineStep& s) {
    if (label.intention == Intention::hide) return s.hiding.count({label.target, label.actor}) != 0;
    return std::any_of(s.recognized.begin(), s.recognized.end(), [&](const planner::Recognized& r) {
        return r.actor == label.actor && r.target == label.target && r.intention == label.intention;
    });
}

ComplexResult evaluate_complex(const Scenario& scenario, const std::vector<PipelineStep>& steps) {
    ComplexResult result;
    result.scenario = scenario.name;
    for (const TruthLabel& label : scenario.truth) {
        const double end = label.end_s.value_or(scenario.duration_s);
        std::vector<double> times;
        std::vector<bool> right;
        for (const PipelineStep& s : steps) {
            if (s.time_s < label.start_s || s.time_s > end) continue;
            times.push_back(s.time_s - label.start_s);
            right.push_back(key_recognized(label, s));
        }
        result.keys.push_back({label, judge(times, right, end - label.start_s)});
    }
    if (!result.keys.empty()) {
        double right = 0.0, early = 0.0;
        for (const KeyIntention& k : result.keys) {
            right += k.judged.final_right ? 1.0 : 0.0;
            early += k.judged.early_detection;
        }
        result.accuracy = 100.0 * right / static_cast<double>(result.keys.size());
        result.early_detection = early / static_cast<double>(result.keys.size());
    }
    return result;
}

std::optional<PlanTruth> plan_truth(const Scenario& scenario, const std::string& plan, std::uint32_t vessel,
                                    bool with_orders) {
    const bool hammer = plan == "hammer_and_anvil";
    const bool blockade = plan == "blockade" || plan == "hammer_and_anvil/blockade";
    if (!hammer && !blockade) return std::nullopt;
    auto open = [&](Intention intention, double t) {  // the ships with that intention toward the vessel
        std::set<std::uint32_t> ships;
        for (const TruthLabel& l : scenario.truth) {
            if (l.target == vessel && l.intention == intention && l.start_s <= t &&
                t <= l.end_s.value_or(scenario.duration_s))
                ships.insert(l.actor);
        }
        if (with_orders) {
            for (const AgentPlan& p : scenario.plans) {
                if (ordered(scenario, p.agent, vessel, intention, t)) ships.insert(p.agent);
            }
        }
        return ships.size();
    };
    auto holds = [&](double t) {
        const bool b = open(Intention::intercept, t) >= 3;
        return hammer ? b && open(Intention::approach, t) >= 1 : b;
    };
    // The first stretch it holds, on a 0.1 s grid of the truth labels' times.
    std::optional<PlanTruth> truth;
    for (double t = 0.0; t <= scenario.duration_s; t += 0.1) {
        if (holds(t)) {
            if (!truth) truth = PlanTruth{plan, vessel, t, t};
            truth->end_s = t;
        } else if (truth) {
            break;
        }
    }
    return truth;
}

PlanResult evaluate_plan(const PlanTruth& truth, const std::vector<PipelineStep>& steps) {
    PlanResult r;
    r.truth = truth;
    std::vector<double> times;
    std::vector<bool> right;
    for (const PipelineStep& s : steps) {
        const bool detected = std::any_of(s.planner.plans.begin(), s.planner.plans.end(), [&](const auto& p) {
            return p.plan == truth.plan && p.target == truth.vessel;
        });
        if (detected && !r.first_detected_s) r.first_detected_s = s.time_s;
        if (s.time_s < truth.start_s || s.time_s > truth.end_s) continue;
        times.push_back(s.time_s - truth.start_s);
        right.push_back(detected);
    }
    r.judged = judge(times, right, truth.end_s - truth.start_s);
    return r;
}

bool ordered(const Scenario& scenario, std::uint32_t actor, std::uint32_t target, Intention intention, double t) {
    for (const AgentPlan& plan : scenario.plans) {
        if (plan.agent != actor) continue;
        for (std::size_t k = 0; k < plan.orders.size(); ++k) {
            const Order& o = plan.orders[k];
            const bool in_force = o.at_s <= t && (k + 1 == plan.orders.size() || t < plan.orders[k + 1].at_s);
            if (in_force) return o.behaviour && o.behaviour->kind == intention && o.behaviour->target == target;
        }
    }
    return false;
}

std::vector<FalseAlarm> false_alarms(const Scenario& scenario, const std::vector<PipelineStep>& steps, int min_steps) {
    std::set<std::uint32_t> navy;
    for (const AgentSpec& a : scenario.agents) {
        if (a.agent_class == AgentClass::navy) navy.insert(a.id);
    }
    const auto labelled = [&](std::uint32_t actor, std::uint32_t vessel, Intention i, double t) {
        return ordered(scenario, actor, vessel, i, t) ||
               std::any_of(scenario.truth.begin(), scenario.truth.end(), [&](const TruthLabel& l) {
                   return l.actor == actor && l.target == vessel && l.intention == i && l.start_s <= t &&
                          t <= l.end_s.value_or(scenario.duration_s);
               });
    };
    std::vector<FalseAlarm> out;
    // Runs of unbacked hostile calls, per (actor, vessel, intention); and of unbacked plans.
    std::map<std::tuple<std::uint32_t, std::uint32_t, Intention>, std::pair<double, int>> runs;
    std::map<std::pair<std::string, std::uint32_t>, double> plan_runs;
    std::map<std::pair<std::string, std::uint32_t>, std::optional<PlanTruth>> truths;
    std::map<std::pair<std::string, std::uint32_t>, bool> detected_before;             // detected last step: backed
    std::map<std::tuple<std::uint32_t, std::uint32_t, Intention>, bool> calls_before;  // likewise
    const auto close_run = [&](const FalseAlarm& alarm, int length) {
        if (length >= min_steps) out.push_back(alarm);
    };
    double last_t = 0.0;
    for (const PipelineStep& s : steps) {
        // A call that began while a truth label backed it stays backed until it ends (the recognizer
        // holds an intention a little past the label's end, as the plans do).
        std::set<std::tuple<std::uint32_t, std::uint32_t, Intention>> now;
        std::map<std::tuple<std::uint32_t, std::uint32_t, Intention>, bool> calls_now;
        const auto call = [&](std::uint32_t actor, std::uint32_t vessel, Intention intention) {
            if (!navy.count(vessel) || navy.count(actor)) return;
            const auto key = std::tuple(actor, vessel, intention);
            const auto before = calls_before.find(key);
            const bool backed =
                before != calls_before.end() ? before->second : labelled(actor, vessel, intention, s.time_s);
            calls_now[key] = backed;
            if (!backed) now.insert(key);
        };
        for (const planner::Recognized& r : s.recognized) {
            if (r.intention == Intention::approach || r.intention == Intention::intercept)
                call(r.actor, r.target, r.intention);
        }
        for (const auto& [vessel, ship] : s.hiding) call(ship, vessel, Intention::hide);
        calls_before = std::move(calls_now);
        for (auto it = runs.begin(); it != runs.end();) {
            if (now.count(it->first)) {
                ++it->second.second;
                ++it;
                continue;
            }
            const auto& [actor, vessel, intention] = it->first;
            close_run({std::string(to_string(intention)), actor, vessel, it->second.first, last_t}, it->second.second);
            it = runs.erase(it);
        }
        for (const auto& key : now) runs.try_emplace(key, s.time_s, 1);
        // A detection that began while its truth held stays backed until it ends (the network's
        // decay outlasts the truth a little); one that began without it is a false alarm throughout.
        std::set<std::pair<std::string, std::uint32_t>> plans_now;
        std::map<std::pair<std::string, std::uint32_t>, bool> detected_now;
        for (const auto& p : s.planner.plans) {
            const auto key = std::pair(p.plan, p.target);
            auto t = truths.find(key);
            if (t == truths.end()) t = truths.emplace(key, plan_truth(scenario, p.plan, p.target, true)).first;
            const auto before = detected_before.find(key);
            const bool backed = before != detected_before.end()
                                    ? before->second
                                    : t->second && t->second->start_s <= s.time_s && s.time_s <= t->second->end_s;
            detected_now[key] = backed;
            if (!backed) plans_now.insert(key);
        }
        detected_before = std::move(detected_now);
        for (auto it = plan_runs.begin(); it != plan_runs.end();) {
            if (plans_now.count(it->first)) {
                ++it;
                continue;
            }
            out.push_back({it->first.first, 0, it->first.second, it->second, last_t});
            it = plan_runs.erase(it);
        }
        for (const auto& key : plans_now) plan_runs.try_emplace(key, s.time_s);
        last_t = s.time_s;
    }
    for (const auto& [key, run] : runs) {
        const auto& [actor, vessel, intention] = key;
        close_run({std::string(to_string(intention)), actor, vessel, run.first, last_t}, run.second);
    }
    for (const auto& [key, start] : plan_runs) out.push_back({key.first, 0, key.second, start, last_t});
    std::sort(out.begin(), out.end(), [](const FalseAlarm& a, const FalseAlarm& b) { return a.start_s < b.start_s; });
    return out;
}

double peak_threat(const std::vector<PipelineStep>& steps) {
    double peak = 0.0;
    for (const PipelineStep& s : steps) {
        for (const auto& t : s.planner.threats) peak = std::max(peak, t.level);
    }
    return peak;
}

}  // namespace navint::tools
