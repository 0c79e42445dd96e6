#include "navint/perception/tracker.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace navint::perception {

namespace {

constexpr int kCv = 0;
constexpr int kCt = 1;
// Reports whose position is farther from the prediction than this (squared Mahalanobis distance,
// 10σ: no report of the tracked vessel short of a wrong position, yet within reach of a vessel that
// sped up between two Class B reports half a minute apart) are set aside; after kRestartAfter in a
// row the track starts again from the latest (a vessel whose reports jumped).
constexpr double kGate = 100.0;
constexpr int kRestartAfter = 3;
// ω's spread in each model: the turn model's initial, and the near-zero one of the straight model.
const double kTurnSigma0 = 2.0 * std::numbers::pi / 180.0;
constexpr double kStraightTurnVar = 1e-12;

/// Continuous white-noise acceleration of spectral density q over dt, one axis' (pos, vel) block.
void add_accel_noise(Covariance& p, double q, double dt) {
    const double q11 = q * dt * dt * dt / 3.0, q12 = q * dt * dt / 2.0, q22 = q * dt;
    for (int axis = 0; axis < 2; ++axis) {
        p(axis, axis) += q11;
        p(axis, axis + 2) += q12;
        p(axis + 2, axis) += q12;
        p(axis + 2, axis + 2) += q22;
    }
}

/// The coordinated turn's transition over dt at turn rate w (the straight line where w ≈ 0).
void turn_transition(double w, double dt, Eigen::Matrix<double, 4, 4>& f) {
    const double wt = w * dt;
    double s_w, c_w;  // sin(wt)/w, (1 − cos(wt))/w
    if (std::abs(wt) < 1e-6) {
        s_w = dt;
        c_w = 0.5 * w * dt * dt;
    } else {
        s_w = std::sin(wt) / w;
        c_w = (1.0 - std::cos(wt)) / w;
    }
    const double c = std::cos(wt), s = std::sin(wt);
    f << 1, 0, s_w, -c_w,  //
        0, 1, c_w, s_w,    //
        0, 0, c, -s,       //
        0, 0, s, c;
}

double gaussian_likelihood(double d2, double det, int dims) {
    return std::exp(-0.5 * d2) / std::sqrt(std::pow(2.0 * std::numbers::pi, dims) * std::max(det, 1e-300));
}

template <int M>
double kalman_update(State& x, Covariance& p, const Eigen::Matrix<double, M, 1>& z,
                     const Eigen::Matrix<double, M, M>& r, double* position_mahalanobis2 = nullptr) {
    // H selects the first two (position) or four (position, velocity) states.
    const Eigen::Matrix<double, M, 1> innovation = z - x.template head<M>();
    const Eigen::Matrix<double, M, M> s = p.template topLeftCorner<M, M>() + r;
    const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(s);
    const Eigen::Matrix<double, 5, M> ph = p.template leftCols<M>();
    const Eigen::Matrix<double, 5, M> k = llt.solve(ph.transpose()).transpose();
    const double d2 = innovation.dot(llt.solve(innovation));
    if (position_mahalanobis2 != nullptr) {
        // The gate reads the position alone: a reported velocity far from the prediction is a
        // vessel that changed speed or course between reports, which the track must follow.
        const Eigen::Vector2d dp = innovation.template head<2>();
        *position_mahalanobis2 = dp.dot(s.template topLeftCorner<2, 2>().llt().solve(dp));
    }
    x += k * innovation;
    // Joseph form: (I − KH) P (I − KH)ᵀ + K R Kᵀ stays symmetric and positive.
    Covariance ikh = Covariance::Identity();
    ikh.template leftCols<M>() -= k;
    p = ikh * p * ikh.transpose() + k * r * k.transpose();
    return gaussian_likelihood(d2, s.determinant(), M);
}

void to_cov3(const Eigen::Matrix2d& m, double out[3]) {
    out[0] = m(0, 0);
    out[1] = m(0, 1);
    out[2] = m(1, 1);
}

Eigen::Matrix2d from_cov3(const double c[3]) {
    Eigen::Matrix2d m;
    m << c[0], c[1], c[1], c[2];
    return m;
}

}  // namespace

double TrackEstimate::position_sigma_m() const {
    const double tr = position_cov[0] + position_cov[2];
    const double det = position_cov[0] * position_cov[2] - position_cov[1] * position_cov[1];
    const double largest = 0.5 * tr + std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
    return std::sqrt(std::max(0.0, largest));
}

