#include "navint/kernels/symbolizer.hpp"

#include <cmath>

namespace navint::kernels {

namespace {

/// 0: increasing, 1: decreasing, 2: constant.
int trend(double delta, double threshold) {
    if (delta > threshold) return 0;
    if (delta < -threshold) return 1;
    return 2;
}

/// Angle between a ship's heading and the direction to a point, in degrees (0..180).
double off_bow_deg(const Kinematics& ship, Vec2 point) {
    return std::abs(rad_to_deg(wrap_pi(bearing_rad(ship.position, point) - ship.heading_rad)));
}

}  // namespace

int feature_value(const FeatureSpec& f, const Kinematics& a0, const Kinematics& t0, const Kinematics& a1,
                  const Kinematics& t1) {
    switch (f.kind) {
        case Feature::distance_trend:
            return trend(distance(a1.position, t1.position) - distance(a0.position, t0.position), f.threshold);
        case Feature::bearing_trend: {
            const double change =
                rad_to_deg(wrap_pi(bearing_rad(a1.position, t1.position) - bearing_rad(a0.position, t0.position)));
            return trend(change, f.threshold);
        }
        case Feature::actor_faces_target:
            return off_bow_deg(a1, t1.position) <= f.threshold ? 1 : 0;
        case Feature::target_faces_actor:
            return off_bow_deg(t1, a1.position) <= f.threshold ? 1 : 0;
        case Feature::headings_alike:
            return std::abs(rad_to_deg(wrap_pi(a1.heading_rad - t1.heading_rad))) <= f.threshold ? 1 : 0;
        case Feature::relative_speed:
            return trend(a1.speed_mps - t1.speed_mps, f.threshold);
        case Feature::target_aspect: {
            // Relative bearing of the actor from the target's bow: 0 ahead, 1 starboard, 2 astern, 3 port.
            const double rel = rad_to_deg(wrap_two_pi(bearing_rad(t1.position, a1.position) - t1.heading_rad));
            if (rel < 45.0 || rel >= 315.0) return 0;
            if (rel < 135.0) return 1;
            if (rel < 225.0) return 2;
            return 3;
        }
        case Feature::closest_approach: {
            // Relative motion of the actor seen from the target; CPA = the distance at the closest point.
            const Vec2 r = a1.position - t1.position;
            const Vec2 v =
                heading_vector(a1.heading_rad) * a1.speed_mps - heading_vector(t1.heading_rad) * t1.speed_mps;
            const double vv = dot(v, v);
            const double tcpa = vv > 1e-9 ? -dot(r, v) / vv : 0.0;
            if (tcpa <= 0.0) return 2;  // opening, or no relative motion
            const double cpa = norm(r + v * tcpa);
            if (cpa < f.threshold) return 0;
            if (cpa < 10.0 * f.threshold) return 1;
            return 2;
        }
    }
    return 0;
}

int symbolize(std::span<const FeatureSpec> features, const Kinematics& a0, const Kinematics& t0, const Kinematics& a1,
              const Kinematics& t1) {
    int symbol = 0;
    for (const FeatureSpec& f : features) symbol = symbol * alphabet_size(f.kind) + feature_value(f, a0, t0, a1, t1);
    return symbol;
}

}  // namespace navint::kernels
