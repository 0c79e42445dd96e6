// Sensor profiles, their simulation and the IMM tracker, on known trajectories.

#include "navint/common/error.hpp"
#include "navint/common/json_reader.hpp"
#include "navint/common/random.hpp"
#include "navint/perception/perception.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace navint;
using namespace navint::perception;

namespace {

std::filesystem::path sensors_dir() { return std::filesystem::path(NAVINT_SCENARIOS_DIR) / "sensors"; }

/// A ship on a straight course, or turning at a constant rate from `turn_at_s` on.
struct Trajectory {
    Vec2 start{0, 0};
    double heading_deg = 45.0;
    double speed_mps = 8.0;
    double turn_at_s = 1e9;
    double turn_deg_s = 0.0;  // nautical: + to starboard

    TrueState at(double t, std::uint32_t id = 7) const {
        TrueState s;
        s.id = id;
        s.agent_class = AgentClass::merchant;
        s.speed_mps = speed_mps;
        const double h0 = deg_to_rad(heading_deg);
        const double straight = std::min(t, turn_at_s);
        s.position = start + heading_vector(h0) * (speed_mps * straight);
        s.heading_rad = h0;
        if (t > turn_at_s) {
            const double w = deg_to_rad(turn_deg_s), dt = t - turn_at_s;
            // Arc of radius v/w: integrate the heading h0 + w τ.
            const double r = speed_mps / w;
            const Vec2 d{r * (std::cos(h0) - std::cos(h0 + w * dt)), r * (std::sin(h0 + w * dt) - std::sin(h0))};
            s.position = s.position + d;
            s.heading_rad = wrap_two_pi(h0 + w * dt);
        }
        return s;
    }
};

SensorProfile shipped(const std::string& name) { return load_sensor_profile(sensors_dir() / (name + ".json")); }

/// Runs one ship through a sensor and a track at 30 Hz for `seconds`; returns the estimates at each
/// whole second after `from_s`.
std::vector<std::pair<TrueState, TrackEstimate>> track(const SensorProfile& p, const Trajectory& traj, double seconds,
                                                       double from_s, std::uint64_t seed, Vec2 station = {-2000, 0}) {
    Perception perception(p, seed, 0, station);
    std::vector<std::pair<TrueState, TrackEstimate>> out;
    std::vector<TrackEstimate> estimates;
    for (int f = 0; f <= static_cast<int>(seconds * 30); ++f) {
        const double t = f / 30.0;
        const TrueState truth = traj.at(t);
        perception.observe(t, std::span(&truth, 1), estimates);
        if (t >= from_s && f % 30 == 0 && !estimates.empty()) out.emplace_back(truth, estimates.front());
    }
    return out;
}

}  // namespace

TEST(SensorProfiles, ShippedProfilesLoad) {
    EXPECT_TRUE(shipped("perfect").perfect());
    const SensorProfile ais = shipped("ais");
    EXPECT_EQ(ais.kind, SensorKind::ais);
    EXPECT_EQ(ais.position_sigma_m, 10.0);
    EXPECT_EQ(ais.loss, 0.05);
    EXPECT_EQ(ais.class_b, (std::vector<AgentClass>{AgentClass::small_boat, AgentClass::pleasure}));
    const SensorProfile radar = shipped("radar");
    EXPECT_EQ(radar.kind, SensorKind::radar);
    EXPECT_EQ(radar.scan_period_s, 2.5);
    EXPECT_EQ(resolve_sensor("radar"), radar);
    EXPECT_EQ(sensor_profile_from_json(sensor_profile_to_json(ais), ais.source), ais);
    EXPECT_EQ(sensor_profile_from_json(sensor_profile_to_json(radar), radar.source), radar);
}

