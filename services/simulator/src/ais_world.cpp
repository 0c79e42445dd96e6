#include "navint/simulator/ais_world.hpp"

#include "navint/common/error.hpp"

namespace navint::sim {

namespace {
ais::Recording read(const Scenario& s) {
    if (!s.ais) throw Error("scenario '" + s.name + "' has no \"ais\" section");
    return ais::read_file(s.ais->path);
}
}  // namespace

ais::Projection AisWorld::projection_of(const Scenario& s, const ais::Recording& recording) {
    if (s.ais->origin_lat_deg && s.ais->origin_lon_deg) return {*s.ais->origin_lat_deg, *s.ais->origin_lon_deg};
    const auto [lat, lon] = ais::centre_of(recording);
    return {lat, lon};
}

AisWorld::AisWorld(const Scenario& scenario)
    : recording_(read(scenario)),
      projection_(projection_of(scenario, recording_)),
      tracks_(recording_, projection_),
      read_stats_(recording_.stats),
      dt_s_(scenario.time_step_s()) {
    if (tracks_.vessels().empty()) throw Error(scenario.ais->path.string() + ": no vessel positions in the recording");
    t0_s_ = tracks_.start_s() + scenario.ais->start_s;
    for (const std::uint32_t mmsi : tracks_.vessels()) {
        AgentSpec a;
        a.id = mmsi;
        a.name = "MMSI " + std::to_string(mmsi);
        // Unknown hulls: a mid-sized vessel (what the visibility model uses for occlusion).
        a.length_m = 40.0;
        a.beam_m = 8.0;
        a.max_speed_mps = 20.0;
        if (const auto v = recording_.vessels.find(mmsi); v != recording_.vessels.end()) {
            if (!v->second.name.empty()) a.name = v->second.name;
            if (v->second.ship_type) a.agent_class = ais::class_of_ship_type(*v->second.ship_type);
        }
        agents_.push_back(std::move(a));
    }
    recording_.reports.clear();  // the tracks have them
    recording_.reports.shrink_to_fit();
    tracks_.sample(t0_s_, present_);
}

void AisWorld::step() {
    ++frame_;
    tracks_.sample(t0_s_ + sim_time_s(), present_);
}

}  // namespace navint::sim
