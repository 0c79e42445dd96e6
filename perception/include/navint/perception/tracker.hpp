#pragma once
// Tracking: an interacting-multiple-model (IMM) filter per contact over a constant-velocity and a
// coordinated-turn model (state x, y, vx, vy, ω; x east, y north, ω counter-clockwise), as maritime
// surveillance trackers run it (Bar-Shalom, Li and Kirubarajan, "Estimation with Applications to
// Tracking and Navigation", ch. 11). It takes positions (and velocities where the sensor gives them)
// with their covariance, coasts through missed reports and gives position, velocity, course, speed,
// turn rate and their covariance at any time. No DDS; Eigen's fixed-size matrices, no allocation per
// update.

#include "navint/perception/sensor.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

namespace navint::perception {

using State = Eigen::Matrix<double, 5, 1>;
using Covariance = Eigen::Matrix<double, 5, 5>;

/// A track's estimate at one time.
struct TrackEstimate {
    std::uint32_t contact = 0;
    double time_s = 0.0;
    Vec2 position;
    Vec2 velocity;
    double course_rad = 0.0;  // nautical, of the velocity
    double speed_mps = 0.0;
    double turn_rate_deg_s = 0.0;        // nautical: + to starboard
    double position_cov[3] = {0, 0, 0};  // xx, xy, yy
    double velocity_cov[3] = {0, 0, 0};
    double turn_probability = 0.0;      // the coordinated-turn model's share
    std::optional<double> heading_rad;  // the latest reported gyro heading, if any
    double last_update_s = 0.0;
    int updates = 0;

    /// σ of the position along its largest axis, and of the course (from the velocity's spread across
    /// it; π where the speed is within its own error).
    double position_sigma_m() const;
    double course_sigma_rad() const;
    double speed_sigma_mps() const;
    /// The velocity's σ per axis (the root mean square of its two variances).
    double velocity_sigma_mps() const;
};

/// One contact's IMM filter.
class ImmTrack {
public:
    ImmTrack(const TrackerConfig& config, const Measurement& first);

    /// Folds in a report (its time at or after the last one's; an older one is ignored and false).
    bool update(const Measurement& m);
    /// The estimate at `time_s` (predicted from the last report; no change to the track).
    TrackEstimate estimate(double time_s) const;
    double last_update_s() const { return time_s_; }
    int updates() const { return updates_; }
    std::uint32_t contact() const { return contact_; }

private:
    struct Model {
        State x;
        Covariance p;
    };
    void predict(Model& m, int kind, double dt) const;
    /// The models mixed and predicted to `time_s`, with their prior probabilities.
    void predicted(double time_s, Model out[2], double mu[2]) const;

    TrackerConfig config_;
    std::uint32_t contact_ = 0;
    Model models_[2];  // 0: constant velocity, 1: coordinated turn
    double mu_[2] = {0.9, 0.1};
    double time_s_ = 0.0;
    int updates_ = 0;
    int rejected_ = 0;  // reports in a row outside the gate
    std::optional<double> heading_rad_;
};

/// The tracks of one observer (or a shore station): one per contact, begun at its first report,
/// dropped after TrackerConfig::drop_after_s without one.
class TrackBook {
public:
    explicit TrackBook(TrackerConfig config) : config_(config) {}

    /// Folds in reports (in time order per contact) and drops the stale tracks as of `time_s`.
    void update(double time_s, std::span<const Measurement> reports);
    /// The confirmed tracks' estimates at `time_s`, by contact id (ascending).
    void estimates(double time_s, std::vector<TrackEstimate>& out) const;
    const ImmTrack* find(std::uint32_t contact) const;
    std::size_t size() const { return tracks_.size(); }
    std::uint64_t dropped() const { return dropped_; }

private:
    TrackerConfig config_;
    std::unordered_map<std::uint32_t, ImmTrack> tracks_;
    std::uint64_t dropped_ = 0;
};

}  // namespace navint::perception
