#include "navint/perception/perception.hpp"

namespace navint::perception {

Perception::Perception(SensorProfile profile, std::uint64_t seed, std::uint32_t observer_id, Vec2 station)
    : sensor_(std::move(profile), seed, observer_id), tracks_(sensor_.profile().tracker), station_(station) {}

void Perception::observe(double time_s, std::span<const TrueState> ships, Vec2 observer,
                         std::vector<TrackEstimate>& out) {
    if (sensor_.profile().perfect()) {
        out.resize(ships.size());
        for (std::size_t i = 0; i < ships.size(); ++i) {
            const TrueState& s = ships[i];
            TrackEstimate& e = out[i];
            e = TrackEstimate{};
            e.contact = s.id;
            e.time_s = time_s;
            e.position = s.position;
            e.velocity = heading_vector(s.heading_rad) * s.speed_mps;
            e.course_rad = s.heading_rad;
            e.speed_mps = s.speed_mps;
            e.heading_rad = s.heading_rad;
            e.last_update_s = time_s;
            e.updates = 1;
        }
        return;
    }
    measurements_.clear();
    sensor_.observe(time_s, ships, observer, measurements_);
    reports_ += measurements_.size();
    tracks_.update(time_s, measurements_);
    tracks_.estimates(time_s, out);
}

Vec2 station_for(const SensorProfile& profile, const Scenario& scenario) {
    if (profile.station) return *profile.station;
    Vec2 sum;
    for (const AgentSpec& a : scenario.agents) sum = sum + a.start_position;
    return scenario.agents.empty() ? Vec2{} : sum * (1.0 / static_cast<double>(scenario.agents.size()));
}

TrueState true_state(const AgentSpec& agent, Vec2 position, double heading_rad, double speed_mps) {
    return {agent.id, agent.agent_class, position, heading_rad, speed_mps};
}

}  // namespace navint::perception
