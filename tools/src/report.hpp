#pragma once
// Self-contained HTML reports (`navint eval complex|highlevel --report`, `navint run --report`): the
// document, the SVG figures they share — the scene at a moment, the intentions recognized per pair
// over time against the truth, activation and threat over time — and the thesis's numbers to put
// beside ours.

#include "highlevel.hpp"
#include "svg_plot.hpp"

#include "navint/common/scenario.hpp"
#include "navint/planner/planner.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace navint::tools {

/// One HTML file: inline styles, inline SVG, nothing fetched.
class HtmlReport {
public:
    explicit HtmlReport(std::string title) : title_(std::move(title)) {}
    void heading(const std::string& text);
    void paragraph(const std::string& text);
    void table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);
    /// Figures side by side where the page is wide enough, each with its caption.
    void figures(const std::vector<std::pair<std::string, std::string>>& caption_and_svg);
    void svg(const std::string& svg);
    /// Throws FileError when the file cannot be written.
    void write(const std::string& path) const;
    static std::string escape(const std::string& s);

private:
    std::string title_, body_;
};

std::string fixed(double v, int digits = 2);

/// A ship as the reports name it: "Boat 1 (10)", or the bare id when the scenario has no name for it.
std::string agent_label(const Scenario& scenario, std::uint32_t id);

/// Table 4.1 of the thesis: accuracy, early detection and correct duration (%) per intention.
const std::map<Intention, std::array<double, 3>>& thesis_lowlevel();

/// Table 4.2 of the thesis: early detection (%) of the key intentions per complex scenario.
const std::map<std::string, double>& thesis_complex();

/// Table 5.1 of the thesis: a plan, the scenario it is judged in, the planner's name for it and the
/// thesis's early detection (%).
struct ThesisPlan {
    std::string key;
    std::string scenario;
    std::string plan;
    double early_detection = 0.0;
};
const std::vector<ThesisPlan>& thesis_plans();

/// One row of a timeline: an ordered pair (or a hiding), its truth intervals and what the pipeline
/// recognized for it, each as [start, end) with the intention.
struct TimelineSpan {
    double start_s = 0.0;
    double end_s = 0.0;
    Intention intention = Intention::approach;
};
struct TimelineRow {
    std::string title;
    std::vector<TimelineSpan> truth;
    std::vector<TimelineSpan> recognized;
};

/// A row per truth label of the scenario (its pair's recognized intentions, or the hiding for a
/// hide label) and one per extra pair (e.g. a false alarm's), in that order, pairs not repeated.
std::vector<TimelineRow> pair_timelines(const Scenario& scenario, const std::vector<PipelineStep>& steps,
                                        const std::vector<std::pair<std::uint32_t, std::uint32_t>>& extra = {});
std::string timeline_svg(const std::vector<TimelineRow>& rows, double duration_s);

/// Thesis Figures 5.3 and 5.4: the activation of a plan network's nodes for one vessel, and its threat.
LinePlot activation_plot(const std::string& scenario_name, const std::vector<PipelineStep>& steps,
                         const planner::NetworkSet& networks, const std::string& network, std::uint32_t vessel);

/// The scene at one moment, for map_svg.
struct MapShip {
    std::uint32_t id = 0;
    double x_m = 0.0;
    double y_m = 0.0;
    double heading_rad = 0.0;  // nautical
};
struct MapMoment {
    double time_s = 0.0;
    std::vector<MapShip> ships;
    std::vector<planner::Recognized> intentions;  // drawn as arrows from actor to target
    std::vector<planner::PlanDetection> plans;
    std::vector<planner::ThreatLevel> threats;
    std::set<std::pair<std::uint32_t, std::uint32_t>> hiding;  // (vessel, ship)
};
/// Land, ships coloured by class (navy named), intentions as arrows (hostile ones toward a naval
/// vessel bold), detected plans ringed around their vessel, each vessel's threat level.
std::string map_svg(const Scenario& scenario, const MapMoment& moment);

}  // namespace navint::tools
