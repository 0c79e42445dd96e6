#include "run_report.hpp"

#include "ais_truth.hpp"

#include "navint/dds/convert.hpp"
#include "navint/simulator/ais_world.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace navint::tools {

namespace {

constexpr std::size_t kMaxPlanMoments = 4;  // maps drawn at plans' first detections, at most

}  // namespace

RunRecorder::RunRecorder(Scenario scenario, std::vector<double> moments) : scenario_(std::move(scenario)) {
    if (scenario_.ais) {
        ais_.emplace(scenario_);
        scenario_.agents = ais_->agents();
        // A vessel without static data is named by its MMSI: the tables show the number alone.
        for (AgentSpec& a : scenario_.agents) {
            if (a.name == "MMSI " + std::to_string(a.id)) a.name.clear();
        }
    }
    for (const AgentSpec& a : scenario_.agents) {
        if (a.agent_class == AgentClass::navy) navy_.insert(a.id);
    }
    for (const TruthLabel& l : scenario_.truth) {
        if (l.target != 0) labelled_.insert({l.actor, l.target});
    }
    if (moments.empty() && scenario_.duration_s > 0.0) {
        for (const double f : {0.25, 0.5, 0.75}) moments.push_back(f * scenario_.duration_s);
    }
    std::sort(moments.begin(), moments.end());
    pending_ = std::move(moments);
}

void RunRecorder::capture(const msg::WorldState& state, std::string why) {
    Captured c;
    c.time_s = state.sim_time_s();
    c.why = std::move(why);
    c.ships.reserve(state.agents().size());
    for (const auto& a : state.agents()) c.ships.push_back({a.id(), a.x_m(), a.y_m(), a.heading_rad()});
    if (c.why.empty()) {
        latest_ = std::move(c);
    } else {
        captured_.push_back(std::move(c));
    }
}

void RunRecorder::on_state(const msg::WorldState& state) {
    std::lock_guard lock(mutex_);
    last_state_at_ = std::chrono::steady_clock::now();
    if (states_++ == 0) first_state_at_ = last_state_at_;
    const double t = state.sim_time_s();
    if (capture_next_) {
        capture_next_ = false;
        capture(state, "a plan first detected");
    }
    bool reached = false;
    while (!pending_.empty() && pending_.front() <= t) {
        pending_.erase(pending_.begin());
        reached = true;
    }
    if (reached) capture(state, "chosen moment");
    if (!latest_ || std::floor(t) > std::floor(latest_->time_s)) capture(state, "");
}

void RunRecorder::on_intents(const msg::LowLevelIntents& intents) {
    std::lock_guard lock(mutex_);
    ++intents_;
    PipelineStep& step = steps_[intents.frame()];
    step.time_s = intents.sim_time_s();
    for (const auto& p : intents.pairs()) {
        const auto intention = dds::from_msg(p.intention());
        if (!intention) continue;
        if (!ais_ && !navy_.count(p.target()) && !labelled_.count({p.actor(), p.target()})) continue;
        step.recognized.push_back({p.actor(), p.target(), *intention});
    }
}

void RunRecorder::on_high(const msg::HighLevelIntents& high) {
    std::lock_guard lock(mutex_);
    ++highs_;
    planner::PlannerOutput out;
    out.frame = high.frame();
    out.sim_time_s = high.sim_time_s();
    for (const auto& n : high.nodes()) out.nodes.push_back({n.node(), n.target(), n.activation()});
    for (const auto& p : high.plans()) {
        out.plans.push_back({p.plan(), p.target(), {p.members().begin(), p.members().end()}, p.activation()});
        if (plans_seen_.insert({p.plan(), p.target()}).second && plans_seen_.size() <= kMaxPlanMoments)
            capture_next_ = true;
    }
    for (const auto& t : high.threats()) out.threats.push_back({t.vessel(), t.level()});
    high_[high.frame()] = std::move(out);
}

void RunRecorder::on_alert(const msg::Alert& alert) {
    std::lock_guard lock(mutex_);
    ++alerts_;
    if (alert.kind() == msg::ALERT_HIDING)
        hiding_.push_back({alert.sim_time_s(), alert.active(), alert.other(), alert.subject()});
}

