#pragma once
// `navint run … --report FILE.html`: what a run put on the wire (world state, low- and high-level
// intentions, alerts), gathered as it arrives and written at the end as one self-contained HTML
// file — the map at chosen moments, the intentions recognized per pair against the scenario's
// truth, the activation and threat plots, and the evaluation tables with the thesis's numbers
// beside them (the same evaluation as `navint eval complex|highlevel`, on this run's samples). A
// replay of recorded AIS traffic has no truth labels: its report judges every close pass against the
// tracks' geometry instead, as `navint eval ais` does.

#include "highlevel.hpp"
#include "report.hpp"

#include "navint/common/scenario.hpp"
#include "navint/planner/planner.hpp"
#include "navint/simulator/ais_world.hpp"

#include "navint/dds/topics.hpp"

#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace navint::tools {

class RunRecorder {
public:
    /// `moments`: simulated times to draw the map at; empty: a quarter, half and three quarters of
    /// the scenario's duration (when it has one). The first detection of each plan and the end of
    /// the run are always drawn.
    /// An AIS replay's recording is read here too (its vessels' names and classes for the maps and
    /// tables, its tracks for the close passes); throws FileError when it cannot be.
    RunRecorder(Scenario scenario, std::vector<double> moments);

    // From the DDS readers' threads.
    void on_state(const msg::WorldState& state);
    void on_intents(const msg::LowLevelIntents& intents);
    void on_high(const msg::HighLevelIntents& high);
    void on_alert(const msg::Alert& alert);

    /// The recognition steps heard, as the in-process pipeline makes them (pairs kept: those with a
    /// truth label and those toward a naval vessel, every pair in an AIS replay; planner output of
    /// the same or the latest earlier frame; hiding from the planner's alerts).
    std::vector<PipelineStep> steps() const;

    /// Writes the report; throws FileError when it cannot.
    void write(const std::string& path, const planner::NetworkSet& networks) const;

private:
    struct Captured {
        double time_s = 0.0;
        std::vector<MapShip> ships;
        std::string why;
    };
    void capture(const msg::WorldState& state, std::string why);
    /// The AIS replay's close passes against the recognized steps (tables and a timeline).
    void write_close_passes(HtmlReport& report, const std::vector<PipelineStep>& steps, double end_s) const;

    std::optional<sim::AisWorld> ais_;  // an AIS replay's recording
    Scenario scenario_;                 // with an AIS replay's vessels as its agents
    std::set<std::uint32_t> navy_;
    std::set<std::pair<std::uint32_t, std::uint32_t>> labelled_;
    mutable std::mutex mutex_;
    std::vector<double> pending_;  // moments not reached yet, sorted
    std::vector<Captured> captured_;
    std::optional<Captured> latest_;  // the newest state, refreshed once per simulated second
    bool capture_next_ = false;       // a plan was first detected: draw the next state
    std::set<std::pair<std::string, std::uint32_t>> plans_seen_;
    std::map<std::uint64_t, PipelineStep> steps_;           // by frame: recognized pairs (all shards)
    std::map<std::uint64_t, planner::PlannerOutput> high_;  // by frame
    struct HidingEvent {
        double time_s;
        bool active;
        std::uint32_t vessel, ship;
    };
    std::vector<HidingEvent> hiding_;
    std::uint64_t states_ = 0, intents_ = 0, highs_ = 0, alerts_ = 0;
    std::chrono::steady_clock::time_point first_state_at_, last_state_at_;  // when states arrived
};

}  // namespace navint::tools
