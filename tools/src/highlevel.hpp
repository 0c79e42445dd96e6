#pragma once
// The whole recognition pipeline in-process (no DDS), wired as `navint run` wires the services:
// simulator (Runner) → visibility → low-level recognizer (pairs whose target sees the actor) →
// planner (activation networks, abnormal behaviours, threat), and the evaluations of the thesis's
// Tables 4.2 (key intentions of the complex scenarios) and 5.1 (plans).

#include "lowlevel.hpp"

#include "navint/common/model.hpp"
#include "navint/common/scenario.hpp"
#include "navint/kernels/frame_recognizer.hpp"
#include "navint/planner/planner.hpp"
#include "navint/visibility/visibility.hpp"

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace navint::tools {

struct PipelineOptions {
    bool visibility = true;       // false: the recognizer sees every pair, no hiding evidence
    double symbol_phase_s = 0.0;  // FrameRecognizer::set_symbol_phase
};

/// One frame into the recognizer as `navint run` wires it: with `sight`, the views updated and only
/// the pairs whose target sees the actor recognized; without, every pair. True on a symbol step.
bool observe_frame(kernels::FrameRecognizer& recognizer, visibility::Visibility* sight, double sim_time_s,
                   std::span<const kernels::AgentSample> agents, std::span<const visibility::ShipState> ships);

/// The views of the naval vessels `vessels` as the planner takes them (those without a view skipped).
std::vector<planner::VesselView> vessel_views(const visibility::Visibility& sight,
                                              std::span<const std::uint32_t> vessels);

/// One recognition step of the pipeline.
struct PipelineStep {
    double time_s = 0.0;
    std::vector<planner::Recognized> recognized;
    std::set<std::pair<std::uint32_t, std::uint32_t>> hiding;  // (vessel, ship) in force after the step
    planner::PlannerOutput planner;
};

/// Runs the scenario to its end; `on_step`, when given, sees each step as it is made (and the
/// result keeps them all).
std::vector<PipelineStep> run_pipeline(const Scenario& scenario, const ModelSet& models,
                                       const planner::NetworkSet& networks, const PipelineOptions& options = {},
                                       const std::function<void(const PipelineStep&)>& on_step = {});

/// A key intention of a complex scenario (one of its truth labels) as the pipeline recognized it.
struct KeyIntention {
    TruthLabel label;
    Judged judged;
};

struct ComplexResult {
    std::string scenario;
    std::vector<KeyIntention> keys;
    double accuracy = 0.0;         // % of key intentions right at the end of their interval
    double early_detection = 0.0;  // mean, %
};

ComplexResult evaluate_complex(const Scenario& scenario, const std::vector<PipelineStep>& steps);
/// Whether a step recognized a key intention (hiding from the planner's hiding, others low-level).
bool key_recognized(const TruthLabel& label, const PipelineStep& step);

/// Whether the scenario orders `actor` to act out `intention` toward `target` at time t: the order in
/// force then (its latest at or before t) starts that behaviour. A complex scenario's truth labels
/// (the intervals its key intentions must hold over) start a little after the order; a call made
/// in between is right, not a false alarm.
bool ordered(const Scenario& scenario, std::uint32_t actor, std::uint32_t target, Intention intention, double t);

/// A hostile call no truth backs: an approach or intercept toward a naval vessel, or hiding from one, held for at least
/// `min_steps` recognition steps in a row while neither the scenario's truth labels nor its orders
/// (ordered()) say that pair has that intention, or a plan detected while its truth (plan_truth)
/// does not hold.
struct FalseAlarm {
    std::string what;         // "intercept", "approach", "hide", or the plan's name
    std::uint32_t actor = 0;  // 0 for plans
    std::uint32_t vessel = 0;
    double start_s = 0.0;
    double end_s = 0.0;
};
std::vector<FalseAlarm> false_alarms(const Scenario& scenario, const std::vector<PipelineStep>& steps,
                                     int min_steps = 5);

/// A plan and when the scenario's truth says it holds: blockade while at least three ships'
/// intercept labels toward the vessel are open; hammer and anvil while the blockade holds and a ship
/// approaches the vessel. With `with_orders`, a ship ordered to (ordered()) counts as one labelled:
/// what backs a detection against false alarms, while Table 5.1 is judged from the labels alone.
struct PlanTruth {
    std::string plan;  // as the planner names it ("blockade", "hammer_and_anvil/blockade", …)
    std::uint32_t vessel = 0;
    double start_s = 0.0;
    double end_s = 0.0;
};
std::optional<PlanTruth> plan_truth(const Scenario& scenario, const std::string& plan, std::uint32_t vessel,
                                    bool with_orders = false);

struct PlanResult {
    PlanTruth truth;
    Judged judged;
    std::optional<double> first_detected_s;
};
PlanResult evaluate_plan(const PlanTruth& truth, const std::vector<PipelineStep>& steps);

/// The highest threat level any vessel reached, and the one vessel's threat over time.
double peak_threat(const std::vector<PipelineStep>& steps);

}  // namespace navint::tools