std::vector<PipelineStep> RunRecorder::steps() const {
    std::lock_guard lock(mutex_);
    std::vector<HidingEvent> events = hiding_;
    std::stable_sort(events.begin(), events.end(),
                     [](const HidingEvent& a, const HidingEvent& b) { return a.time_s < b.time_s; });
    std::vector<PipelineStep> out;
    out.reserve(steps_.size());
    std::set<std::pair<std::uint32_t, std::uint32_t>> hiding;
    std::size_t next_event = 0;
    for (const auto& [frame, step] : steps_) {
        PipelineStep s = step;
        // The planner's output for this frame, or the latest before it (it skips when behind).
        if (auto it = high_.upper_bound(frame); it != high_.begin()) s.planner = std::prev(it)->second;
        for (; next_event < events.size() && events[next_event].time_s <= s.time_s; ++next_event) {
            const HidingEvent& e = events[next_event];
            if (e.active) {
                hiding.insert({e.vessel, e.ship});
            } else {
                hiding.erase({e.vessel, e.ship});
            }
        }
        s.hiding = hiding;
        out.push_back(std::move(s));
    }
    return out;
}

void RunRecorder::write(const std::string& path, const planner::NetworkSet& networks) const {
    const std::vector<PipelineStep> steps = this->steps();
    std::vector<Captured> moments;
    std::uint64_t states = 0, intents = 0, highs = 0, alerts = 0;
    double wall_s = 0.0;
    {
        std::lock_guard lock(mutex_);
        moments = captured_;
        if (latest_ && (moments.empty() || latest_->time_s > moments.back().time_s + 0.5)) {
            moments.push_back(*latest_);
            moments.back().why = "end of the run";
        }
        states = states_, intents = intents_, highs = highs_, alerts = alerts_;
        wall_s = std::chrono::duration<double>(last_state_at_ - first_state_at_).count();
    }
    std::stable_sort(moments.begin(), moments.end(),
                     [](const Captured& a, const Captured& b) { return a.time_s < b.time_s; });
    const double end_s = steps.empty() ? 0.0 : steps.back().time_s;

    // Judged over what the run covered: labels that began after it ended are left out.
    Scenario judged = scenario_;
    const std::size_t labels_total = judged.truth.size();
    std::erase_if(judged.truth, [&](const TruthLabel& l) { return l.start_s > end_s; });
    if (judged.duration_s <= 0.0 || judged.duration_s > end_s) judged.duration_s = end_s;

    HtmlReport report("navint run — " + scenario_.name);
    if (!scenario_.description.empty()) report.paragraph(scenario_.description);
    report.paragraph(fmt::format(
        "Heard on the wire during the run: {} world states ({}), {} low-level intention samples ({} recognition "
        "steps, {:.0f} s simulated), {} high-level samples, {} alerts. Pairs kept for this report: {}.",
        states,
        wall_s > 0.0 ? fmt::format("{:.1f} per second of wall-clock time", static_cast<double>(states - 1) / wall_s)
                     : std::string("in no measurable time"),
        intents, steps.size(), end_s, highs, alerts,
        ais_ ? "every pair recognized (a recording has no truth labels)"
             : "those the scenario's truth labels name and those toward a naval vessel"));
    if (ais_) write_close_passes(report, steps, end_s);

    // Key intentions (Table 4.2) and plans (Table 5.1), judged as `navint eval` judges them; a
    // recording has no truth to judge them by, nor to call an alarm false.
    const ComplexResult complex = evaluate_complex(judged, steps);
    const auto alarms = ais_ ? std::vector<FalseAlarm>{} : false_alarms(judged, steps);
    if (!ais_) {
        report.heading("Key intentions against the truth (as in the thesis's Table 4.2)");
        if (complex.keys.empty()) {
            report.paragraph("The scenario states no truth labels" +
                             std::string(labels_total > 0 ? " that began before the run ended." : "."));
        } else {
            std::vector<std::vector<std::string>> rows;
            for (const KeyIntention& k : complex.keys) {
                rows.push_back(
                    {agent_label(scenario_, k.label.actor), std::string(to_string(k.label.intention)),
                     agent_label(scenario_, k.label.target),
                     fmt::format("{:.0f} – {:.0f}", k.label.start_s, k.label.end_s.value_or(judged.duration_s)),
                     k.judged.final_right ? "right" : "wrong", fixed(k.judged.early_detection),
                     fixed(k.judged.correct_duration, 1)});
            }
            report.table(
                {"actor", "intention", "target", "truth (s)", "at the end", "early detection %", "right % of time"},
                rows);
            const auto thesis = thesis_complex().find(scenario_.name);
            report.table(
                {"scenario", "key intentions", "right %", "early detection %", "thesis %", "false alarms"},
                {{scenario_.name, std::to_string(complex.keys.size()), fixed(complex.accuracy, 1),
                  fixed(complex.early_detection), thesis == thesis_complex().end() ? "-" : fixed(thesis->second),
                  std::to_string(alarms.size())}});
        }
    }
    // Every (plan, vessel) the planner detected (with when it first did) or the truth holds.
    std::map<std::pair<std::string, std::uint32_t>, std::optional<double>> plan_keys;
    for (const PipelineStep& s : steps) {
        for (const auto& p : s.planner.plans) plan_keys.try_emplace({p.plan, p.target}, s.time_s);
    }
    for (const std::uint32_t vessel : navy_) {
        for (const ThesisPlan& t : thesis_plans()) {
            if (plan_truth(judged, t.plan, vessel)) plan_keys.try_emplace({t.plan, vessel}, std::nullopt);
        }
    }
    report.heading("Plans (as in the thesis's Table 5.1)");
    if (plan_keys.empty()) {
        report.paragraph("No plan was detected, and the truth holds none.");
    } else {
        std::vector<std::vector<std::string>> rows;
        for (const auto& [key, first] : plan_keys) {
            const auto& [plan, vessel] = key;
            const auto truth = plan_truth(judged, plan, vessel);
            std::string thesis = "-";
            for (const ThesisPlan& t : thesis_plans()) {
                if (t.plan == plan && t.scenario == scenario_.name) thesis = fixed(t.early_detection);
            }
            if (truth) {
                const PlanResult r = evaluate_plan(*truth, steps);
                rows.push_back({plan, agent_label(scenario_, vessel),
                                fmt::format("{:.0f} – {:.0f}", truth->start_s, truth->end_s),
                                first ? fixed(*first, 0) : "never", r.judged.final_right ? "right" : "wrong",
                                fixed(r.judged.early_detection), thesis});
            } else {
                rows.push_back({plan, agent_label(scenario_, vessel),
                                ais_ ? "a recording has none" : "not in the truth", first ? fixed(*first, 0) : "never",
                                ais_ ? "-" : "false alarm", "-", thesis});
            }
        }
        report.table(
            {"plan", "vessel", "truth (s)", "first detected (s)", "at the end", "early detection %", "thesis %"}, rows);
    }
    if (!alarms.empty()) {
        std::vector<std::vector<std::string>> rows;
        for (const FalseAlarm& a : alarms) {
            rows.push_back({a.what, a.actor != 0 ? agent_label(scenario_, a.actor) : "-",
                            agent_label(scenario_, a.vessel), fmt::format("{:.0f} – {:.0f}", a.start_s, a.end_s)});
        }
        report.paragraph(
            "False alarms: an approach or intercept toward a naval vessel or hiding from one, held five recognition "
            "steps or more, or a plan, that neither a truth label nor the scenario's orders back.");
        report.table({"called", "actor", "vessel", "when (s)"}, rows);
    }

    // The map at each moment: the kept pairs' intentions of the step before it, plans and threats.
    report.heading("The scene at chosen moments");
    std::vector<std::pair<std::string, std::string>> maps;
    for (const Captured& c : moments) {
        MapMoment m;
        m.time_s = c.time_s;
        m.ships = c.ships;
        const auto after = std::upper_bound(steps.begin(), steps.end(), c.time_s,
                                            [](double t, const PipelineStep& s) { return t < s.time_s; });
        if (after != steps.begin()) {
            const PipelineStep& s = *std::prev(after);
            m.intentions = s.recognized;
            m.plans = s.planner.plans;
            m.threats = s.planner.threats;
            m.hiding = s.hiding;
        }
        maps.emplace_back(fmt::format("t = {:.0f} s: {}", c.time_s, c.why), map_svg(scenario_, m));
    }
    report.figures(maps);

    std::vector<std::pair<std::uint32_t, std::uint32_t>> extra;
    for (const FalseAlarm& a : alarms) {
        if (a.actor != 0) extra.emplace_back(a.actor, a.vessel);
    }
    if (!ais_) {  // an AIS replay's pairs were drawn over time with their close passes
        const auto rows = pair_timelines(judged, steps, extra);
        report.heading(
            "Recognized per pair over time (outline: the truth label; fill: what was recognized, by intention)");
        if (rows.empty()) {
            report.paragraph("No pair has a truth label or a false alarm.");
        } else {
            report.svg(timeline_svg(rows, end_s));
        }
    }

    report.heading("Activation and threat over time (as in the thesis's Figures 5.3 and 5.4)");
    for (const std::uint32_t vessel : navy_) {
        for (const planner::NetworkSpec& spec : networks.plans) {
            double peak = 0.0;
            for (const PipelineStep& s : steps) {
                for (const planner::NodeLevel& n : s.planner.nodes) {
                    if (n.target == vessel && n.node.rfind(spec.name + "/", 0) == 0)
                        peak = std::max(peak, n.activation);
                }
            }
            // The networks that stayed quiet for this vessel are summed up in one line below.
            if (peak > 0.0) report.svg(render_svg(activation_plot(scenario_.name, steps, networks, spec.name, vessel)));
        }
        double threat = 0.0;
        for (const PipelineStep& s : steps) {
            for (const auto& t : s.planner.threats) {
                if (t.vessel == vessel) threat = std::max(threat, t.level);
            }
        }
        report.paragraph(fmt::format("{}: peak threat level {:.1f}; networks with no activation are not drawn.",
                                     agent_label(scenario_, vessel), threat));
    }
    report.write(path);
}

