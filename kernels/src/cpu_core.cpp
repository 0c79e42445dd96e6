// The batched CPU implementation: float32; each pair's filter state of every model contiguous, the
// states padded to a multiple of 4 (zeros) so that a forward step is whole SIMD vectors; every
// pair × model of a step in one pass, the pairs split into contiguous chunks, a few per core, taken
// in turn (OpenMP, dynamic).
// The hot loop is compiled twice (AVX2+FMA and baseline x86-64) and chosen at run time.

#include "cores.hpp"
#include "packed_models.hpp"

#include <omp.h>

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

namespace navint::kernels {

namespace {

// The process's setting, not OpenMP's: omp_set_num_threads() sets the calling thread's count only,
// and the services step on a worker thread of their own (which would use one thread per core).
std::atomic<int> g_cpu_threads{0};  // 0: one per core

/// MemAvailable from /proc/meminfo, bytes (0 where it cannot be read).
double available_memory_bytes() {
    std::ifstream meminfo("/proc/meminfo");
    for (std::string line; std::getline(meminfo, line);) {
        if (line.rfind("MemAvailable:", 0) == 0) return std::stod(line.substr(13)) * 1024.0;  // kB
    }
    return 0.0;
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define NAVINT_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define NAVINT_CLONES
#endif

/// The state stride of the hot loop: 4, 8 or 16 (one, two or four SIMD rows).
int padded_states(const ModelSet& m) {
    int states = 0;
    for (const auto& h : m.models) states = std::max(states, h.states);
    return states <= 4 ? 4 : states <= 8 ? 8 : 16;
}

/// What one chunk of pairs needs, read-only during a step.
struct StepView {
    const PackedModels* p;  // states padded to the template's SP
    const float* emission;  // symbols × models × SP: a symbol's rows side by side (p->bt is models × symbols × SP)
    std::size_t agents;
    std::span<const pair_math::Ship> before, now;
    std::span<const std::uint8_t> observe;
    const std::uint8_t* actors;  // per agent (nullptr: all observed)
    float* alpha;                // pairs × models × SP
    float* score;                // pairs × models
    int* count;                  // pairs
    std::uint16_t* ring;         // pairs × W
    int* symbol;                 // pairs
    PairIntent* results;         // pairs
};

/// α ← normalise((α A or π) ∘ B[:, s]); returns the normaliser.
template <int SP>
inline float advance(const float* __restrict pi, const float* __restrict a, const float* __restrict b,
                     float* __restrict alpha, bool first) {
    float next[SP];
    if (first) {
        for (int j = 0; j < SP; ++j) next[j] = pi[j] * b[j];
    } else {
        for (int j = 0; j < SP; ++j) next[j] = 0.0F;
        for (int i = 0; i < SP; ++i) {
            const float ai = alpha[i];
            for (int j = 0; j < SP; ++j) next[j] += ai * a[i * SP + j];
        }
        for (int j = 0; j < SP; ++j) next[j] *= b[j];
    }
    float c = 0.0F;
    for (int j = 0; j < SP; ++j) c += next[j];
    const float inv = 1.0F / c;
    for (int j = 0; j < SP; ++j) alpha[j] = next[j] * inv;
    return c;
}

template <int SP>
NAVINT_CLONES void step_range(const StepView& v, std::size_t begin, std::size_t end, std::vector<PairIntent>& out) {
    const PackedModels& p = *v.p;
    const int models = p.models;
    const auto nm = static_cast<std::size_t>(models);
    const int window = p.window ? p.window_symbols : 0;
    float c[32];
    // The actor and target of `begin`, then stepped along (no division per pair).
    auto [ai, ti] = pair_agents(v.agents, begin);
    for (std::size_t pair = begin; pair < end; ++pair, ti = ti + 1 == ai ? ti + 2 : ti + 1) {
        if (ti >= v.agents) {  // the next actor's row
            ++ai;
            ti = 0;  // ai ≥ 1 here: target 0 is never the actor
        }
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
        } else if (a.speed < p.min_actor_speed_mps || (!v.observe.empty() && v.observe[pair] == 0) ||
                   (v.actors != nullptr && v.actors[ai] == 0)) {
            if (settled) {  // not observed: the history stands
                v.symbol[pair] = -1;
                if (v.results[pair].model >= 0) out.push_back(v.results[pair]);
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
                float* alpha = v.alpha + pair * nm * SP;
                for (std::size_t m = 0; m < nm; ++m) {
                    c[m] = advance<SP>(p.pi.data() + m * SP, p.a.data() + m * SP * SP, v.emission + (s * nm + m) * SP,
                                       alpha + m * SP, first);
                }
                for (std::size_t m = 0; m < nm; ++m)
                    score[m] = (first ? 0.0F : p.forgetting * score[m]) + std::log(c[m]);
                clamp_to_leader(score, 1, p.models, p.switch_margin);
                ++n;
            }
        }
        v.symbol[pair] = symbol;
        const double weight = score_weight(n, p.select, p.weights.data(), static_cast<int>(p.weights.size()));
        const Selected r = select_scores(score, 1, n, weight, p.select);
        v.results[pair] = {static_cast<std::uint32_t>(pair), r.model, r.confidence, r.log_likelihood_per_symbol};
        if (r.model >= 0) out.push_back(v.results[pair]);
    }
}

class CpuCore final : public RecognitionCore {
public:
    explicit CpuCore(const ModelSet& m) : p_(pack(m, padded_states(m))) {
        const auto nm = static_cast<std::size_t>(p_.models), k = static_cast<std::size_t>(p_.symbols),
                   sp = static_cast<std::size_t>(p_.states);
        emission_.resize(p_.bt.size());
        for (std::size_t mi = 0; mi < nm; ++mi) {
            for (std::size_t si = 0; si < k; ++si) {
                std::copy_n(p_.bt.begin() + static_cast<std::ptrdiff_t>((mi * k + si) * sp), sp,
                            emission_.begin() + static_cast<std::ptrdiff_t>((si * nm + mi) * sp));
            }
        }
        if (p_.states > 16) throw std::invalid_argument("the CPU implementation takes models of at most 16 states");
        if (p_.models > 32) throw std::invalid_argument("the CPU implementation takes at most 32 models");
        if (p_.window && p_.symbols > 65535) throw std::invalid_argument("window mode takes at most 65535 symbols");
    }
    std::string_view name() const override { return "cpu"; }
    void resize(std::size_t agents) override {
        const std::size_t n = agents < 2 ? 0 : agents * (agents - 1);
        const auto nm = static_cast<std::size_t>(p_.models);
        // Refused up front, with the sizes, rather than killed by the kernel half-way through.
        const double bytes =
            static_cast<double>(n) *
            static_cast<double>((p_.window ? 0 : nm * static_cast<std::size_t>(p_.states) * sizeof(float)) +
                                nm * sizeof(float) + sizeof(int) +
                                (p_.window ? static_cast<std::size_t>(p_.window_symbols) * 2 : 0) + sizeof(int) +
                                sizeof(PairIntent));
        if (const double available = available_memory_bytes(); available > 0.0 && bytes > 0.9 * available) {
            throw std::runtime_error(fmt::format(
                "the cpu recognition core needs {:.1f} GB for the {} pairs of {} ships, more than the {:.1f} GB "
                "of memory available here: fewer ships, or --backend cuda on a GPU host",
                bytes / 1e9, n, agents, available / 1e9));
        }
        agents_ = agents;
        alpha_.assign(p_.window ? 0 : n * nm * static_cast<std::size_t>(p_.states), 0.0F);
        score_.assign(n * nm, 0.0F);
        count_.assign(n, 0);
        ring_.assign(p_.window ? n * static_cast<std::size_t>(p_.window_symbols) : 0, 0);
        symbol_.assign(n, -1);
        results_.assign(n, {});
        for (std::size_t i = 0; i < n; ++i) results_[i].pair = static_cast<std::uint32_t>(i);
        actors_.clear();
    }
    std::size_t agents() const override { return agents_; }
    void set_actors(std::span<const std::uint8_t> actors) override {
        if (!actors.empty() && actors.size() != agents_)
            throw std::invalid_argument("recognition core: the actor flags do not match the layout");
        actors_.assign(actors.begin(), actors.end());
    }

