#pragma once
// What `navint eval ais` judges the recognizer against: close passes found in AIS tracks and the
// geometric truth of an encounter (ais_eval.cpp says how each is defined).

#include "navint/common/ais.hpp"
#include "navint/common/intention.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace navint::tools {

/// Two vessels under way within 0.25 nm: their closest point of approach.
struct ClosePass {
    std::uint32_t a = 0, b = 0;  // a < b
    double time_s = 0.0;         // of the CPA, from `start_s`
    double distance_m = 0.0;
    ais::Sample state_a, state_b;  // at the CPA
};

/// Every close pass between `start_s` and `end_s` (recording time), tracks sampled every second.
std::vector<ClosePass> find_close_passes(const ais::Tracks& tracks, double start_s, double end_s);

/// What A does to B at their CPA (states `a`, `b`), judged from courses and speeds, with where both
/// were a minute before (and B's heading then): pass, overtake, follow, or nothing to say.
std::optional<Intention> geometric_truth(const ais::Sample& a, const ais::Sample& b, Vec2 a_before, Vec2 b_before,
                                         double b_heading_before);

}  // namespace navint::tools
