// The CPU core's hot loop (cpu_core.cpp includes it twice: once for baseline x86-64, once inside
// `#pragma GCC target("arch=x86-64-v3")`, each in a namespace of its own; NAVINT_CPU_F16C says
// which). No #include here: cpu_core.cpp has them all, outside either region.

/// A pair's α for one model, SP values, from its held half-precision bits to float and back: F16C's
/// whole-vector conversions in the x86-64-v3 build, half_state.hpp's in the baseline one (the same
/// bits: both round to nearest even). A window's α (float, on the stack) passes through.
template <int SP>
[[gnu::always_inline]] inline void load_states(const StateValue* in, float* out) {
#if NAVINT_CPU_F16C
    if constexpr (SP == 4) {
        _mm_storeu_ps(out, _mm_cvtph_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(in))));
    } else {
        for (int j = 0; j < SP; j += 8)
            _mm256_storeu_ps(out + j, _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(in + j))));
    }
#else
    for (int j = 0; j < SP; ++j) out[j] = half_value(in[j]);
#endif
}
template <int SP>
[[gnu::always_inline]] inline void load_states(const float* in, float* out) {
    for (int j = 0; j < SP; ++j) out[j] = in[j];
}
template <int SP>
[[gnu::always_inline]] inline void store_states(const float* in, StateValue* out) {
#if NAVINT_CPU_F16C
    constexpr int kNearest = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;
    if constexpr (SP == 4) {
        _mm_storel_epi64(reinterpret_cast<__m128i*>(out), _mm_cvtps_ph(_mm_loadu_ps(in), kNearest));
    } else {
        for (int j = 0; j < SP; j += 8)
            _mm_storeu_si128(reinterpret_cast<__m128i*>(out + j), _mm256_cvtps_ph(_mm256_loadu_ps(in + j), kNearest));
    }
#else
    for (int j = 0; j < SP; ++j) out[j] = half_bits(in[j]);
#endif
}
template <int SP>
[[gnu::always_inline]] inline void store_states(const float* in, float* out) {
    for (int j = 0; j < SP; ++j) out[j] = in[j];
}

/// α ← normalise((α A or π) ∘ B[:, s]); returns the normaliser. A: float (a window's α, on the
/// stack) or StateValue (the filter's, held between steps).
template <int SP, typename A>
[[gnu::always_inline]] inline float advance(const float* __restrict pi, const float* __restrict a,
                                            const float* __restrict b, A* __restrict alpha, bool first) {
    float next[SP];
    if (first) {
        for (int j = 0; j < SP; ++j) next[j] = pi[j] * b[j];
    } else {
        float held[SP];
        load_states<SP>(alpha, held);
        for (int j = 0; j < SP; ++j) next[j] = 0.0F;
        for (int i = 0; i < SP; ++i) {
            for (int j = 0; j < SP; ++j) next[j] = std::fma(held[i], a[i * SP + j], next[j]);  // as the CUDA core
        }
        for (int j = 0; j < SP; ++j) next[j] *= b[j];
    }
    float c = 0.0F;
    for (int j = 0; j < SP; ++j) c += next[j];
    const float inv = 1.0F / c;
    for (int j = 0; j < SP; ++j) next[j] *= inv;
    store_states<SP>(next, alpha);
    return c;
}

template <int SP>
void step_range(const StepView& v, std::size_t begin, std::size_t end, std::vector<RecognizedPair>& out) {
    const PackedModels& p = *v.p;
    const int models = p.models;
    const auto nm = static_cast<std::size_t>(models);
    const int window = p.window ? p.window_symbols : 0;
    float c[32];
    // The held row and the target of `begin`, then stepped along (no division per pair).
    const std::size_t per_row = v.agents - 1;
    std::size_t row = begin / per_row, k = begin % per_row;
    for (std::size_t pair = begin; pair < end; ++pair, ++k) {  // `pair`: the local index
        if (k == per_row) {                                    // the next held row
            ++row;
            k = 0;
        }
        const std::size_t ai = v.rows[row];
        const std::size_t ti = k >= ai ? k + 1 : k;
        const pair_math::Ship& a = v.now[ai];
        const pair_math::Ship& t = v.now[ti];
        float* score = v.score + pair * nm;
        int& n = v.count[pair];
        int symbol = -1;
        // A pair whose history does not change keeps the result selected from it (a pair that
        // never had one has none, unless the model set recognizes from zero symbols).
        const bool settled = n > 0 || p.select.min_symbols > 0;
        if (!in_range(a, t, p.max_range_m)) {
            if (n == 0 && settled) {  // nothing to forget
                v.symbol[pair] = -1;
                continue;
            }
            std::fill_n(score, nm, 0.0F);  // forget: the next step starts from π
            n = 0;
        } else if (a.speed < p.min_actor_speed_mps || (!v.observe.empty() && v.observe[ai * per_row + k] == 0) ||
                   (v.actors != nullptr && v.actors[ai] == 0)) {
            if (settled) {  // not observed: the history stands
                v.symbol[pair] = -1;
                if (v.results[pair].model >= 0) out.push_back(recognized(v.results[pair]));
                continue;
            }
        } else {
            symbol = pair_math::symbol(p.features.data(), static_cast<int>(p.features.size()), v.before[ai],
                                       v.before[ti], a, t);
            const auto s = static_cast<std::size_t>(symbol);
            if (window > 0) {
                std::uint16_t* ring = v.ring + pair * static_cast<std::size_t>(window);
                ring[n % window] = static_cast<std::uint16_t>(symbol);
                ++n;
                const int length = std::min(n, window);
                for (std::size_t m = 0; m < nm; ++m) {
                    alignas(32) float alpha[SP];
                    float ll = 0.0F;
                    for (int i = 0; i < length; ++i) {
                        const auto si = static_cast<std::size_t>(ring[(n - length + i) % window]);
                        ll += std::log(advance<SP>(p.pi.data() + m * SP, p.a.data() + m * SP * SP,
                                                   v.emission + (si * nm + m) * SP, alpha, i == 0));
                    }
                    score[m] = ll;
                }
            } else {
                const bool first = n == 0;
                StateValue* alpha = v.alpha + pair * nm * SP;
                for (std::size_t m = 0; m < nm; ++m) {
                    c[m] = advance<SP>(p.pi.data() + m * SP, p.a.data() + m * SP * SP, v.emission + (s * nm + m) * SP,
                                       alpha + m * SP, first);
                }
                for (std::size_t m = 0; m < nm; ++m)
                    score[m] = (first ? 0.0F : p.forgetting * score[m]) + std::log(c[m]);
                const bool manoeuvred = v.turned != nullptr && v.turned[ai] != 0 && n >= p.manoeuvre_min_symbols;
                clamp_to_leader(score, 1, p.models, manoeuvred ? p.manoeuvre_margin : p.switch_margin);
                ++n;
            }
        }
        v.symbol[pair] = symbol;
        const double weight = score_weight(n, p.select, p.weights.data(), static_cast<int>(p.weights.size()));
        const Selected r = select_scores(score, 1, n, weight, p.select);
        v.results[pair] = {v.results[pair].pair, r.model, r.confidence, r.log_likelihood_per_symbol};
        if (r.model >= 0) out.push_back(recognized(v.results[pair]));
    }
}
