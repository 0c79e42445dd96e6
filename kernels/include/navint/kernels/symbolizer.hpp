#pragma once
// Observation symbols of an ordered pair (actor → target): the evidence variables of the model
// file's feature set, computed from both ships' states at the previous and the current symbol step,
// combined into one symbol (mixed radix, first feature most significant).

#include "navint/common/geometry.hpp"
#include "navint/common/model.hpp"

#include <span>

namespace navint::kernels {

struct Kinematics {
    Vec2 position;
    double heading_rad = 0.0;
    double speed_mps = 0.0;
};

/// The value of one feature (0 .. alphabet_size - 1).
int feature_value(const FeatureSpec& feature, const Kinematics& actor_before, const Kinematics& target_before,
                  const Kinematics& actor_now, const Kinematics& target_now);

/// The symbol of the pair over one symbol step.
int symbolize(std::span<const FeatureSpec> features, const Kinematics& actor_before, const Kinematics& target_before,
              const Kinematics& actor_now, const Kinematics& target_now);

}  // namespace navint::kernels