    std::span<const PairIntent> step(std::span<const pair_math::Ship> before, std::span<const pair_math::Ship> now,
                                     std::span<const std::uint8_t> observe) override {
        const std::size_t n = pairs();
        if (before.size() != agents_ || now.size() != agents_ || (!observe.empty() && observe.size() != n)) {
            throw std::invalid_argument("recognition step: states or mask do not match the layout");
        }
        const StepView v{&p_,
                         emission_.data(),
                         agents_,
                         before,
                         now,
                         observe,
                         actors_.empty() ? nullptr : actors_.data(),
                         alpha_.data(),
                         score_.data(),
                         count_.data(),
                         ring_.data(),
                         symbol_.data(),
                         results_.data()};
        const int threads = std::max(1, std::min(cpu_threads(), static_cast<int>(n / 512) + 1));
        // A few contiguous chunks per thread, taken in turn: a thread that shares its core with
        // another process takes fewer, instead of holding the step up with an equal share.
        const std::size_t chunks = threads == 1 ? 1 : static_cast<std::size_t>(threads) * 8;
        per_chunk_.resize(chunks);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
        for (std::size_t chunk = 0; chunk < chunks; ++chunk) {
            const std::size_t begin = n * chunk / chunks;
            const std::size_t end = n * (chunk + 1) / chunks;
            auto& out = per_chunk_[chunk];
            out.clear();
            switch (p_.states) {
                case 4:
                    step_range<4>(v, begin, end, out);
                    break;
                case 8:
                    step_range<8>(v, begin, end, out);
                    break;
                default:
                    step_range<16>(v, begin, end, out);
                    break;
            }
        }
        intents_.clear();
        for (const auto& part : per_chunk_) intents_.insert(intents_.end(), part.begin(), part.end());
        return intents_;
    }
    std::vector<PairIntent> all_results() const override { return results_; }
    int symbol(std::size_t pair) const override { return symbol_.at(pair); }
    std::vector<int> all_symbols() const override { return symbol_; }
    std::vector<double> log_likelihoods(std::size_t pair) const override {
        const auto nm = static_cast<std::size_t>(p_.models);
        return {score_.begin() + static_cast<std::ptrdiff_t>(pair * nm),
                score_.begin() + static_cast<std::ptrdiff_t>((pair + 1) * nm)};
    }
    int symbol_count(std::size_t pair) const override { return count_.at(pair); }

private:
    PackedModels p_;
    std::vector<float> emission_;       // StepView::emission
    std::vector<std::uint8_t> actors_;  // set_actors(); empty: all
    std::size_t agents_ = 0;
    std::vector<float> alpha_;
    std::vector<float> score_;
    std::vector<int> count_;
    std::vector<std::uint16_t> ring_;
    std::vector<int> symbol_;
    std::vector<PairIntent> results_;
    std::vector<std::vector<PairIntent>> per_chunk_;
    std::vector<PairIntent> intents_;
};

}  // namespace

std::unique_ptr<RecognitionCore> make_cpu_core(const ModelSet& models) { return std::make_unique<CpuCore>(models); }

int cpu_threads() {
    const int n = g_cpu_threads.load(std::memory_order_relaxed);
    return n > 0 ? n : omp_get_num_procs();
}

void set_cpu_threads(int n) { g_cpu_threads.store(n > 0 ? n : 0, std::memory_order_relaxed); }

}  // namespace navint::kernels
