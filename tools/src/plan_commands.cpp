// `navint eval complex` (Table 4.2) and `navint eval highlevel` (Table 5.1, Figures 5.3 and 5.4):
// the complex scenarios through the whole pipeline in-process.

#include "commands.hpp"
#include "highlevel.hpp"
#include "svg_plot.hpp"

#include "navint/common/app.hpp"
#include "navint/common/error.hpp"
#include "navint/common/logging.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

namespace navint::tools {

namespace {

struct PlanEvalCli {
    std::string models;
    std::string networks;
    std::vector<std::string> scenarios;
    bool json = false;
    bool no_visibility = false;
    std::string plot_dir;
    std::string report;
};

/// One self-contained HTML file: inline styles, inline SVG, nothing fetched.
class Report {
public:
    explicit Report(std::string title) : title_(std::move(title)) {}
    void heading(const std::string& text) { body_ += "<h2>" + escape(text) + "</h2>\n"; }
    void paragraph(const std::string& text) { body_ += "<p>" + escape(text) + "</p>\n"; }
    void table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
        body_ += "<table><tr>";
        for (const auto& h : header) body_ += "<th>" + escape(h) + "</th>";
        body_ += "</tr>\n";
        for (const auto& r : rows) {
            body_ += "<tr>";
            for (const auto& c : r) body_ += "<td>" + escape(c) + "</td>";
            body_ += "</tr>\n";
        }
        body_ += "</table>\n";
    }
    void svg(const std::string& svg) { body_ += "<div class=\"fig\">" + svg + "</div>\n"; }
    void write(const std::string& path) const {
        std::ofstream out(path);
        if (!out) throw FileError(path, "", "cannot open for writing");
        out << "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << escape(title_)
            << "</title><style>body{font:14px system-ui,sans-serif;margin:24px;max-width:1100px}"
               "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccc;padding:3px "
               "8px;text-align:right}"
               "th{background:#eef}td:first-child{text-align:left}.fig{margin:12px 0}</style></head><body><h1>"
            << escape(title_) << "</h1>\n"
            << body_ << "</body></html>\n";
        if (!out) throw FileError(path, "", "write failed");
    }
    static std::string escape(const std::string& s) {
        std::string o;
        for (char ch : s) o += ch == '<' ? "&lt;" : ch == '>' ? "&gt;" : ch == '&' ? "&amp;" : std::string(1, ch);
        return o;
    }

private:
    std::string title_, body_;
};

std::string fixed(double v, int digits = 2) { return fmt::format("{:.{}f}", v, digits); }

/// Each key intention's interval (outline) and the steps it was recognized (filled), on one time axis.
std::string timeline_svg(const Scenario& s, const ComplexResult& r, const std::vector<PipelineStep>& steps) {
    const double w = 900, left = 190, row = 20, h = 30 + row * static_cast<double>(r.keys.size());
    const double T = s.duration_s > 0 ? s.duration_s : (steps.empty() ? 1.0 : steps.back().time_s);
    auto X = [&](double t) { return left + (w - left - 10) * t / T; };
    std::string out = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" "
        "font-family=\"sans-serif\" font-size=\"11\">",
        w, h);
    for (int k = 0; k <= 10; ++k) {
        const double t = T * k / 10.0;
        out += fmt::format(
            "<line x1=\"{0}\" x2=\"{0}\" y1=\"0\" y2=\"{1}\" stroke=\"#eee\"/>"
            "<text x=\"{0}\" y=\"{2}\" text-anchor=\"middle\">{3:.0f} s</text>",
            X(t), h - 18, h - 4, t);
    }
    for (std::size_t i = 0; i < r.keys.size(); ++i) {
        const TruthLabel& l = r.keys[i].label;
        const double y = 6 + row * static_cast<double>(i), end = l.end_s.value_or(s.duration_s);
        out += fmt::format("<text x=\"4\" y=\"{}\">{} {} {}</text>", y + 12, l.actor, to_string(l.intention), l.target);
        out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"14\" fill=\"none\" stroke=\"#888\"/>",
                           X(l.start_s), y, std::max(1.0, X(end) - X(l.start_s)));
        for (std::size_t k = 0; k + 1 < steps.size(); ++k) {
            if (!key_recognized(l, steps[k])) continue;
            out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"10\" fill=\"{}\"/>", X(steps[k].time_s),
                               y + 2, std::max(0.5, X(steps[k + 1].time_s) - X(steps[k].time_s)),
                               steps[k].time_s >= l.start_s && steps[k].time_s <= end ? "#3a3" : "#da3");
        }
    }
    return out + "</svg>";
}

