#pragma once
// Observation symbols of an ordered pair (actor → target): the evidence variables of the model
// file's feature set, computed from both ships' states at the previous and the current symbol step,
// combined into one symbol (mixed radix, first feature most significant). The arithmetic is in
// pair_math.hpp, shared with the CUDA kernel.

#include "navint/common/geometry.hpp"
#include "navint/common/model.hpp"
#include "navint/kernels/pair_math.hpp"

#include <optional>
#include <span>
#include <vector>

namespace navint::kernels {

struct Kinematics {
    Vec2 position;
    double heading_rad = 0.0;
    double speed_mps = 0.0;
    double velocity_sigma_mps = 0.0;  // a track's velocity error per axis (0: exact, the simulator's)
};

/// A ship's state as the pair computations read it (its heading vector computed once).
pair_math::Ship to_ship(const Kinematics& k);

/// The feature set as the pair computations read it (thresholds' trigonometry precomputed).
/// Throws std::invalid_argument beyond pair_math::kMaxFeatures features.
std::vector<pair_math::FeatureParams> feature_params(std::span<const FeatureSpec> features);

/// The value of one feature (0 .. alphabet_size - 1).
int feature_value(const FeatureSpec& feature, const Kinematics& actor_before, const Kinematics& target_before,
                  const Kinematics& actor_now, const Kinematics& target_now);

/// For people reading a trace (`navint eval trace`): the distance between the ships at their
/// closest point of approach if both hold their present course and speed, or nullopt where they are
/// opening or have no relative motion: pair_math::closest_approach_m, which the closest_approach
/// evidence variable thresholds (Symbolizer.ClosestApproachInMetres… checks that they agree).
std::optional<double> closest_approach_m(const Kinematics& actor, const Kinematics& target);

/// The symbol of the pair over one symbol step.
int symbolize(std::span<const FeatureSpec> features, const Kinematics& actor_before, const Kinematics& target_before,
              const Kinematics& actor_now, const Kinematics& target_now);

}  // namespace navint::kernels