TEST(SensorProfiles, BadFilesNameTheField) {
    const auto expect_error = [](const char* text, const std::string& field, const std::string& needle) {
        try {
            sensor_profile_from_json(parse_json_text(text, "s.json"), "s.json");
            ADD_FAILURE() << "accepted " << text;
        } catch (const FileError& e) {
            EXPECT_EQ(e.field(), field) << e.what();
            EXPECT_NE(e.problem().find(needle), std::string::npos) << e.what();
        }
    };
    expect_error(R"({"navint_sensor": 1, "name": "x", "kind": "sonar"})", "/kind", "unknown sensor kind 'sonar'");
    expect_error(R"({"navint_sensor": 2, "name": "x", "kind": "ais"})", "/navint_sensor", "version");
    expect_error(R"({"navint_sensor": 1, "name": "x", "kind": "ais", "loss": 1.5})", "/loss", "below 1");
    expect_error(R"({"navint_sensor": 1, "name": "x", "kind": "ais", "range_sigma_m": 5})", "/range_sigma_m",
                 "not a field of a ais sensor");
    expect_error(R"({"navint_sensor": 1, "name": "x", "kind": "radar", "scan_period_s": 0})", "/scan_period_s",
                 "must be > 0");
    expect_error(R"({"navint_sensor": 1, "name": "x", "kind": "ais", "class_b": ["yacht"]})", "/class_b/0",
                 "must be one of");
    expect_error(R"({"navint_sensor": 1, "name": "x", "kind": "radar", "colour": "red"})", "/colour", "unknown");
    expect_error(R"({"navint_sensor": 1, "name": "x", "kind": "radar", "tracker": {"drop_after_s": -1}})",
                 "/tracker/drop_after_s", "must be > 0");
    EXPECT_THROW(resolve_sensor("sonar"), ConfigError);
    EXPECT_THROW(resolve_sensor("/nonexistent/sensor.json"), FileError);
}

TEST(SensorProfiles, AisIntervalsAreTheStandardsByClassSpeedAndTurn) {
    const double kn = 1852.0 / 3600.0;
    EXPECT_EQ(ais_report_interval_s(false, 10 * kn, false), 10.0);
    EXPECT_NEAR(ais_report_interval_s(false, 10 * kn, true), 10.0 / 3.0, 1e-12);
    EXPECT_EQ(ais_report_interval_s(false, 18 * kn, false), 6.0);
    EXPECT_EQ(ais_report_interval_s(false, 18 * kn, true), 2.0);
    EXPECT_EQ(ais_report_interval_s(false, 25 * kn, false), 2.0);
    EXPECT_EQ(ais_report_interval_s(true, 1 * kn, false), 180.0);
    EXPECT_EQ(ais_report_interval_s(true, 10 * kn, false), 30.0);
}

TEST(Sensors, AisReportsAtItsOwnRateWithItsOwnErrors) {
    const SensorProfile p = shipped("ais");
    Sensor sensor(p, 3);
    const Trajectory traj;  // 8 m/s ≈ 15.6 kn: a Class A reports every 6 s
    std::vector<Measurement> reports;
    for (int f = 0; f <= 30 * 600; ++f) {
        const TrueState s = traj.at(f / 30.0);
        sensor.observe(f / 30.0, std::span(&s, 1), {}, reports);
    }
    // 600 s at 6 s, one report in twenty lost.
    EXPECT_GT(reports.size(), 85U);
    EXPECT_LT(reports.size(), 101U);
    double e2 = 0.0, sog_e = 0.0;
    for (const Measurement& m : reports) {
        const TrueState s = traj.at(m.time_s);
        e2 += std::pow(distance(m.position, s.position), 2);
        sog_e += std::abs(norm(m.velocity) - s.speed_mps);
        ASSERT_TRUE(m.has_velocity);
        ASSERT_TRUE(m.heading_rad.has_value());  // Class A: a gyro heading
    }
    const double rms = std::sqrt(e2 / static_cast<double>(reports.size()));
    EXPECT_NEAR(rms, 10.0 * std::sqrt(2.0), 3.0);  // σ 10 m per axis
    EXPECT_LT(sog_e / static_cast<double>(reports.size()), 0.3);
    // Deterministic by seed; another seed, other errors.
    Sensor again(p, 3), other(p, 4);
    std::vector<Measurement> r2, r3;
    for (int f = 0; f <= 30 * 600; ++f) {
        const TrueState s = traj.at(f / 30.0);
        again.observe(f / 30.0, std::span(&s, 1), {}, r2);
        other.observe(f / 30.0, std::span(&s, 1), {}, r3);
    }
    ASSERT_EQ(r2.size(), reports.size());
    EXPECT_EQ(r2.back().position, reports.back().position);
    EXPECT_NE(r3.back().position, reports.back().position);
}