double round2(double v) { return std::round(v * 100.0) / 100.0; }

struct Loaded {
    ModelSet models;
    planner::NetworkSet networks;
    PipelineOptions options;
};

Loaded load_inputs(const PlanEvalCli& c) {
    Loaded l;
    l.models = load_model_set(c.models.empty() ? scenarios_dir() / "models" / "default.json"
                                               : std::filesystem::path(c.models));
    l.networks =
        planner::load_networks(c.networks.empty() ? scenarios_dir() / "networks" : std::filesystem::path(c.networks));
    l.options.visibility = !c.no_visibility;
    return l;
}

Scenario load_named(const std::string& name) {
    const std::filesystem::path given(name);
    if (given.extension() == ".json" || std::filesystem::exists(given)) return load_scenario(given);
    return load_scenario(scenarios_dir() / (name + ".json"));
}

std::vector<PipelineStep> run_with_status(const Scenario& s, const Loaded& l) {
    app::StatusLine status(stderr, std::chrono::seconds(2));
    auto steps = run_pipeline(s, l.models, l.networks, l.options, [&](const PipelineStep& step) {
        status.update(s.name, s.duration_s > 0 ? step.time_s / s.duration_s : 0.0);
    });
    status.finish();
    return steps;
}

// Table 4.2 of the thesis: early detection of the key intentions (all were right).
const std::map<std::string, double>& thesis_complex() {
    static const std::map<std::string, double> t{
        {"hormuz", 1.50}, {"san_diego", 2.31}, {"hide", 3.03}, {"blockade", 0.0}, {"hammer_and_anvil", 5.04}};
    return t;
}

