#pragma once
// The evidence variables of one ordered pair (actor → target), in vector arithmetic only: no
// trigonometry per pair (each ship's heading vector is computed once per frame), float64 throughout.
// This header is the single definition every backend uses: the serial baseline and the CPU
// implementation include it from C++, the CUDA kernel from CUDA C++, so all of them give the same
// symbol for the same states (parity tests compare the symbols exactly).
//
// Angle thresholds are compared through their cosine or tangent, precomputed per feature.

#include <cmath>

#if defined(__CUDACC__)
#define NAVINT_HD __host__ __device__ __forceinline__
#elif defined(__GNUC__)
#define NAVINT_HD inline __attribute__((always_inline))
#else
#define NAVINT_HD inline
#endif

namespace navint::kernels::pair_math {

/// One ship at one symbol step, as the pair computations read it.
struct Ship {
    double x = 0.0;      // m east
    double y = 0.0;      // m north
    double hx = 0.0;     // unit heading vector: sin(heading)
    double hy = 1.0;     //                      cos(heading)
    double speed = 0.0;  // m/s
    double vs = 0.0;     // the velocity's σ per axis, m/s (a track's uncertainty; 0: exact)
};

/// Feature codes, in the order of navint::Feature.
enum Code : int {
    distance_trend = 0,
    bearing_trend = 1,
    actor_faces_target = 2,
    target_faces_actor = 3,
    headings_alike = 4,
    relative_speed = 5,
    target_aspect = 6,
    closest_approach = 7,
    actor_speed_trend = 8,
    range_rate = 9,
    bearing_rate = 10,
};

/// One feature as the kernels use it: its code, alphabet size, threshold (metres, m/s or degrees as
/// the feature's own) and the threshold's precomputed trigonometry.
struct FeatureParams {
    int code = 0;
    int radix = 1;
    double threshold = 0.0;
    double cos_threshold = 1.0;  // angle features: cos(threshold)
    double tan_threshold = 0.0;  // bearing trend: tan(threshold), threshold < 90°
    double sin_threshold = 0.0;  // angle features: sin(threshold)
    double rad_threshold = 0.0;  // bearing rate: threshold in rad/s
    double margin = 0.0;         // σ of the tracks' uncertainty added to the threshold (FeatureSpec::margin_sigmas)
};

inline constexpr int kMaxFeatures = 12;

/// Whether a ship manoeuvred between two symbol steps: turned through more than the angle whose
/// cosine is `cos_turn`, or changed speed by more than `speed_change_mps`.
NAVINT_HD bool manoeuvred(const Ship& before, const Ship& now, double cos_turn, double speed_change_mps) {
    const double dv = now.speed - before.speed;
    return before.hx * now.hx + before.hy * now.hy < cos_turn || dv > speed_change_mps || -dv > speed_change_mps;
}

/// 0: increasing, 1: decreasing, 2: constant.
NAVINT_HD int trend(double delta, double threshold) {
    if (delta > threshold) return 0;
    if (delta < -threshold) return 1;
    return 2;
}

NAVINT_HD double length(double x, double y) { return sqrt(x * x + y * y); }

/// What the features of one pair share, computed once: the lines of sight before and now and their
/// lengths.
struct PairGeometry {
    double r0x, r0y, r1x, r1y;  // target − actor, before and now
    double d0, d1;              // their lengths
};

NAVINT_HD PairGeometry geometry(const Ship& a0, const Ship& t0, const Ship& a1, const Ship& t1) {
    PairGeometry g;
    g.r0x = t0.x - a0.x;
    g.r0y = t0.y - a0.y;
    g.r1x = t1.x - a1.x;
    g.r1y = t1.y - a1.y;
    g.d0 = length(g.r0x, g.r0y);
    g.d1 = length(g.r1x, g.r1y);
    return g;
}

/// The distance at the closest point of approach if both ships hold course and speed, from the line
/// of sight (r1x, r1y) = target − actor now: the relative motion of the actor seen from the target.
/// Negative when they are opening or not moving relative to each other (no closest point ahead).
NAVINT_HD double closest_approach_m(double r1x, double r1y, const Ship& a1, const Ship& t1) {
    const double rx = -r1x, ry = -r1y;
    const double vx = a1.hx * a1.speed - t1.hx * t1.speed;
    const double vy = a1.hy * a1.speed - t1.hy * t1.speed;
    const double vv = vx * vx + vy * vy;
    const double tcpa = vv > 1e-9 ? -(rx * vx + ry * vy) / vv : 0.0;
    if (tcpa <= 0.0) return -1.0;
    return length(rx + vx * tcpa, ry + vy * tcpa);
}

/// Whether the line of sight (rx, ry) of length d lies within the cone of half-angle θ (cos_t, sin_t)
/// around a ship's heading, widened by the ship's course uncertainty δ = atan(kσ/speed). With
/// cos(θ + δ) = (cos θ·speed − kσ·sin θ) / √(speed² + k²σ²), the test needs no division (a float64
/// division is a subroutine on the card, and its registers spill) and holds at a standstill (δ = 90°).
NAVINT_HD bool within_cone(double hx, double hy, double rx, double ry, double d, double cos_t, double sin_t,
                           double speed, double k_vs) {
    const double along = hx * rx + hy * ry;
    if (k_vs <= 0.0) return along >= cos_t * d;
    return along * sqrt(speed * speed + k_vs * k_vs) >= (cos_t * speed - k_vs * sin_t) * d;
}

NAVINT_HD int feature_value(const FeatureParams& f, const PairGeometry& g, const Ship& a1, const Ship& t1) {
    switch (f.code) {
        case distance_trend:
            return trend(g.d1 - g.d0, f.threshold);
        case bearing_trend: {
            // The bearing actor→target turns clockwise (increases) when the line of sight rotates
            // clockwise: s = -cross(r0, r1) > 0. |Δ| > threshold ⇔ |s| > tan(threshold)·c for c > 0;
            // for c ≤ 0 the turn is 90° or more, beyond any threshold.
            const double s = -(g.r0x * g.r1y - g.r0y * g.r1x);
            const double c = g.r0x * g.r1x + g.r0y * g.r1y;
            if (c <= 0.0) return s >= 0.0 ? 0 : 1;
            if (s > f.tan_threshold * c) return 0;
            if (s < -f.tan_threshold * c) return 1;
            return 2;
        }
        case actor_faces_target:  // the target within the cone around the actor's heading
            return within_cone(a1.hx, a1.hy, g.r1x, g.r1y, g.d1, f.cos_threshold, f.sin_threshold, a1.speed,
                               f.margin * a1.vs)
                       ? 1
                       : 0;
        case target_faces_actor:  // the actor within the cone around the target's heading
            return within_cone(t1.hx, t1.hy, -g.r1x, -g.r1y, g.d1, f.cos_threshold, f.sin_threshold, t1.speed,
                               f.margin * t1.vs)
                       ? 1
                       : 0;
        case headings_alike:
            return a1.hx * t1.hx + a1.hy * t1.hy >= f.cos_threshold ? 1 : 0;
        case relative_speed:
            return trend(a1.speed - t1.speed, f.threshold);
        case target_aspect: {
            // The actor in the target's frame: ahead along its heading, to starboard across it.
            const double dx = -g.r1x, dy = -g.r1y;
            const double ahead = dx * t1.hx + dy * t1.hy;
            const double starboard = dx * t1.hy - dy * t1.hx;
            const double across = starboard < 0.0 ? -starboard : starboard;
            if (ahead > across) return 0;   // within 45° of the bow
            if (-ahead > across) return 2;  // within 45° of the stern
            return starboard > 0.0 ? 1 : 3;
        }
        case closest_approach: {
            const double cpa = closest_approach_m(g.r1x, g.r1y, a1, t1);
            if (cpa < 0.0) return 2;  // opening, or no relative motion
            if (cpa < f.threshold) return 0;
            if (cpa < 10.0 * f.threshold) return 1;
            return 2;
        }
        case range_rate: {
            // ṙ = r·(v_t − v_a)/|r|, steady within the threshold plus the relative velocity's error:
            // compared as r·v against the margin times |r| (no division).
            const double vx = t1.hx * t1.speed - a1.hx * a1.speed, vy = t1.hy * t1.speed - a1.hy * a1.speed;
            const double margin = f.threshold + f.margin * sqrt(a1.vs * a1.vs + t1.vs * t1.vs);
            return trend(g.r1x * vx + g.r1y * vy, margin * g.d1);
        }
        case bearing_rate: {
            // dθ/dt = (r_y v_x − r_x v_y)/|r|² (nautical: clockwise, drawing right, positive), steady
            // within the threshold plus what the relative velocity's error makes across the line of
            // sight (kσ/|r|): compared as the cross product against the margin times |r|².
            const double vx = t1.hx * t1.speed - a1.hx * a1.speed, vy = t1.hy * t1.speed - a1.hy * a1.speed;
            const double margin_d2 =
                f.rad_threshold * g.d1 * g.d1 + f.margin * sqrt(a1.vs * a1.vs + t1.vs * t1.vs) * g.d1;
            return trend(g.r1y * vx - g.r1x * vy, margin_d2);
        }
        default:  // actor_speed_trend: the actor's own, below
            return 0;
    }
}

/// The one feature of the actor alone, from its speed before and now. Not in PairGeometry: a value
/// held there across the loop over features costs the CUDA step two registers, and its shipped
/// kernel, held to 64, spilled 28 bytes instead of 12 (`ptxas -v`, 2026-12-24); so does a case of
/// the switch above, which keeps the actor's speed before live across the loop. Read where it is
/// used, it is one more load.
NAVINT_HD int actor_speed_trend_value(const FeatureParams& f, const Ship& a0, const Ship& a1) {
    return trend(a1.speed - a0.speed, f.threshold + f.margin * a1.vs);
}

NAVINT_HD int feature_value(const FeatureParams& f, const Ship& a0, const Ship& t0, const Ship& a1, const Ship& t1) {
    if (f.code == actor_speed_trend) return actor_speed_trend_value(f, a0, a1);
    return feature_value(f, geometry(a0, t0, a1, t1), a1, t1);
}

/// The symbol of the pair over one symbol step (mixed radix, first feature most significant).
NAVINT_HD int symbol(const FeatureParams* features, int count, const Ship& a0, const Ship& t0, const Ship& a1,
                     const Ship& t1) {
    const PairGeometry g = geometry(a0, t0, a1, t1);
    int s = 0;
    for (int i = 0; i < count; ++i) {
        const FeatureParams& f = features[i];
        s = s * f.radix +
            (f.code == actor_speed_trend ? actor_speed_trend_value(f, a0, a1) : feature_value(f, g, a1, t1));
    }
    return s;
}

}  // namespace navint::kernels::pair_math
