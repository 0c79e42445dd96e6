// The batched CPU implementation: float32 arithmetic, the filter state (α) kept between steps in
// IEEE half precision, rounded to nearest even as the CUDA core rounds it, from the same float
// operations in the same order (the update's multiply-adds fused, as there), so that the two hold
// the same α bit for bit; each pair's filter state of every model contiguous, the
// states padded to a multiple of 4 (zeros) so that a forward step is whole SIMD vectors; every
// pair × model of a step in one pass, the pairs split into contiguous chunks, a few per core, taken
// in turn (OpenMP, dynamic).
// The hot loop (cpu_step.inc) is compiled twice (x86-64-v3: AVX2, FMA, F16C; and baseline x86-64)
// and chosen at run time.

#include "cores.hpp"
#include "navint/kernels/half_state.hpp"
#include "packed_models.hpp"

#include <omp.h>

#include <fmt/format.h>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <optional>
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

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define NAVINT_CPU_V3 1  // the hot loop built a second time for x86-64-v3 (AVX2, FMA, F16C)
#else
#define NAVINT_CPU_V3 0
#endif

/// A filter state value as held between steps: half precision's bits (half_state.hpp). α is
/// normalised (its states sum to one), so half's 11 significant bits are its relative precision; no
/// figure of Tables 4.1, 4.2 or 5.1 changes against float (README, "Benchmarks").
using StateValue = std::uint16_t;

/// The state stride of the hot loop: 4, 8 or 16 (one, two or four SIMD rows).
int padded_states(const ModelSet& m) {
    int states = 0;
    for (const auto& h : m.models) states = std::max(states, h.states);
    return states <= 4 ? 4 : states <= 8 ? 8 : 16;
}

/// What one chunk of pairs needs, read-only during a step. The state arrays hold the rows of the
/// held actors only (`rows`), N−1 pairs each: "local" pairs; `observe` and results use the global
/// pair index.
struct StepView {
    const PackedModels* p;  // states padded to the template's SP
    const float* emission;  // symbols × models × SP: a symbol's rows side by side (p->bt is models × symbols × SP)
    std::size_t agents;
    const std::uint32_t* rows;  // the held rows' actors, ascending
    std::span<const pair_math::Ship> before, now;
    std::span<const std::uint8_t> observe;
    const std::uint8_t* actors;  // per agent (nullptr: all observed)
    const std::uint8_t* turned;  // per agent, 1 where it manoeuvred (nullptr: no manoeuvre margin)
    StateValue* alpha;           // local pairs × models × SP
    float* score;                // local pairs × models
    int* count;                  // local pairs
    std::uint16_t* ring;         // local pairs × W
    int* symbol;                 // local pairs
    PairIntent* results;         // local pairs (their `pair` the global index)
};

// The hot loop, built for baseline x86-64 and (on GCC for x86-64) again for x86-64-v3: the v3 build
// where the processor has it (CpuCore::step), the baseline one elsewhere. A pragma region rather
// than target_clones, so that the v3 build can use F16C's conversions, which a clone cannot name.
namespace baseline {
#define NAVINT_CPU_F16C 0
#include "cpu_step.inc"
#undef NAVINT_CPU_F16C
}  // namespace baseline
#if NAVINT_CPU_V3
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v3")
namespace v3 {
#define NAVINT_CPU_F16C 1
#include "cpu_step.inc"
#undef NAVINT_CPU_F16C
}  // namespace v3
#pragma GCC pop_options
#endif

bool processor_has_v3() {
#if NAVINT_CPU_V3
    static const bool has = __builtin_cpu_supports("x86-64-v3");
    return has;
#else
    return false;
#endif
}

std::atomic<bool> g_cpu_baseline{false};  // set_cpu_build(baseline)