TEST(Sensors, RadarPaintsEachContactOnceAScanWithNoVelocity) {
    const SensorProfile p = shipped("radar");
    Sensor sensor(p, 1);
    std::vector<Measurement> reports;
    const Trajectory traj;
    for (int f = 0; f <= 30 * 100; ++f) {
        const TrueState s = traj.at(f / 30.0);
        sensor.observe(f / 30.0, std::span(&s, 1), {-2000, 0}, reports);
    }
    EXPECT_GE(reports.size(), 34U);  // 40 scans, 5% missed
    EXPECT_LE(reports.size(), 41U);
    for (std::size_t i = 1; i < reports.size(); ++i) {
        const double gap = reports[i].time_s - reports[i - 1].time_s;
        EXPECT_NEAR(std::fmod(gap + 0.2, 2.5), 0.2, 0.2) << "a scan is 2.5 s";
        EXPECT_FALSE(reports[i].has_velocity);
    }
}

TEST(Tracker, ConvergesOnAStraightCourseUnderEachSensor) {
    for (const std::string name : {"ais", "radar"}) {
        const auto steps = track(shipped(name), Trajectory{}, 300.0, 120.0, 5);
        ASSERT_GT(steps.size(), 150U) << name;
        double course_e = 0.0, speed_e = 0.0, pos_e = 0.0;
        for (const auto& [truth, e] : steps) {
            course_e += std::abs(rad_to_deg(wrap_pi(e.course_rad - truth.heading_rad)));
            speed_e += std::abs(e.speed_mps - truth.speed_mps);
            pos_e += distance(e.position, truth.position);
        }
        const double n = static_cast<double>(steps.size());
        EXPECT_LT(course_e / n, name == "ais" ? 2.0 : 3.5) << name;  // degrees: radar measures no velocity
        EXPECT_LT(speed_e / n, 0.3) << name;                         // m/s
        EXPECT_LT(pos_e / n, name == "ais" ? 10.0 : 20.0) << name;
    }
}

TEST(Tracker, ItsCovarianceIsConsistentWithItsErrors) {
    // Normalised estimation error squared of the position, over many seeds: a consistent filter's is
    // about 2 (two degrees of freedom) on average; far above, it claims more than it knows.
    for (const std::string name : {"ais", "radar"}) {
        double nees = 0.0;
        int n = 0;
        for (std::uint64_t seed = 1; seed <= 20; ++seed) {
            for (const auto& [truth, e] : track(shipped(name), Trajectory{}, 200.0, 100.0, seed)) {
                const double dx = e.position.x_m - truth.position.x_m, dy = e.position.y_m - truth.position.y_m;
                const double a = e.position_cov[0], b = e.position_cov[1], c = e.position_cov[2];
                const double det = a * c - b * b;
                nees += (c * dx * dx - 2 * b * dx * dy + a * dy * dy) / det;
                ++n;
            }
        }
        EXPECT_GT(nees / n, 0.5) << name;
        EXPECT_LT(nees / n, 5.0) << name;
    }
}