void RunRecorder::write_close_passes(HtmlReport& report, const std::vector<PipelineStep>& steps, double end_s) const {
    const double start_s = ais_->tracks().start_s() + scenario_.ais->start_s;
    PairCalls calls;
    for (const PipelineStep& s : steps) {
        for (const planner::Recognized& r : s.recognized)
            calls[{r.actor, r.target}].emplace_back(s.time_s, r.intention);
    }
    const EncounterJudgement judgement = judge_encounters(ais_->tracks(), start_s, end_s, calls);

    report.heading("Close passes against the tracks' geometry (as navint eval ais judges them)");
    report.paragraph(fmt::format(
        "{} close passes in the {:.0f} s the run covered (both vessels under way, over 1 kn, within 0.25 nm; the "
        "closest approach of each). For each direction with a geometric truth at the closest approach (courses 45° "
        "or more apart: a pass; within 45° and astern a minute before: an overtake when faster by over 1 kn, a "
        "follow within 1 kn), the intention recognized most often in the minute before: {} of {} agreed ({:.1f}%).",
        judgement.passes.size(), end_s, judgement.agreed, judgement.judged, judgement.agreement_percent()));
    if (judgement.passes.empty()) return;
    std::vector<std::vector<std::string>> confusion;
    for (const auto& [truth, row] : judgement.confusion) {
        std::string calls_made;
        for (const auto& [call, n] : row) calls_made += fmt::format("{}{} {}", calls_made.empty() ? "" : ", ", call, n);
        confusion.push_back({truth, calls_made});
    }
    report.table({"geometric truth", "recognized in the minute before the closest approach"}, confusion);

    std::vector<std::vector<std::string>> rows;
    // The judged directions, each pair once in the order of its first close pass, with the minute judged.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> judged_pairs;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<TimelineSpan>> judged_minutes;
    for (const JudgedPass& j : judgement.passes) {
        const auto cell = [](const JudgedDirection& d) {
            if (!d.truth) return fmt::format("- (called {})", name_of(d.recognized));
            return fmt::format("{} / {}{}", name_of(d.truth), name_of(d.recognized),
                               d.recognized == d.truth ? " ✓" : "");
        };
        rows.push_back({fixed(j.pass.time_s, 0), agent_label(scenario_, j.pass.a), agent_label(scenario_, j.pass.b),
                        fixed(j.pass.distance_m, 0), cell(j.a_to_b), cell(j.b_to_a)});
        for (const JudgedDirection* d : {&j.a_to_b, &j.b_to_a}) {
            if (!d->truth) continue;
            auto& minutes = judged_minutes[{d->actor, d->target}];
            if (minutes.empty()) judged_pairs.emplace_back(d->actor, d->target);
            minutes.push_back({j.pass.time_s - 60.0, j.pass.time_s, *d->truth});
        }
    }
    report.table({"closest approach (s)", "vessel A", "vessel B", "distance (m)", "A → B: truth / recognized",
                  "B → A: truth / recognized"},
                 rows);

    // A recording has no truth labels: pair_timelines gives the judged pairs' rows alone, in their order.
    std::vector<TimelineRow> timeline = pair_timelines(scenario_, steps, judged_pairs);
    for (std::size_t k = 0; k < timeline.size() && k < judged_pairs.size(); ++k)
        timeline[k].truth = judged_minutes[judged_pairs[k]];
    report.heading(
        "The judged pairs over time (outline: the geometric truth over the minute judged; fill: recognized)");
    report.svg(timeline_svg(timeline, end_s));
}

}  // namespace navint::tools