double TrackEstimate::course_sigma_rad() const {
    if (speed_mps <= 0.0) return std::numbers::pi;
    // The velocity's variance across its direction (c, −s) for a course with unit vector (s, c).
    const double s = std::sin(course_rad), c = std::cos(course_rad);
    const double across2 = velocity_cov[0] * c * c - 2.0 * velocity_cov[1] * s * c + velocity_cov[2] * s * s;
    const double across = std::sqrt(std::max(0.0, across2));
    return across >= speed_mps ? std::numbers::pi : std::atan(across / speed_mps);
}

double TrackEstimate::speed_sigma_mps() const {
    const double s = std::sin(course_rad), c = std::cos(course_rad);
    return std::sqrt(std::max(0.0, velocity_cov[0] * s * s + 2.0 * velocity_cov[1] * s * c + velocity_cov[2] * c * c));
}

double TrackEstimate::velocity_sigma_mps() const {
    return std::sqrt(std::max(0.0, 0.5 * (velocity_cov[0] + velocity_cov[2])));
}

ImmTrack::ImmTrack(const TrackerConfig& config, const Measurement& first) : config_(config), contact_(first.contact) {
    State x = State::Zero();
    x(0) = first.position.x_m;
    x(1) = first.position.y_m;
    Covariance p = Covariance::Zero();
    p.topLeftCorner<2, 2>() = from_cov3(first.position_cov);
    if (first.has_velocity) {
        x(2) = first.velocity.x_m;
        x(3) = first.velocity.y_m;
        p.block<2, 2>(2, 2) = from_cov3(first.velocity_cov);
    } else {
        const double v2 = config_.initial_speed_sigma_mps * config_.initial_speed_sigma_mps;
        p(2, 2) = v2;
        p(3, 3) = v2;
    }
    models_[kCv] = {x, p};
    models_[kCv].p(4, 4) = kStraightTurnVar;
    models_[kCt] = {x, p};
    models_[kCt].p(4, 4) = kTurnSigma0 * kTurnSigma0;
    time_s_ = first.time_s;
    updates_ = 1;
    heading_rad_ = first.heading_rad;
}

void ImmTrack::predict(Model& m, int kind, double dt) const {
    if (dt <= 0.0) return;
    if (kind == kCv) {
        m.x(0) += m.x(2) * dt;
        m.x(1) += m.x(3) * dt;
        m.x(4) = 0.0;
        Covariance f = Covariance::Identity();
        f(0, 2) = dt;
        f(1, 3) = dt;
        f(4, 4) = 0.0;
        m.p = f * m.p * f.transpose();
        m.p(4, 4) = kStraightTurnVar;
        add_accel_noise(m.p, config_.cv_accel_mps2 * config_.cv_accel_mps2, dt);
        return;
    }
    const double w = m.x(4);
    Eigen::Matrix<double, 4, 4> f4;
    turn_transition(w, dt, f4);
    // ∂/∂ω of the transition, by central difference (the closed form is long and this is exact
    // enough at the step sizes a tracker sees).
    const double h = 1e-5;
    Eigen::Matrix<double, 4, 4> fp, fm;
    turn_transition(w + h, dt, fp);
    turn_transition(w - h, dt, fm);
    const Eigen::Vector4d kin = m.x.head<4>();
    const Eigen::Vector4d dfdw = (fp - fm) * kin / (2.0 * h);
    Covariance jac = Covariance::Identity();
    jac.topLeftCorner<4, 4>() = f4;
    jac.block<4, 1>(0, 4) = dfdw;
    m.x.head<4>() = f4 * kin;
    m.p = jac * m.p * jac.transpose();
    add_accel_noise(m.p, config_.ct_accel_mps2 * config_.ct_accel_mps2, dt);
    const double qw = config_.ct_turn_accel_deg_s2 * std::numbers::pi / 180.0;
    m.p(4, 4) += qw * qw * dt;
}

void ImmTrack::predicted(double time_s, Model out[2], double mu[2]) const {
    const double dt = std::max(0.0, time_s - time_s_);
    // The models' switching over dt: each leaves at the rate of its mean sojourn.
    const double leave_cv = 1.0 - std::exp(-dt / config_.cv_sojourn_s);
    const double leave_ct = 1.0 - std::exp(-dt / config_.ct_sojourn_s);
    const double pi[2][2] = {{1.0 - leave_cv, leave_cv}, {leave_ct, 1.0 - leave_ct}};
    for (int j = 0; j < 2; ++j) {
        mu[j] = pi[0][j] * mu_[0] + pi[1][j] * mu_[1];
        const double w0 = mu[j] > 0.0 ? pi[0][j] * mu_[0] / mu[j] : 0.5;
        const double w1 = 1.0 - w0;
        State x = w0 * models_[0].x + w1 * models_[1].x;
        const State d0 = models_[0].x - x, d1 = models_[1].x - x;
        Covariance p = w0 * (models_[0].p + d0 * d0.transpose()) + w1 * (models_[1].p + d1 * d1.transpose());
        out[j] = {x, p};
        predict(out[j], j, dt);
    }
}

