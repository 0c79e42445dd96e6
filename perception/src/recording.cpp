#include "navint/perception/recording.hpp"

#include <algorithm>

namespace navint::perception {

RecordedPicture::RecordedPicture(const ais::Tracks& tracks, double start_s, SensorProfile profile)
    : profile_(std::move(profile)), book_(profile_.tracker) {
    for (const auto& [mmsi, points] : tracks.points()) {
        for (const ais::TrackPoint& p : points) queue_.push_back({p.t - start_s, mmsi, &p});
    }
    std::stable_sort(queue_.begin(), queue_.end(), [](const Pending& a, const Pending& b) { return a.t < b.t; });
}

void RecordedPicture::advance(double time_s, std::vector<TrackEstimate>& out) {
    batch_.clear();
    while (next_ < queue_.size() && queue_[next_].t <= time_s + 1e-9) {
        const Pending& q = queue_[next_++];
        batch_.push_back(ais_measurement(profile_, q.mmsi, q.t, q.point->p, q.point->sog_mps, q.point->cog_rad));
    }
    fed_ += batch_.size();
    book_.update(time_s, batch_);
    book_.estimates(time_s, out);
}

}  // namespace navint::perception
