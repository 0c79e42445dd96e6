#pragma once
// A world whose ships are recorded AIS traffic (a scenario with an "ais" section): the recording's
// vessels as agents (id = MMSI; name and class from its static data where it has any), and at each
// frame the vessels reporting then, interpolated from their tracks. Frames advance at the
// scenario's rate from the recording's start; nothing is steered.

#include "navint/common/ais.hpp"
#include "navint/common/scenario.hpp"

#include <cstdint>
#include <filesystem>
#include <vector>

namespace navint::sim {

/// A scenario of nothing but a recording (no land): origin at its centre, bounds around its
/// positions with a kilometre to spare, the whole recording at `physics_hz`. Throws FileError when
/// the file cannot be read, Error when it has no positions.
Scenario scenario_of_recording(const std::filesystem::path& file, double physics_hz = 5.0);

class AisWorld {
public:
    /// Reads the recording; throws FileError when it cannot, or Error when it has no vessels.
    explicit AisWorld(const Scenario& scenario);

    void step();
    std::uint64_t frame() const { return frame_; }
    double sim_time_s() const { return static_cast<double>(frame_) * dt_s_; }
    double time_step_s() const { return dt_s_; }
    /// Seconds of recording from the first frame to the last report.
    double duration_s() const { return tracks_.end_s() - t0_s_; }
    /// Every vessel of the recording, by MMSI.
    const std::vector<AgentSpec>& agents() const { return agents_; }
    /// The vessels reporting at this frame, by MMSI.
    const std::vector<ais::Sample>& present() const { return present_; }
    const ais::ReadStats& read_stats() const { return recording_.stats; }
    const ais::Tracks& tracks() const { return tracks_; }
    const ais::Projection& projection() const { return projection_; }

private:
    static ais::Projection projection_of(const Scenario& scenario, const ais::Recording& recording);

    ais::Recording recording_;
    ais::Projection projection_;
    ais::Tracks tracks_;
    std::vector<AgentSpec> agents_;
    std::vector<ais::Sample> present_;
    double dt_s_ = 1.0;
    double t0_s_ = 0.0;
    std::uint64_t frame_ = 0;
};

}  // namespace navint::sim