/// One chunk of a step through `build`.
template <int SP>
void step_range(CpuBuild build, const StepView& v, std::size_t begin, std::size_t end,
                std::vector<RecognizedPair>& out) {
#if NAVINT_CPU_V3
    if (build == CpuBuild::x86_64_v3) {
        v3::step_range<SP>(v, begin, end, out);
        return;
    }
#endif
    static_cast<void>(build);
    baseline::step_range<SP>(v, begin, end, out);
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
        agents_ = agents;
        actors_.clear();
        rows_.resize(agents);
        for (std::size_t i = 0; i < agents; ++i) rows_[i] = static_cast<std::uint32_t>(i);
        release();  // allocated at the first step, for the rows held then (set_actors may shrink them)
    }
    std::size_t agents() const override { return agents_; }
    void remap(std::span<const std::int32_t> from) override {
        check_remap(from, agents_);
        if (!allocated_) {
            resize(from.size());  // no state held yet: nothing to keep
            return;
        }
        const std::size_t old_per = per_row();
        const std::vector<std::int32_t> old_row_of = row_of_;
        auto alpha = std::move(alpha_);
        auto score = std::move(score_);
        auto count = std::move(count_);
        auto ring = std::move(ring_);
        auto symbol = std::move(symbol_);
        auto results = std::move(results_);
        resize(from.size());
        relayout(rows_);  // every row, each pair from none
        const auto nm = static_cast<std::size_t>(p_.models), sp = static_cast<std::size_t>(p_.states);
        const std::size_t window = p_.window ? static_cast<std::size_t>(p_.window_symbols) : 0;
        const std::size_t alpha_per_pair = p_.window ? 0 : nm * sp;
        const std::size_t per = per_row();
        for (std::size_t l = 0; l < local_pairs(); ++l) {
            const std::size_t ai = rows_[l / per], k = l % per, ti = k >= ai ? k + 1 : k;
            const std::int32_t a = from[ai], t = from[ti];
            if (a < 0 || t < 0 || old_row_of[static_cast<std::size_t>(a)] < 0) continue;
            const auto oa = static_cast<std::size_t>(a), ot = static_cast<std::size_t>(t);
            const std::size_t o = static_cast<std::size_t>(old_row_of[oa]) * old_per + (ot > oa ? ot - 1 : ot);
            const auto move = [&](const auto& from_array, auto& to_array, std::size_t width) {
                std::copy_n(from_array.begin() + static_cast<std::ptrdiff_t>(o * width), width,
                            to_array.begin() + static_cast<std::ptrdiff_t>(l * width));
            };
            move(alpha, alpha_, alpha_per_pair);
            move(score, score_, nm);
            move(count, count_, 1);
            move(ring, ring_, window);
            move(symbol, symbol_, 1);
            const std::uint32_t pair = results_[l].pair;
            results_[l] = results[o];
            results_[l].pair = pair;
        }
    }
    void prepare() override {
        if (!allocated_) relayout(rows_);
    }
    void set_actors(std::span<const std::uint8_t> actors) override {
        if (!actors.empty() && actors.size() != agents_)
            throw std::invalid_argument("recognition core: the actor flags do not match the layout");
        actors_.assign(actors.begin(), actors.end());
        // The rows held: the actors', and those of any other actor whose pairs have a history (a
        // pair not observed keeps it, and its result). With min_symbols 0 a pair with no symbol is
        // selected too, so every row is held.
        std::vector<std::uint32_t> rows;
        for (std::uint32_t i = 0; i < agents_; ++i) {
            if (actors_.empty() || actors_[i] != 0 || p_.select.min_symbols == 0 || has_history(i)) rows.push_back(i);
        }
        if (allocated_) {
            relayout(rows);
        } else {
            rows_ = std::move(rows);
        }
    }

    std::span<const RecognizedPair> step(std::span<const pair_math::Ship> before, std::span<const pair_math::Ship> now,
                                         std::span<const std::uint8_t> observe) override {
        if (before.size() != agents_ || now.size() != agents_ || (!observe.empty() && observe.size() != pairs())) {
            throw std::invalid_argument("recognition step: states or mask do not match the layout");
        }
        if (!allocated_) relayout(rows_);
        const std::size_t n = local_pairs();
        intents_.clear();
        if (n == 0) return intents_;
        const bool manoeuvring = !p_.window && p_.manoeuvre_margin > 0.0F;
        if (manoeuvring) {
            turned_.resize(agents_);
            manoeuvres(before, now, p_.manoeuvre_cos_turn, p_.manoeuvre_speed_mps, turned_.data());
        }
        const StepView v{&p_,
                         emission_.data(),
                         agents_,
                         rows_.data(),
                         before,
                         now,
                         observe,
                         actors_.empty() ? nullptr : actors_.data(),
                         manoeuvring ? turned_.data() : nullptr,
                         alpha_.data(),
                         score_.data(),
                         count_.data(),
                         ring_.data(),
                         symbol_.data(),
                         results_.data()};
        const int threads = std::max(1, std::min(cpu_threads(), static_cast<int>(n / 512) + 1));
        const CpuBuild build = cpu_build();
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
                    step_range<4>(build, v, begin, end, out);
                    break;
                case 8:
                    step_range<8>(build, v, begin, end, out);
                    break;
                default:
                    step_range<16>(build, v, begin, end, out);
                    break;
            }
        }
        for (const auto& part : per_chunk_) intents_.insert(intents_.end(), part.begin(), part.end());
        return intents_;
    }
    std::vector<PairIntent> all_results() const override {
        std::vector<PairIntent> out(pairs());
        for (std::size_t i = 0; i < out.size(); ++i) out[i].pair = static_cast<std::uint32_t>(i);
        for (const PairIntent& r : results_) out[r.pair] = r;
        return out;
    }
    int symbol(std::size_t pair) const override {
        const auto local = local_of(pair);
        return local ? symbol_[*local] : -1;
    }
    std::vector<int> all_symbols() const override {
        std::vector<int> out(pairs(), -1);
        for (std::size_t l = 0; l < results_.size(); ++l) out[results_[l].pair] = symbol_[l];
        return out;
    }
    std::vector<double> log_likelihoods(std::size_t pair) const override {
        const auto nm = static_cast<std::size_t>(p_.models);
        const auto local = local_of(pair);
        if (!local) return std::vector<double>(nm, 0.0);
        return {score_.begin() + static_cast<std::ptrdiff_t>(*local * nm),
                score_.begin() + static_cast<std::ptrdiff_t>((*local + 1) * nm)};
    }
    int symbol_count(std::size_t pair) const override {
        const auto local = local_of(pair);
        return local ? count_[*local] : 0;
    }
    std::size_t host_bytes() const override {
        return alpha_.capacity() * sizeof(StateValue) + score_.capacity() * sizeof(float) +
               count_.capacity() * sizeof(int) + ring_.capacity() * sizeof(std::uint16_t) +
               symbol_.capacity() * sizeof(int) + results_.capacity() * sizeof(PairIntent);
    }

