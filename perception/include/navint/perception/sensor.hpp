#pragma once
// Sensor profiles and their simulation: what a ship or a shore station measures of the others, at
// the sensor's own update rate, with its own errors and losses. Deterministic by seed: each vessel
// (and each observer–contact pair) draws from its own stream, so the measurements do not depend on
// the order ships are listed in. The profile file format is in scenarios/sensors/README.md.

#include "navint/common/geometry.hpp"
#include "navint/common/scenario.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

namespace navint::perception {

/// How the tracker behind a sensor is tuned (tracker.hpp); a profile may override the defaults.
struct TrackerConfig {
    double cv_accel_mps2 = 0.02;           // constant-velocity model: white acceleration noise, σ
    double ct_accel_mps2 = 0.2;            // coordinated-turn model: white acceleration noise, σ
    double ct_turn_accel_deg_s2 = 0.2;     // coordinated-turn model: turn-rate noise, σ per √s
    double cv_sojourn_s = 60.0;            // mean time in the constant-velocity model before a turn
    double ct_sojourn_s = 30.0;            // mean time in a turn
    double initial_speed_sigma_mps = 8.0;  // velocity's σ of a track begun from a position alone
    double drop_after_s = 30.0;            // a track with no report for this long is dropped
    int confirm_updates = 2;               // reports before a track is given out (its velocity known)

    friend bool operator==(const TrackerConfig&, const TrackerConfig&) = default;
};

enum class SensorKind : std::uint8_t {
    perfect,   // the simulator's state itself (no measurement, no tracker)
    periodic,  // position, course and speed every interval_s (0: every frame), Gaussian errors
    ais,       // AIS position reports (ITU-R M.1371): Class A / B intervals, GNSS error, SOG/COG
    radar,     // range and bearing from the observer, one scan per period, no course or speed
};

struct SensorProfile {
    std::string name;
    SensorKind kind = SensorKind::perfect;
    std::string source;  // the file it came from, or "built-in"
    // periodic
    double interval_s = 0.0;
    double course_sigma_deg = 0.0;
    double speed_sigma_mps = 0.0;
    // periodic and ais
    double position_sigma_m = 0.0;
    // ais
    double sog_sigma_mps = 0.2;
    double sog_resolution_kn = 0.1;
    double cog_sigma_deg = 3.0;
    double heading_sigma_deg = 2.0;
    std::vector<AgentClass> class_b;  // classes that carry Class B transponders (no gyro heading)
    // radar
    double range_sigma_m = 20.0;
    double bearing_sigma_deg = 0.5;
    double scan_period_s = 2.5;
    double max_range_m = 0.0;     // 0: no limit of its own (the line of sight's)
    std::optional<Vec2> station;  // a shore radar's position (default: the scenario's ships' centre)
    // all but perfect
    double loss = 0.0;  // fraction of reports or detections lost
    TrackerConfig tracker;
    // The recognizer's model file for this sensor's tracks (empty: the caller's default): resolved,
    // from "models" as written (a name in scenarios/models/, or a path relative to the profile).
    std::filesystem::path models;

    bool perfect() const { return kind == SensorKind::perfect; }
    friend bool operator==(const SensorProfile&, const SensorProfile&) = default;
};

std::string_view to_string(SensorKind kind);

/// The profiles shipped in scenarios/sensors/ (perfect, ais, radar), by name.
std::vector<std::string> builtin_sensor_names();
/// NAME (a shipped profile) or a path to a profile file. Throws FileError (file, field, problem) or
/// ConfigError for a name that is neither.
SensorProfile resolve_sensor(const std::string& name_or_file);
SensorProfile load_sensor_profile(const std::filesystem::path& path);
SensorProfile sensor_profile_from_json(const nlohmann::json& document, const std::string& source);
nlohmann::json sensor_profile_to_json(const SensorProfile& profile);
/// The `periodic` profile the evaluation's --position-noise-m, --heading-noise-deg and
/// --speed-noise-mps flags describe: every frame, those errors, `drop` of the frames lost.
SensorProfile noise_profile(double position_m, double heading_deg, double speed_mps, double drop);

/// One ship as the simulator has it.
struct TrueState {
    std::uint32_t id = 0;
    AgentClass agent_class = AgentClass::unknown;
    Vec2 position;
    double heading_rad = 0.0;  // the simulator's ships move along their heading
    double speed_mps = 0.0;
};

/// One report or detection of a contact: a position and, where the sensor gives one, a velocity,
/// each with its covariance (x east, y north).
struct Measurement {
    std::uint32_t contact = 0;
    double time_s = 0.0;
    Vec2 position;
    double position_cov[3] = {0, 0, 0};  // xx, xy, yy (m²)
    bool has_velocity = false;
    Vec2 velocity;
    double velocity_cov[3] = {0, 0, 0};  // (m/s)²
    std::optional<double> heading_rad;   // a gyro heading, where the report carries one
};

/// A received AIS report as the tracker takes it: the position with the profile's GNSS error and,
/// where SOG and COG both came, the velocity with theirs (COG's growing as the speed falls, the same
/// velocity error seen from a shorter vector).
Measurement ais_measurement(const SensorProfile& profile, std::uint32_t mmsi, double time_s, Vec2 position,
                            std::optional<double> sog_mps, std::optional<double> cog_rad,
                            std::optional<double> heading_rad = std::nullopt);
/// σ of an AIS report's COG at `speed_mps`.
double ais_cog_sigma_rad(const SensorProfile& profile, double speed_mps);

/// Reporting interval of an AIS transponder (ITU-R M.1371-5, Annex 1, Tables 1 and 2): Class A by
/// speed and whether it is changing course, Class B "CS" by speed.
double ais_report_interval_s(bool class_b, double speed_mps, bool changing_course);

/// One sensor's simulation. `observe` is called every frame with the ships' true states and appends
/// the measurements made during that frame. For radar, `observer` is the antenna's position (a ship's
/// own, or a shore station's); the others ignore it.
class Sensor {
public:
    Sensor(SensorProfile profile, std::uint64_t seed, std::uint32_t observer_id = 0);

    void observe(double time_s, std::span<const TrueState> ships, Vec2 observer, std::vector<Measurement>& out);
    const SensorProfile& profile() const { return profile_; }

private:
    struct Contact {
        std::uint64_t stream = 0;  // this contact's random stream
        bool scheduled = false;    // next_report_s holds a time (times may be negative: a pre-roll)
        double next_report_s = 0.0;
        double last_heading_rad = 0.0;
        double last_time_s = -1.0;
        double turn_rate_deg_s = 0.0;
    };
    Contact& contact(std::uint32_t id, double time_s);
    void measure_ais(const TrueState& s, Contact& c, double time_s, std::vector<Measurement>& out);
    void measure_radar(const TrueState& s, Contact& c, double time_s, Vec2 observer, std::vector<Measurement>& out);
    void measure_periodic(const TrueState& s, Contact& c, double time_s, std::vector<Measurement>& out);

    SensorProfile profile_;
    std::uint64_t seed_;
    std::uint32_t observer_id_;
    double antenna_phase_ = 0.0;  // radar: fraction of a scan at time 0
    std::unordered_map<std::uint32_t, Contact> contacts_;
};

}  // namespace navint::perception
