#include "navint/simulator/ais_world.hpp"

#include "navint/common/error.hpp"

namespace navint::sim {

namespace {
ais::Recording read(const Scenario& s) {
    if (!s.ais) throw Error("scenario '" + s.name + "' has no \"ais\" section");
    return ais::read_file(s.ais->path);
}
}  // namespace

Scenario scenario_of_recording(const std::filesystem::path& file, double physics_hz) {
    const ais::Recording recording = ais::read_file(file);
    if (recording.reports.empty()) throw Error(file.string() + ": no vessel positions in the recording");
    Scenario s;
    s.name = file.stem().string();
    s.description = "AIS recording " + file.string();
    s.physics_hz = physics_hz;
    AisSource a;
    a.file = file.string();
    a.path = file;
    const auto [lat, lon] = ais::centre_of(recording);
    a.origin_lat_deg = lat;
    a.origin_lon_deg = lon;
    s.ais = a;
    const ais::Projection projection(lat, lon);
    const ais::Tracks tracks(recording, projection);
    std::vector<ais::Sample> present;
    bool first = true;
    for (double t = tracks.start_s(); t <= tracks.end_s(); t += 10.0) {
        tracks.sample(t, present);
        for (const auto& v : present) {
            s.bounds_min =
                first ? v.position
                      : Vec2{std::min(s.bounds_min.x_m, v.position.x_m), std::min(s.bounds_min.y_m, v.position.y_m)};
            s.bounds_max =
                first ? v.position
                      : Vec2{std::max(s.bounds_max.x_m, v.position.x_m), std::max(s.bounds_max.y_m, v.position.y_m)};
            first = false;
        }
    }
    s.bounds_min = s.bounds_min - Vec2{1000.0, 1000.0};
    s.bounds_max = s.bounds_max + Vec2{1000.0, 1000.0};
    s.duration_s = tracks.end_s() - tracks.start_s();
    return s;
}

ais::Projection AisWorld::projection_of(const Scenario& s, const ais::Recording& recording) {
    if (s.ais->origin_lat_deg && s.ais->origin_lon_deg) return {*s.ais->origin_lat_deg, *s.ais->origin_lon_deg};
    const auto [lat, lon] = ais::centre_of(recording);
    return {lat, lon};
}

AisWorld::AisWorld(const Scenario& scenario)
    : recording_(read(scenario)),
      projection_(projection_of(scenario, recording_)),
      tracks_(recording_, projection_),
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
