#pragma once
// What `navint eval ais` judges the recognizer against: close passes found in AIS tracks and the
// geometric truth of an encounter (ais_eval.cpp says how each is defined).

#include "navint/common/ais.hpp"
#include "navint/common/intention.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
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

/// Per ordered pair (actor, target), what the recognizer called at its symbol steps: (time s, intention),
/// times from the start of the replay, in order.
using PairCalls = std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::pair<double, Intention>>>;

/// One direction of a close pass: the geometric truth of what the actor does to the target, and the
/// intention the recognizer called most often at the symbol steps of the minute before the CPA.
struct JudgedDirection {
    std::uint32_t actor = 0, target = 0;
    std::optional<Intention> truth;
    std::optional<Intention> recognized;
};
struct JudgedPass {
    ClosePass pass;
    JudgedDirection a_to_b, b_to_a;
};
struct EncounterJudgement {
    std::vector<JudgedPass> passes;
    int judged = 0;                                               // directions with a geometric truth
    int agreed = 0;                                               // of those, the recognizer called the truth
    std::map<std::string, std::map<std::string, int>> confusion;  // truth → recognized → count
    double agreement_percent() const { return judged > 0 ? 100.0 * agreed / judged : 0.0; }
};

/// Every close pass in the replay's first `duration_s` (the replay starts at `start_s`, recording
/// time), each direction's geometric truth and the recognizer's call from `calls`.
EncounterJudgement judge_encounters(const ais::Tracks& tracks, double start_s, double duration_s,
                                    const PairCalls& calls);

const char* name_of(std::optional<Intention> intention);  // "none" when absent

}  // namespace navint::tools