int run_complex(const PlanEvalCli& c) {
    logging::setup("warn");
    const Loaded l = load_inputs(c);
    std::vector<std::string> names = c.scenarios;
    // The thesis's five, and two with nothing hostile in them (false alarms only).
    if (names.empty()) names = {"hormuz", "san_diego", "hide", "blockade", "hammer_and_anvil", "harbour", "transit"};
    nlohmann::json out = {{"visibility", l.options.visibility}};
    if (!c.json) {
        std::printf("Table 4.2 — key intentions of the complex scenarios (%s)\n",
                    l.options.visibility ? "local views" : "global knowledge");
        std::printf("%-18s %5s | %9s | %11s %9s | %s\n", "scenario", "keys", "accuracy", "early det.", "(thesis)",
                    "false alarms");
    }
    Report report("navint — key intentions of the complex scenarios (thesis Table 4.2)");
    std::vector<std::vector<std::string>> report_rows;
    std::vector<std::string> timelines;
    for (const std::string& name : names) {
        const Scenario s = load_named(name);
        const auto steps = run_with_status(s, l);
        const ComplexResult r = evaluate_complex(s, steps);
        const auto alarms = false_alarms(s, steps);
        {
            const auto t = thesis_complex().find(s.name);
            report_rows.push_back({s.name, std::to_string(r.keys.size()), r.keys.empty() ? "-" : fixed(r.accuracy, 1),
                                   r.keys.empty() ? "-" : fixed(r.early_detection),
                                   t == thesis_complex().end() ? "-" : fixed(t->second),
                                   std::to_string(alarms.size())});
            if (!r.keys.empty()) timelines.push_back("<h3>" + s.name + "</h3>" + timeline_svg(s, r, steps));
        }
        nlohmann::json alarm_list = nlohmann::json::array();
        for (const FalseAlarm& a : alarms) {
            alarm_list.push_back({{"what", a.what},
                                  {"actor", a.actor},
                                  {"vessel", a.vessel},
                                  {"start_s", round2(a.start_s)},
                                  {"end_s", round2(a.end_s)}});
        }
        nlohmann::json keys = nlohmann::json::array();
        for (const KeyIntention& k : r.keys) {
            keys.push_back({{"actor", k.label.actor},
                            {"target", k.label.target},
                            {"intention", std::string(to_string(k.label.intention))},
                            {"start_s", k.label.start_s},
                            {"end_s", k.label.end_s.value_or(s.duration_s)},
                            {"right", k.judged.final_right},
                            {"early_detection", round2(k.judged.early_detection)},
                            {"correct_duration", round2(k.judged.correct_duration)}});
        }
        out["scenarios"][s.name] = {
            {"accuracy", r.keys.empty() ? nlohmann::json(nullptr) : nlohmann::json(round2(r.accuracy))},
            {"early_detection", r.keys.empty() ? nlohmann::json(nullptr) : nlohmann::json(round2(r.early_detection))},
            {"keys", keys},
            {"false_alarms", alarm_list}};
        if (!c.json) {
            const auto t = thesis_complex().find(s.name);
            const std::string thesis = t == thesis_complex().end() ? "-" : fmt::format("{:.2f}%", t->second);
            if (r.keys.empty()) {
                std::printf("%-18s %5zu | %9s | %11s %9s | %zu\n", s.name.c_str(), r.keys.size(), "-", "-",
                            thesis.c_str(), alarms.size());
            } else {
                std::printf("%-18s %5zu | %8.1f%% | %10.2f%% %9s | %zu\n", s.name.c_str(), r.keys.size(), r.accuracy,
                            r.early_detection, thesis.c_str(), alarms.size());
            }
            for (const KeyIntention& k : r.keys) {
                std::printf("    %3u %-10s %3u [%5.0f, %5.0f] s: %-5s early %6.2f%%, right %5.1f%% of the time\n",
                            k.label.actor, std::string(to_string(k.label.intention)).c_str(), k.label.target,
                            k.label.start_s, k.label.end_s.value_or(s.duration_s),
                            k.judged.final_right ? "right" : "WRONG", k.judged.early_detection,
                            k.judged.correct_duration);
            }
            for (const FalseAlarm& a : alarms) {
                if (a.actor != 0) {
                    std::printf("    false alarm: %u %s %u over [%.0f, %.0f] s\n", a.actor, a.what.c_str(), a.vessel,
                                a.start_s, a.end_s);
                } else {
                    std::printf("    false alarm: %s against %u over [%.0f, %.0f] s\n", a.what.c_str(), a.vessel,
                                a.start_s, a.end_s);
                }
            }
        }
    }
    if (!c.report.empty()) {
        report.paragraph(std::string("The whole pipeline in-process (") +
                         (l.options.visibility ? "local views" : "global knowledge") +
                         "). Early detection: t*/T over each key intention's interval, lower is better. False alarms: "
                         "an approach or intercept toward a naval vessel held 10 s or more, or a plan, that no truth "
                         "label backs.");
        report.table({"scenario", "key intentions", "right %", "early detection %", "thesis %", "false alarms"},
                     report_rows);
        report.heading(
            "Recognized over time (outline: the key intention's interval; green: recognized in it, amber: after it)");
        for (const auto& t : timelines) report.svg(t);
        report.write(c.report);
        if (!c.json) std::printf("wrote %s\n", c.report.c_str());
    }
    if (c.json) {
        std::printf("%s\n", out.dump().c_str());
    } else {
        std::printf(
            "early detection: t*/T over each key intention's interval, lower is better; false alarms: an "
            "approach or intercept toward a naval vessel held 10 s or more, or a plan, that no truth label "
            "backs\n");
    }
    return 0;
}

