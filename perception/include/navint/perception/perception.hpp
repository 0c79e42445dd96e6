#pragma once
// The perception stage as one piece: a sensor and the tracks made from its reports. A shore
// station's picture (global knowledge: one sensor, one track per vessel, as a traffic service has it)
// is one Perception; a ship's own sensor, seeing from that ship, is one per observer.

#include "navint/perception/sensor.hpp"
#include "navint/perception/tracker.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace navint::perception {

class Perception {
public:
    /// `observer_id` 0: a shore station at `station` (radar's antenna); else the observing ship,
    /// whose own position each frame is the antenna's.
    Perception(SensorProfile profile, std::uint64_t seed, std::uint32_t observer_id = 0, Vec2 station = {});

    /// One frame: the sensor measures the ships (`observer` is the antenna's position now), the tracks
    /// take the reports, and `out` receives the confirmed tracks' estimates at `time_s`. For a
    /// perfect sensor, the ships themselves with no uncertainty.
    void observe(double time_s, std::span<const TrueState> ships, Vec2 observer, std::vector<TrackEstimate>& out);
    void observe(double time_s, std::span<const TrueState> ships, std::vector<TrackEstimate>& out) {
        observe(time_s, ships, station_, out);
    }

    const SensorProfile& profile() const { return sensor_.profile(); }
    const TrackBook& tracks() const { return tracks_; }
    std::uint64_t reports() const { return reports_; }

private:
    Sensor sensor_;
    TrackBook tracks_;
    Vec2 station_;
    std::vector<Measurement> measurements_;
    std::uint64_t reports_ = 0;
};

/// Where a shore radar stands for a scenario: the profile's station, else the centre of the ships'
/// start positions (a traffic service's radar overlooks its waters).
Vec2 station_for(const SensorProfile& profile, const Scenario& scenario);

/// The ships of a scenario as the sensor's TrueState (ids and classes from its agents, in order).
TrueState true_state(const AgentSpec& agent, Vec2 position, double heading_rad, double speed_mps);

}  // namespace navint::perception