bool ImmTrack::update(const Measurement& m) {
    if (m.time_s < time_s_) return false;
    Model pred[2];
    double mu[2];
    predicted(m.time_s, pred, mu);
    double likelihood[2];
    double d2[2] = {0, 0};
    for (int j = 0; j < 2; ++j) {
        const Eigen::Matrix2d rp = from_cov3(m.position_cov);
        if (m.has_velocity) {
            Eigen::Vector4d z(m.position.x_m, m.position.y_m, m.velocity.x_m, m.velocity.y_m);
            Eigen::Matrix4d r = Eigen::Matrix4d::Zero();
            r.topLeftCorner<2, 2>() = rp;
            r.bottomRightCorner<2, 2>() = from_cov3(m.velocity_cov);
            likelihood[j] = kalman_update<4>(pred[j].x, pred[j].p, z, r, &d2[j]);
        } else {
            const Eigen::Vector2d z(m.position.x_m, m.position.y_m);
            likelihood[j] = kalman_update<2>(pred[j].x, pred[j].p, z, rp, &d2[j]);
        }
    }
    if (std::min(d2[0], d2[1]) > kGate) {
        if (++rejected_ < kRestartAfter) return false;
        *this = ImmTrack(config_, m);
        return true;
    }
    rejected_ = 0;
    const double total = likelihood[0] * mu[0] + likelihood[1] * mu[1];
    if (total > 1e-300) {
        mu_[0] = likelihood[0] * mu[0] / total;
        mu_[1] = 1.0 - mu_[0];
    } else {
        mu_[0] = mu[0];
        mu_[1] = mu[1];
    }
    // Neither model certain: a turn must stay possible, and a straight run too.
    mu_[0] = std::clamp(mu_[0], 1e-3, 1.0 - 1e-3);
    mu_[1] = 1.0 - mu_[0];
    models_[0] = pred[0];
    models_[1] = pred[1];
    time_s_ = m.time_s;
    ++updates_;
    if (m.heading_rad) heading_rad_ = m.heading_rad;
    return true;
}

TrackEstimate ImmTrack::estimate(double time_s) const {
    Model pred[2];
    double mu[2];
    predicted(time_s, pred, mu);
    const State x = mu[0] * pred[0].x + mu[1] * pred[1].x;
    const State d0 = pred[0].x - x, d1 = pred[1].x - x;
    const Covariance p = mu[0] * (pred[0].p + d0 * d0.transpose()) + mu[1] * (pred[1].p + d1 * d1.transpose());
    TrackEstimate e;
    e.contact = contact_;
    e.time_s = time_s;
    e.position = {x(0), x(1)};
    e.velocity = {x(2), x(3)};
    e.speed_mps = norm(e.velocity);
    e.course_rad = e.speed_mps > 0.0 ? bearing_rad({0, 0}, e.velocity) : 0.0;
    e.turn_rate_deg_s = -x(4) * 180.0 / std::numbers::pi;
    to_cov3(p.topLeftCorner<2, 2>(), e.position_cov);
    to_cov3(p.block<2, 2>(2, 2), e.velocity_cov);
    e.turn_probability = mu[1];
    e.heading_rad = heading_rad_;
    e.last_update_s = time_s_;
    e.updates = updates_;
    return e;
}

void TrackBook::update(double time_s, std::span<const Measurement> reports) {
    for (const Measurement& m : reports) {
        auto it = tracks_.find(m.contact);
        if (it == tracks_.end()) {
            tracks_.emplace(m.contact, ImmTrack(config_, m));
        } else {
            it->second.update(m);
        }
    }
    dropped_ += std::erase_if(
        tracks_, [&](const auto& entry) { return time_s - entry.second.last_update_s() > config_.drop_after_s; });
}

void TrackBook::estimates(double time_s, std::vector<TrackEstimate>& out) const {
    out.clear();
    for (const auto& [id, track] : tracks_) {
        if (track.updates() >= config_.confirm_updates) out.push_back(track.estimate(time_s));
    }
    std::sort(out.begin(), out.end(),
              [](const TrackEstimate& a, const TrackEstimate& b) { return a.contact < b.contact; });
}

const ImmTrack* TrackBook::find(std::uint32_t contact) const {
    const auto it = tracks_.find(contact);
    return it == tracks_.end() ? nullptr : &it->second;
}

}  // namespace navint::perception