/// Figures 5.3 and 5.4: activation of a network's nodes for one vessel, and its threat level.
LinePlot activation_plot(const Scenario& s, const std::vector<PipelineStep>& steps, const planner::NetworkSet& networks,
                         const std::string& network, std::uint32_t vessel) {
    LinePlot plot;
    plot.title = s.name + ": " + network + " network and threat level, vessel " + std::to_string(vessel);
    plot.x_label = "simulation time (s)";
    plot.y_label = "activation";
    std::map<std::string, PlotSeries> series;
    for (const PipelineStep& step : steps) {
        for (const planner::NodeLevel& n : step.planner.nodes) {
            if (n.target != vessel) continue;
            const bool mine = n.node.rfind(network + "/", 0) == 0;
            const bool threat = n.node == "threat/threat";
            if (!mine && !threat) continue;
            auto& ser = series[n.node];
            ser.name = threat ? "threat level" : n.node.substr(network.size() + 1);
            ser.points.emplace_back(step.time_s, n.activation);
        }
    }
    for (auto& [name, ser] : series) plot.series.push_back(std::move(ser));
    for (const planner::NetworkSpec& spec : networks.plans) {
        if (spec.name != network) continue;
        for (const planner::NodeSpec& node : spec.nodes) {
            if (!node.detect_threshold) continue;
            const auto same = std::find_if(plot.y_marks.begin(), plot.y_marks.end(),
                                           [&](const auto& m) { return m.second == *node.detect_threshold; });
            if (same == plot.y_marks.end()) {
                plot.y_marks.emplace_back(node.id + " detected", *node.detect_threshold);
            } else {
                same->first = "plans detected";
            }
        }
    }
    return plot;
}

struct PlanRow {
    std::string key;       // JSON key
    std::string scenario;  // scenario it is judged in
    std::string plan;      // planner's name
    double thesis;
};

int run_highlevel(const PlanEvalCli& c) {
    logging::setup("warn");
    const Loaded l = load_inputs(c);
    const std::vector<PlanRow> rows{
        {"blockade", "blockade", "blockade", 3.12},
        {"blockade_in_hammer_and_anvil", "hammer_and_anvil", "hammer_and_anvil/blockade", 3.10},
        {"hammer_and_anvil", "hammer_and_anvil", "hammer_and_anvil", 5.23}};
    std::map<std::string, Scenario> scenarios;
    std::map<std::string, std::vector<PipelineStep>> runs;
    for (const std::string& name : {std::string("blockade"), std::string("hammer_and_anvil"), std::string("transit")}) {
        scenarios.emplace(name, load_named(name));
        runs[name] = run_with_status(scenarios.at(name), l);
    }
    nlohmann::json out;
    if (!c.json) {
        std::printf("Table 5.1 — plans recognized by the activation networks (%s)\n",
                    l.options.visibility ? "local views" : "global knowledge");
        std::printf("%-30s %-18s | %9s | %11s %9s | %s\n", "plan", "scenario", "accuracy", "early det.", "(thesis)",
                    "truth interval, first detected");
    }
    for (const PlanRow& row : rows) {
        const Scenario& s = scenarios.at(row.scenario);
        // The vessel the scenario's intercepts are aimed at.
        std::optional<PlanTruth> truth;
        for (const AgentSpec& a : s.agents) {
            if (a.agent_class == AgentClass::navy && (truth = plan_truth(s, row.plan, a.id))) break;
        }
        if (!truth) throw Error("scenario '" + s.name + "': its truth labels hold no " + row.plan);
        const PlanResult r = evaluate_plan(*truth, runs.at(row.scenario));
        const double accuracy = r.judged.final_right ? 100.0 : 0.0;
        out["plans"][row.key] = {
            {"accuracy", accuracy},
            {"early_detection", round2(r.judged.early_detection)},
            {"correct_duration", round2(r.judged.correct_duration)},
            {"scenario", row.scenario},
            {"vessel", truth->vessel},
            {"truth_start_s", truth->start_s},
            {"truth_end_s", truth->end_s},
            {"first_detected_s", r.first_detected_s ? nlohmann::json(*r.first_detected_s) : nlohmann::json(nullptr)},
            {"thesis_early_detection", row.thesis}};
        if (!c.json) {
            std::printf(
                "%-30s %-18s | %8.1f%% | %10.2f%% %8.2f%% | [%.0f, %.0f] s, %s\n", row.key.c_str(),
                row.scenario.c_str(), accuracy, r.judged.early_detection, row.thesis, truth->start_s, truth->end_s,
                r.first_detected_s ? (std::to_string(static_cast<int>(*r.first_detected_s)) + " s").c_str() : "never");
        }
    }
    std::map<std::string, double> peaks;
    for (const auto& [name, steps] : runs) out["peak_threat"][name] = round2(peaks[name] = peak_threat(steps));
    // Figures 5.3 and 5.4, and the transit's threat: for --report and --plot alike.
    std::vector<std::pair<std::string, LinePlot>> figures;
    if (!c.report.empty() || !c.plot_dir.empty()) {
        figures.emplace_back("fig5_3_blockade.svg",
                             activation_plot(scenarios.at("blockade"), runs.at("blockade"), l.networks, "blockade", 1));
        figures.emplace_back("fig5_4_hammer_and_anvil.svg",
                             activation_plot(scenarios.at("hammer_and_anvil"), runs.at("hammer_and_anvil"), l.networks,
                                             "hammer_and_anvil", 1));
        figures.emplace_back("threat_transit.svg",
                             activation_plot(scenarios.at("transit"), runs.at("transit"), l.networks, "blockade", 1));
    }
    if (!c.report.empty()) {
        Report report("navint — plans recognized by the activation networks (thesis Table 5.1)");
        std::vector<std::vector<std::string>> rows_out;
        for (const PlanRow& row : rows) {
            const auto& p = out["plans"][row.key];
            rows_out.push_back(
                {row.key, row.scenario, fixed(p["accuracy"].get<double>(), 1),
                 fixed(p["early_detection"].get<double>()), fixed(row.thesis),
                 p["first_detected_s"].is_null() ? "never" : fixed(p["first_detected_s"].get<double>(), 0)});
        }
        report.table({"plan", "scenario", "right %", "early detection %", "thesis %", "first detected (s)"}, rows_out);
        report.paragraph(
            fmt::format("Peak threat level: blockade {:.1f}, hammer and anvil {:.1f}, benign transit {:.1f}.",
                        peaks.at("blockade"), peaks.at("hammer_and_anvil"), peaks.at("transit")));
        report.heading("Activation and threat over time (thesis Figures 5.3 and 5.4)");
        for (const auto& [file, plot] : figures) report.svg(render_svg(plot));
        report.write(c.report);
        if (!c.json) std::printf("wrote %s\n", c.report.c_str());
    }
    if (c.json) {
        std::printf("%s\n", out.dump().c_str());
    } else {
        std::printf("peak threat level: blockade %.2f, hammer and anvil %.2f, benign transit %.2f\n",
                    peaks.at("blockade"), peaks.at("hammer_and_anvil"), peaks.at("transit"));
    }
    if (!c.plot_dir.empty()) {
        std::filesystem::create_directories(c.plot_dir);
        const std::filesystem::path dir(c.plot_dir);
        for (const auto& [file, plot] : figures) write_svg(plot, (dir / file).string());
        if (!c.json)
            std::printf("wrote %s/{fig5_3_blockade,fig5_4_hammer_and_anvil,threat_transit}.svg\n", c.plot_dir.c_str());
    }
    return 0;
}