private:
    std::size_t per_row() const { return agents_ < 2 ? 0 : agents_ - 1; }
    std::size_t local_pairs() const { return rows_.size() * per_row(); }
    /// A global pair's index in the state arrays; nullopt where its actor's row is not held.
    std::optional<std::size_t> local_of(std::size_t pair) const {
        if (pair >= pairs()) throw std::out_of_range("recognition core: pair " + std::to_string(pair));
        if (!allocated_) return std::nullopt;
        const std::size_t actor = pair / per_row();
        const std::int32_t row = row_of_[actor];
        if (row < 0) return std::nullopt;
        return static_cast<std::size_t>(row) * per_row() + pair % per_row();
    }
    /// Whether any pair of actor `agent`'s row has a symbol or a result.
    bool has_history(std::uint32_t agent) const {
        if (!allocated_ || row_of_[agent] < 0) return false;
        const std::size_t first = static_cast<std::size_t>(row_of_[agent]) * per_row();
        for (std::size_t l = first; l < first + per_row(); ++l) {
            if (count_[l] > 0 || results_[l].model >= 0) return true;
        }
        return false;
    }
    void release() {
        allocated_ = false;
        std::vector<StateValue>().swap(alpha_);
        std::vector<float>().swap(score_);
        std::vector<int>().swap(count_);
        std::vector<std::uint16_t>().swap(ring_);
        std::vector<int>().swap(symbol_);
        std::vector<PairIntent>().swap(results_);
        row_of_.clear();
    }
    /// Holds the state of `rows`' pairs: a row held before keeps its pairs' state, a new one starts
    /// from none.
    void relayout(const std::vector<std::uint32_t>& rows) {
        const std::size_t per = per_row(), n = rows.size() * per;
        const auto nm = static_cast<std::size_t>(p_.models), sp = static_cast<std::size_t>(p_.states);
        const std::size_t window = p_.window ? static_cast<std::size_t>(p_.window_symbols) : 0;
        const std::size_t alpha_per_pair = p_.window ? 0 : nm * sp;
        // Refused up front, with the sizes, rather than killed by the kernel half-way through.
        const double bytes =
            static_cast<double>(n) * static_cast<double>(alpha_per_pair * sizeof(StateValue) + nm * sizeof(float) +
                                                         sizeof(int) + window * 2 + sizeof(int) + sizeof(PairIntent));
        if (const double available = available_memory_bytes(); available > 0.0 && bytes > 0.9 * available) {
            throw std::runtime_error(fmt::format(
                "the cpu recognition core needs {:.1f} GB for the {} pairs of {} ships it holds, more than the "
                "{:.1f} GB of memory available here: fewer ships, more recognizer shards, or --backend cuda on a GPU "
                "host",
                bytes / 1e9, n, agents_, available / 1e9));
        }
        std::vector<StateValue> alpha(n * alpha_per_pair, StateValue{0});
        std::vector<float> score(n * nm, 0.0F);
        std::vector<int> count(n, 0), symbol(n, -1);
        std::vector<std::uint16_t> ring(n * window, 0);
        std::vector<PairIntent> results(n);
        for (std::size_t r = 0; r < rows.size(); ++r) {
            const std::size_t to = r * per, global = static_cast<std::size_t>(rows[r]) * per;
            for (std::size_t k = 0; k < per; ++k) results[to + k].pair = static_cast<std::uint32_t>(global + k);
            if (!allocated_ || row_of_[rows[r]] < 0) continue;
            const std::size_t from = static_cast<std::size_t>(row_of_[rows[r]]) * per;
            // Each array holds `width` values per pair: the row's per·width of them move as one block.
            const auto move_row = [&](const auto& from_array, auto& to_array, std::size_t width) {
                std::copy_n(from_array.begin() + static_cast<std::ptrdiff_t>(from * width), per * width,
                            to_array.begin() + static_cast<std::ptrdiff_t>(to * width));
            };
            move_row(alpha_, alpha, alpha_per_pair);
            move_row(score_, score, nm);
            move_row(count_, count, 1);
            move_row(symbol_, symbol, 1);
            move_row(ring_, ring, window);
            move_row(results_, results, 1);
        }
        alpha_.swap(alpha);
        score_.swap(score);
        count_.swap(count);
        symbol_.swap(symbol);
        ring_.swap(ring);
        results_.swap(results);
        if (&rows != &rows_) rows_ = rows;
        row_of_.assign(agents_, -1);
        for (std::size_t r = 0; r < rows_.size(); ++r) row_of_[rows_[r]] = static_cast<std::int32_t>(r);
        allocated_ = true;
    }

    PackedModels p_;
    std::vector<float> emission_;       // StepView::emission
    std::vector<std::uint8_t> actors_;  // set_actors(); empty: all
    std::vector<std::uint8_t> turned_;  // per agent: manoeuvred at this step (manoeuvres())
    std::size_t agents_ = 0;
    // The rows held (set_actors: a shard's actors), allocated at the first step; the arrays below are
    // over their pairs ("local" pairs), row after row.
    std::vector<std::uint32_t> rows_;
    std::vector<std::int32_t> row_of_;  // agent → its row in rows_, -1: not held
    bool allocated_ = false;
    std::vector<StateValue> alpha_;
    std::vector<float> score_;
    std::vector<int> count_;
    std::vector<std::uint16_t> ring_;
    std::vector<int> symbol_;
    std::vector<PairIntent> results_;
    std::vector<std::vector<RecognizedPair>> per_chunk_;
    std::vector<RecognizedPair> intents_;
};

}  // namespace

std::unique_ptr<RecognitionCore> make_cpu_core(const ModelSet& models) { return std::make_unique<CpuCore>(models); }

int cpu_threads() {
    const int n = g_cpu_threads.load(std::memory_order_relaxed);
    return n > 0 ? n : omp_get_num_procs();
}

void set_cpu_threads(int n) { g_cpu_threads.store(n > 0 ? n : 0, std::memory_order_relaxed); }

CpuBuild cpu_build() {
    return processor_has_v3() && !g_cpu_baseline.load(std::memory_order_relaxed) ? CpuBuild::x86_64_v3
                                                                                 : CpuBuild::baseline;
}

void set_cpu_build(CpuBuild build) { g_cpu_baseline.store(build == CpuBuild::baseline, std::memory_order_relaxed); }

std::string_view to_string(CpuBuild build) { return build == CpuBuild::baseline ? "baseline" : "x86-64-v3"; }

}  // namespace navint::kernels
