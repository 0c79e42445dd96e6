#include "navint/kernels/symbolizer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace navint::kernels {

static_assert(pair_math::distance_trend == static_cast<int>(Feature::distance_trend));
static_assert(pair_math::bearing_trend == static_cast<int>(Feature::bearing_trend));
static_assert(pair_math::actor_faces_target == static_cast<int>(Feature::actor_faces_target));
static_assert(pair_math::target_faces_actor == static_cast<int>(Feature::target_faces_actor));
static_assert(pair_math::headings_alike == static_cast<int>(Feature::headings_alike));
static_assert(pair_math::relative_speed == static_cast<int>(Feature::relative_speed));
static_assert(pair_math::target_aspect == static_cast<int>(Feature::target_aspect));
static_assert(pair_math::closest_approach == static_cast<int>(Feature::closest_approach));
static_assert(pair_math::actor_speed_trend == static_cast<int>(Feature::actor_speed_trend));
static_assert(pair_math::range_rate == static_cast<int>(Feature::range_rate));
static_assert(pair_math::bearing_rate == static_cast<int>(Feature::bearing_rate));

pair_math::Ship to_ship(const Kinematics& k) {
    return {k.position.x_m,          k.position.y_m, std::sin(k.heading_rad),
            std::cos(k.heading_rad), k.speed_mps,    k.velocity_sigma_mps};
}

std::vector<pair_math::FeatureParams> feature_params(std::span<const FeatureSpec> features) {
    if (features.size() > static_cast<std::size_t>(pair_math::kMaxFeatures)) {
        throw std::invalid_argument("at most " + std::to_string(pair_math::kMaxFeatures) + " features, got " +
                                    std::to_string(features.size()));
    }
    std::vector<pair_math::FeatureParams> out;
    for (const FeatureSpec& f : features) {
        pair_math::FeatureParams p;
        p.code = static_cast<int>(f.kind);
        p.radix = alphabet_size(f.kind);
        p.threshold = f.threshold;
        p.cos_threshold = std::cos(deg_to_rad(f.threshold));
        p.tan_threshold = std::tan(deg_to_rad(std::min(f.threshold, 89.999)));
        p.sin_threshold = std::sin(deg_to_rad(std::min(f.threshold, 180.0)));
        p.rad_threshold = deg_to_rad(f.threshold);
        p.margin = f.margin_sigmas;
        out.push_back(p);
    }
    return out;
}

int feature_value(const FeatureSpec& f, const Kinematics& a0, const Kinematics& t0, const Kinematics& a1,
                  const Kinematics& t1) {
    const auto p = feature_params(std::span(&f, 1));
    return pair_math::feature_value(p[0], to_ship(a0), to_ship(t0), to_ship(a1), to_ship(t1));
}

std::optional<double> closest_approach_m(const Kinematics& actor, const Kinematics& target) {
    const Vec2 r = target.position - actor.position;  // the line of sight, actor → target
    const double cpa = pair_math::closest_approach_m(r.x_m, r.y_m, to_ship(actor), to_ship(target));
    if (cpa < 0.0) return std::nullopt;
    return cpa;
}

int symbolize(std::span<const FeatureSpec> features, const Kinematics& a0, const Kinematics& t0, const Kinematics& a1,
              const Kinematics& t1) {
    const auto p = feature_params(features);
    return pair_math::symbol(p.data(), static_cast<int>(p.size()), to_ship(a0), to_ship(t0), to_ship(a1), to_ship(t1));
}

}  // namespace navint::kernels