TEST(Tracker, FollowsATurnAndReportsItsRate) {
    Trajectory turning;
    turning.turn_at_s = 60.0;
    turning.turn_deg_s = 1.5;  // to starboard
    const auto steps = track(shipped("radar"), turning, 150.0, 100.0, 2);
    ASSERT_FALSE(steps.empty());
    double rate = 0.0, course_e = 0.0, turn_p = 0.0;
    for (const auto& [truth, e] : steps) {
        rate += e.turn_rate_deg_s;
        course_e += std::abs(rad_to_deg(wrap_pi(e.course_rad - truth.heading_rad)));
        turn_p += e.turn_probability;
    }
    const double n = static_cast<double>(steps.size());
    EXPECT_NEAR(rate / n, 1.5, 0.5);
    EXPECT_LT(course_e / n, 6.0);
    EXPECT_GT(turn_p / n, 0.5) << "the turn model leads in a turn";
}

TEST(Tracker, CoastsThroughMissedReportsAndDropsStaleTracks) {
    SensorProfile p = shipped("radar");
    Perception perception(p, 1, 0, {-2000, 0});
    const Trajectory traj;
    std::vector<TrackEstimate> estimates;
    for (int f = 0; f <= 30 * 60; ++f) {
        const TrueState s = traj.at(f / 30.0);
        perception.observe(f / 30.0, std::span(&s, 1), estimates);
    }
    ASSERT_EQ(estimates.size(), 1U);
    // The ship goes silent (behind land, say): the track coasts along its course for a few scans...
    for (int f = 30 * 60 + 1; f <= 30 * 68; ++f) perception.observe(f / 30.0, {}, estimates);
    ASSERT_EQ(estimates.size(), 1U) << "coasting";
    EXPECT_LT(distance(estimates.front().position, traj.at(68.0).position), 40.0);
    EXPECT_GT(estimates.front().position_sigma_m(), 5.0) << "and grows less sure";
    // ...and is dropped once it has been silent for longer than the tracker allows.
    for (int f = 30 * 68 + 1; f <= 30 * 75; ++f) perception.observe(f / 30.0, {}, estimates);
    EXPECT_TRUE(estimates.empty());
    EXPECT_EQ(perception.tracks().dropped(), 1U);
}

TEST(Tracker, ARunOfReportsFarFromTheTrackStartsItAgain) {
    TrackerConfig c;
    Measurement m;
    m.contact = 1;
    m.position = {0, 0};
    m.position_cov[0] = m.position_cov[2] = 100.0;
    m.has_velocity = true;
    m.velocity = {5, 0};
    m.velocity_cov[0] = m.velocity_cov[2] = 0.04;
    ImmTrack track(c, m);
    for (int k = 1; k <= 10; ++k) {
        m.time_s = k * 10.0;
        m.position = {50.0 * k, 0};
        ASSERT_TRUE(track.update(m));
    }
    // A report 5 km off (a wrong position, or another vessel under the same MMSI) is set aside...
    m.time_s = 110.0;
    m.position = {550.0, 5000.0};
    EXPECT_FALSE(track.update(m));
    EXPECT_NEAR(track.estimate(110.0).position.y_m, 0.0, 5.0);
    // ...but when the reports stay there, the track follows them.
    m.time_s = 120.0;
    EXPECT_FALSE(track.update(m));
    m.time_s = 130.0;
    EXPECT_TRUE(track.update(m));
    EXPECT_NEAR(track.estimate(130.0).position.y_m, 5000.0, 20.0);
    // An older report than the last is ignored.
    m.time_s = 100.0;
    EXPECT_FALSE(track.update(m));
}

TEST(Perception, PerfectIsTheTruthItself) {
    Perception perfect(shipped("perfect"), 1);
    const Trajectory traj;
    std::vector<TrackEstimate> e;
    const TrueState s = traj.at(12.0);
    perfect.observe(12.0, std::span(&s, 1), e);
    ASSERT_EQ(e.size(), 1U);
    EXPECT_EQ(e[0].position, s.position);
    EXPECT_EQ(e[0].course_rad, s.heading_rad);
    EXPECT_EQ(e[0].speed_mps, s.speed_mps);
    EXPECT_EQ(e[0].velocity_sigma_mps(), 0.0);
}
