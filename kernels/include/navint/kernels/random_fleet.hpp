#pragma once
// Synthetic traffic for the benchmarks and the parity tests of the recognition cores: ships placed
// at random in a square, moving on straight lines with small random turns and speed changes, one
// call per symbol step.
// Deterministic for a seed (SplitMix64).

#include "navint/common/random.hpp"
#include "navint/kernels/pair_math.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

namespace navint::kernels {

class RandomFleet {
public:
    RandomFleet(std::size_t ships, double side_m, std::uint64_t seed) : rng_(seed), ships_(ships) {
        for (auto& s : ships_) {
            s.x = rng_.uniform(0.0, side_m);
            s.y = rng_.uniform(0.0, side_m);
            heading_.push_back(rng_.uniform(0.0, 2.0 * std::numbers::pi));
            s.speed = rng_.uniform(0.0, 9.0);
        }
        orient();
    }
    std::span<const pair_math::Ship> ships() const { return ships_; }
    /// Every ship turns by up to ±`turn_rad`, changes its speed by up to ±`dv_mps` (within 0–9 m/s)
    /// and moves on for `dt_s`.
    void advance(double dt_s, double turn_rad = 0.2, double dv_mps = 0.5) {
        for (std::size_t i = 0; i < ships_.size(); ++i) {
            heading_[i] += rng_.uniform(-turn_rad, turn_rad);
            ships_[i].speed = std::clamp(ships_[i].speed + rng_.uniform(-dv_mps, dv_mps), 0.0, 9.0);
            ships_[i].x += ships_[i].hx * ships_[i].speed * dt_s;
            ships_[i].y += ships_[i].hy * ships_[i].speed * dt_s;
        }
        orient();
    }

private:
    void orient() {
        for (std::size_t i = 0; i < ships_.size(); ++i) {
            ships_[i].hx = std::sin(heading_[i]);
            ships_[i].hy = std::cos(heading_[i]);
        }
    }
    SplitMix64 rng_;
    std::vector<pair_math::Ship> ships_;
    std::vector<double> heading_;
};

}  // namespace navint::kernels
