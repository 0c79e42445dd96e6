#pragma once
// The model set as the batched cores read it (CPU and CUDA): float32, every model padded to the
// largest state count (padded states have π = 0, so they never carry probability), emissions
// transposed symbol-major so a step reads one contiguous row of S values per model, and the
// selection as one function both compile. Private to kernels/.

#include "navint/common/model.hpp"
#include "navint/kernels/pair_math.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

namespace navint::kernels {

/// What the selection needs, plain data (copied to the device as a kernel argument).
struct SelectParams {
    int models = 0;
    int min_symbols = 1;
    float threshold = 0.0F;             // mean log-likelihood per symbol
    std::uint32_t background_mask = 0;  // bit m: model m is the background ("none")
    int window = 0;                     // window mode: W; forgetting mode: 0
    double lambda = 1.0;                // forgetting factor
};

struct Selected {
    int model = -1;
    float confidence = 0.0F;
    float log_likelihood_per_symbol = 0.0F;
};

/// The weight of a pair's score, Σ of the per-symbol weights it holds: min(count, W) in window
/// mode, Σ_{i<count} λ^i = (1 − λ^count)/(1 − λ) with forgetting (count once λ = 1). `table` holds
/// the forgetting weights for counts below `table_size` (the last entry: the limit).
NAVINT_HD double score_weight(int count, const SelectParams& s, const double* table, int table_size) {
    if (s.window > 0) return count < s.window ? count : s.window;
    if (s.lambda >= 1.0) return count;
    return table[count < table_size ? count : table_size - 1];
}

/// The float twin of select() in recognizer.hpp: `score[m · stride]` is model m's score, `weight`
/// the score's weight (score_weight).
NAVINT_HD Selected select_scores(const float* score, std::size_t stride, int count, double weight,
                                 const SelectParams& s) {
    Selected r;
    if (count < s.min_symbols || s.models == 0) return r;
    int best = 0;
    float best_score = score[0];
    for (int m = 1; m < s.models; ++m) {
        const float v = score[static_cast<std::size_t>(m) * stride];
        if (v > best_score) {
            best = m;
            best_score = v;
        }
    }
    if (!(best_score - best_score == 0.0F)) return r;  // not finite
    const float per_symbol = static_cast<float>(static_cast<double>(best_score) / weight);
    r.log_likelihood_per_symbol = per_symbol;
    if (per_symbol < s.threshold) return r;
    if ((s.background_mask >> best) & 1U) return r;  // "none" is the most likely
    float denominator = 0.0F;
    for (int m = 0; m < s.models; ++m) {
        const float d = score[static_cast<std::size_t>(m) * stride] - best_score;
        if (d > -88.0F) denominator += expf(d);  // below, e^d underflows float: it adds nothing
    }
    r.model = best;
    r.confidence = 1.0F / denominator;
    return r;
}

/// The forgetting filter's switching margin: no score below the best minus `margin` (margin ≤ 0:
/// none). The same arithmetic in every core (serial in double, CPU and CUDA in float).
template <class T>
NAVINT_HD void clamp_to_leader(T* score, std::size_t stride, int models, T margin) {
    if (!(margin > T(0))) return;
    T best = score[0];
    for (int m = 1; m < models; ++m)
        best = score[static_cast<std::size_t>(m) * stride] > best ? score[static_cast<std::size_t>(m) * stride] : best;
    const T floor = best - margin;
    for (int m = 0; m < models; ++m) {
        T& v = score[static_cast<std::size_t>(m) * stride];
        if (v < floor) v = floor;
    }
}

/// cos(filter.manoeuvre_turn_deg): what pair_math::manoeuvred compares a turn with.
inline double manoeuvre_cos_turn(const FilterConfig& filter) {
    return std::cos(filter.manoeuvre_turn_deg * std::numbers::pi / 180.0);
}

/// Which ships manoeuvred at one step, for FilterConfig's manoeuvre margin: turned[i] = 1 where ship
/// i manoeuvred since the step before (pair_math::manoeuvred). Per ship, on the host, by every core
/// alike. (The margin binds at every such step, not only at a turn's onset: a boat that turns and
/// accelerates for several steps shows ambiguous evidence meanwhile, and a lead built on it held
/// the blockade's boats back as much as the loitering's had: README, "Plans".)
inline void manoeuvres(std::span<const pair_math::Ship> before, std::span<const pair_math::Ship> now, double cos_turn,
                       double speed_change_mps, std::uint8_t* turned) {
    for (std::size_t i = 0; i < now.size(); ++i)
        turned[i] = pair_math::manoeuvred(before[i], now[i], cos_turn, speed_change_mps) ? 1 : 0;
}

/// Whether a pair is close enough to be recognized (max_range_m ≤ 0: any range).
NAVINT_HD bool in_range(const pair_math::Ship& actor, const pair_math::Ship& target, double max_range_m) {
    return max_range_m <= 0.0 || pair_math::length(target.x - actor.x, target.y - actor.y) <= max_range_m;
}

struct PackedModels {
    int models = 0;
    int states = 0;   // the largest state count, or the requested padding
    int symbols = 0;  // alphabet size
    bool window = false;
    int window_symbols = 1;
    float forgetting = 1.0F;
    float switch_margin = 0.0F;
    float manoeuvre_margin = 0.0F;     // 0: none
    double manoeuvre_cos_turn = -1.0;  // cos(manoeuvre_turn_deg)
    double manoeuvre_speed_mps = 0.0;
    int manoeuvre_min_symbols = 0;  // a pair's symbols before the step for the manoeuvre margin to bind
    double max_range_m = 0.0;
    double min_actor_speed_mps = 0.0;
    std::vector<float> pi;  // models × states
    std::vector<float> a;   // models × states × states, a[(m·S + i)·S + j] = P(j | i)
    std::vector<float> bt;  // models × symbols × states, bt[(m·K + k)·S + j] = P(k | j)
    std::vector<pair_math::FeatureParams> features;
    SelectParams select;
    // Forgetting: score_weight's table, up to the count past which λ^count < 1e-9 (the last entry
    // then stands for every longer history).
    std::vector<double> weights;
};

/// Packs the model set; `padded_states`, when larger than every model's state count, is the state
/// stride instead (the extra states zero), for SIMD-width rows.
PackedModels pack(const ModelSet& models, int padded_states = 0);

}  // namespace navint::kernels