void common_options(CLI::App* cmd, PlanEvalCli& c) {
    cmd->add_option("--models", c.models, "model file (default: scenarios/models/default.json)");
    cmd->add_option("--networks", c.networks, "directory of activation networks (default: scenarios/networks)");
    cmd->add_flag("--json", c.json, "one JSON object instead of the table");
    cmd->add_option("--report", c.report, "also write one self-contained HTML report here (tables and plots)");
    cmd->add_flag("--no-visibility", c.no_visibility,
                  "recognize every pair (global knowledge) instead of the pairs in each target's view");
}

}  // namespace

void add_plan_eval_commands(CLI::App& eval) {
    auto c = std::make_shared<PlanEvalCli>();
    auto* complex = eval.add_subcommand(
        "complex", "Table 4.2: accuracy and early detection of the key intentions of the complex scenarios");
    common_options(complex, *c);
    complex->add_option("scenarios", c->scenarios,
                        "scenario names or files (default: the five complex scenarios, harbour and transit)");
    complex->callback(
        [c] { command_result() = app::guarded_main("navint eval complex", [&] { return run_complex(*c); }); });

    auto h = std::make_shared<PlanEvalCli>();
    auto* high = eval.add_subcommand(
        "highlevel", "Table 5.1: blockade and hammer and anvil recognized by the activation networks; threat levels");
    common_options(high, *h);
    high->add_option("--plot", h->plot_dir,
                     "directory for the plots of activation and threat over time (thesis Figures 5.3 and 5.4)");
    high->callback(
        [h] { command_result() = app::guarded_main("navint eval highlevel", [&] { return run_highlevel(*h); }); });
}

}  // namespace navint::tools
