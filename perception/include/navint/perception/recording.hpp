#pragma once
// A recording's vessels through the tracker: each accepted AIS report (ais::Tracks) becomes a
// measurement with the AIS profile's errors, in time order, and the tracks' estimates are what the
// recognizer takes at each frame. Causal, as a live feed is: a frame sees only the reports before
// it (the interpolation of ais::Tracks::sample knows where a vessel will be at its next report).

#include "navint/common/ais.hpp"
#include "navint/perception/sensor.hpp"
#include "navint/perception/tracker.hpp"

#include <cstdint>
#include <vector>

namespace navint::perception {

class RecordedPicture {
public:
    /// `profile`: the AIS errors to assume and the tracker's tuning; `start_s`: the recording's time
    /// of frame 0 (ais::Tracks' seconds since the epoch).
    RecordedPicture(const ais::Tracks& tracks, double start_s, SensorProfile profile);

    /// Takes every report up to frame time `time_s` (seconds from frame 0) and gives the tracks'
    /// estimates at that time, by MMSI.
    void advance(double time_s, std::vector<TrackEstimate>& out);
    const TrackBook& tracks() const { return book_; }
    std::uint64_t reports() const { return fed_; }

private:
    struct Pending {
        double t;  // seconds from frame 0
        std::uint32_t mmsi;
        const ais::TrackPoint* point;
    };
    SensorProfile profile_;
    std::vector<Pending> queue_;  // every report, in time order
    std::size_t next_ = 0;
    TrackBook book_;
    std::vector<Measurement> batch_;
    std::uint64_t fed_ = 0;
};

}  // namespace navint::perception
