// The CUDA implementation of the recognition core. One kernel per symbol step does, for every
// ordered pair (one thread each): gating, the symbol from the two ships' states (pair_math.hpp, the
// same float64 arithmetic as the CPU), one forward step of every model from the filter state that
// stays on the device between steps, and the selection (packed_models.hpp); each warp also writes
// a word of which of its 32 pairs have an intention. Those words' counts, scanned (CUB), place each
// such pair in a compact list in pair order, which a gather fills from the results it marks (a
// pair without an intention is not read again), and only that list comes back to the host.
// A large frame runs in chunks of pairs (kernel, compaction, chunk after chunk on one stream), and
// each chunk's list crosses to the host on a second stream while the next chunk computes: at
// 10,000 ships the list is ~200 MB, ~4 ms over PCIe, which one piece would add to the kernel's
// time (PERF.md, 2026-12-22).
//
// Layout on the device, over the "local" pairs p of the rows held (a shard's actors, set_actors;
// every actor otherwise), row after row. A pair's filter state is T 32-bit words (cuda_tile_words),
// held in tiles of 32 pairs, word-major within a tile: word w of pair p at
//   state[(p / 32)·32·T + w·32 + p % 32]
// so that a warp's load of one word is one 128-byte line and a warp's whole state is T consecutive
// lines (one stream through DRAM instead of T planes of every pair; PERF.md, 2026-12-23 (fourth
// session)). The words:
//   [m·W + k]               forgetting mode: model m's states 2k and 2k + 1 (W = ⌈S/2⌉ words), two
//                           IEEE half-precision values, rounded to nearest even as the CPU core
//                           rounds them. The arithmetic is float and α is normalised; its bytes were
//                           most of a frame's traffic (PERF.md, 2026-12-22 (night))
//   [A + m]                 the score under model m, a float's bits (A = M·W, 0 in window mode)
//   [A + M]                 symbols seen since reset
// and beside them
//   ring[k·P + p]           window mode: the pair's last W symbols (uint16), planes of stride P:
//                           the local pairs rounded up to 64 elements, so that every plane starts
//                           where plane 0 does within a 256-byte segment (unaligned planes cost 25%
//                           at 10,000 ships, kernels/PERF.md, 2026-12-22)
//   results[p]              the pair's result as a step hands it out, 4 bytes (pack_result: the
//                           model, the confidence to 1/65535), read by the gather
//   chosen[p / 32]          bit p % 32: pair p has an intention (a warp's ballot)
// With the shipped six models the forward step is specialised (step_kernel<S, 6>): a pair's 6·S α
// values and 6 scores are all loaded before the first model's arithmetic, which keeps more bytes in
// flight per SM than a model at a time does at its higher occupancy (9% at 10,000 ships, PERF.md).
// Model parameters (π, A, features) travel as the kernel's by-value argument (constant bank,
// broadcast to a warp); the emission table B (6 × 7776 × 6 floats with the shipped models, 1.1 MB)
// is read through the read-only cache. Compiled with --fmad=false so that the float64 pair
// arithmetic rounds exactly as on the CPU; the HMM arithmetic uses fused multiply-adds explicitly.

#include "cores.hpp"
#include "packed_models.hpp"

#include <cuda_fp16.h>
#include <cuda_runtime.h>
#include <cub/device/device_scan.cuh>

#include <algorithm>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace navint::kernels {

namespace {

constexpr int kMaxModels = 8;
constexpr int kMaxStates = 8;
constexpr int kBlock = 256;
/// A frame of at least twice this many local pairs runs in chunks of at least this many, at most
/// kMaxChunks of them: below, the list's copy is short anyway; each chunk more costs ~25 µs of
/// launches, waits and partial waves (3,162 ships on an H200: 1.42 ms in three chunks, 1.47 in
/// five, 1.57 in eight, 1.64 in one piece; PERF.md).
constexpr std::size_t kDefaultChunkPairs = std::size_t{1} << 22;
constexpr int kMaxChunks = 8;
/// The stride of the window ring's planes for n local pairs (see the layout above): 64 elements,
/// 128 bytes of uint16.
constexpr std::size_t plane_stride(std::size_t n) { return cuda_plane_stride(n); }
static_assert(plane_stride(0) == 0 && plane_stride(1) == 64 && plane_stride(64) == 64 && plane_stride(65) == 128 &&
              plane_stride(99990000) % 64 == 0 && plane_stride(99990000) - 99990000 < 64);

/// Where local pair p's word 0 is in a layout of T words a pair (see the layout above); word w is
/// 32·w further.
NAVINT_HD constexpr std::size_t tile_base(std::size_t p, std::size_t T) { return (p >> 5U) * (T * 32) + (p & 31U); }
static_assert(tile_base(0, 25) == 0 && tile_base(31, 25) == 31 && tile_base(32, 25) == 800 && tile_base(33, 1) == 33);

void check(cudaError_t e, const char* what, const char* file, int line) {
    if (e != cudaSuccess) {
        throw std::runtime_error(std::string("CUDA error in ") + what + " at " + file + ":" + std::to_string(line) +
                                 ": " + cudaGetErrorString(e));
    }
}
#define NAVINT_CUDA(call) check((call), #call, __FILE__, __LINE__)
#define NAVINT_CUDA_LAUNCHED(what) check(cudaGetLastError(), what, __FILE__, __LINE__)

/// Everything a step kernel needs besides the arrays, passed by value.
struct StepParams {
    int models = 0;
    int symbols = 0;
    int features = 0;
    int window = 0;  // window mode: W; forgetting: 0
    float forgetting = 1.0F;
    float switch_margin = 0.0F;
    float manoeuvre_margin = 0.0F;  // where turned[actor] (manoeuvres(), on the host), on a pair with at
    int manoeuvre_min_symbols = 0;  // least manoeuvre_min_symbols symbols before the step
    double max_range_m = 0.0;
    double min_actor_speed_mps = 0.0;
    std::uint32_t agents = 0;
    std::uint32_t first = 0;   // this launch's local pairs, [first, pairs), of the rows held ×
    std::uint32_t pairs = 0;   // (agents − 1) local pairs; first on a block's edge
    std::uint32_t stride = 0;  // of the ring's planes: plane_stride(every local pair)
    std::uint32_t words = 0;   // a pair's words of state: cuda_tile_words
    int weight_count = 0;
    SelectParams select;
    float pi[kMaxModels * kMaxStates];
    float a[kMaxModels * kMaxStates * kMaxStates];
    pair_math::FeatureParams feature[pair_math::kMaxFeatures];
};
static_assert(sizeof(StepParams) < 4096, "kernel parameters are limited to 4 KB");

/// counts[i] = the intentions of warp w0 + i (`words` of them); counts[words] = 0, so that the
/// exclusive scan's last element is the chunk's total.
__global__ void __launch_bounds__(kBlock) count_kernel(const std::uint32_t* __restrict__ chosen, std::uint32_t w0,
                                                       std::uint32_t words, int* __restrict__ counts) {
    const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i < words) counts[i] = __popc(chosen[w0 + i]);
    if (i == words) counts[i] = 0;
}

/// mask[listed[i]] = 1 for the `count` pairs a step_listed() lists (the mask cleared before).
__global__ void __launch_bounds__(kBlock)
    mark_kernel(std::uint8_t* __restrict__ mask, const std::uint32_t* __restrict__ listed, std::uint32_t count) {
    const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i < count) mask[listed[i]] = 1;
}

/// A pair's result as the card holds it: the model in the low 16 bits (kNoModel where none), the
/// confidence quantized as a step hands it out (quantize_confidence) in the high 16. Four bytes a
/// pair written every step instead of a PairIntent's sixteen (PERF.md, 2026-12-23, fourth session).
constexpr std::uint32_t kModelBits = 0xFFFFU;   // where the model is
constexpr std::uint32_t kNoModel = kModelBits;  // the model field's value when there is none
NAVINT_HD std::uint32_t pack_result(int model, float confidence) {
    return model < 0
               ? kNoModel
               : static_cast<std::uint32_t>(model) | static_cast<std::uint32_t>(quantize_confidence(confidence)) << 16U;
}
NAVINT_HD bool has_model(std::uint32_t result) { return (result & kModelBits) != kNoModel; }
/// What a step hands out for global pair `pair` from its held result (one with a model).
NAVINT_HD RecognizedPair unpack_result(std::uint32_t pair, std::uint32_t result) {
    return {pair, static_cast<std::uint16_t>(result & kModelBits), static_cast<std::uint16_t>(result >> 16U)};
}

/// Of a pair's `words` words of state (cuda_tile_words; see the layout): the count is the last,
/// the `models` scores come before it.
NAVINT_HD constexpr std::uint32_t count_word(std::uint32_t words) { return words - 1; }
NAVINT_HD constexpr std::uint32_t score_word(std::uint32_t words, std::uint32_t models) { return words - 1 - models; }
static_assert(score_word(cuda_tile_words(6, 6, 0), 6) == 18 && score_word(cuda_tile_words(6, 6, 9), 6) == 0);

/// The global pair of local pair p: row p / per_row's actor (rows: nullptr where every row is held).
NAVINT_HD std::uint32_t global_pair(std::uint32_t p, std::uint32_t per_row, const std::uint32_t* rows) {
    if (rows == nullptr) return p;
    const std::uint32_t row = p / per_row;
    return rows[row] * per_row + (p - row * per_row);
}

/// out[offsets[warp − w0] + rank among the warp's chosen] = the RecognizedPair of results[p] (the 8 bytes a
/// step hands out) for each chosen pair p of [lo, hi), lo a multiple of 32.
__global__ void __launch_bounds__(kBlock)
    gather_kernel(const std::uint32_t* __restrict__ results, const std::uint32_t* __restrict__ chosen,
                  const int* __restrict__ offsets, std::uint32_t lo, std::uint32_t hi, std::uint32_t per_row,
                  const std::uint32_t* __restrict__ rows, RecognizedPair* __restrict__ out) {
    const std::uint32_t p = lo + blockIdx.x * blockDim.x + threadIdx.x;
    if (p >= hi) return;
    const std::uint32_t bits = chosen[p >> 5U];
    const std::uint32_t lane = p & 31U;
    if (((bits >> lane) & 1U) == 0U) return;
    out[offsets[(p >> 5U) - (lo >> 5U)] + __popc(bits & ((1U << lane) - 1U))] =
        unpack_result(global_pair(p, per_row, rows), results[p]);
}

/// Model m's α of a pair from its words (`pair`: its word 0; a word's high half past the last state
/// unused).
template <int S>
__device__ __forceinline__ void load_states(const std::uint32_t* __restrict__ pair, int m, float (&al)[S]) {
    constexpr int W = cuda_state_words(S);
#pragma unroll
    for (int k = 0; k < W; ++k) {
        const std::uint32_t w = pair[(m * W + k) * 32];
        __half2 h;
        memcpy(&h, &w, sizeof h);
        const float2 v = __half22float2(h);
        al[2 * k] = v.x;
        if (2 * k + 1 < S) al[2 * k + 1] = v.y;
    }
}

/// Model m's α of a pair into its words, each value rounded to the nearest half.
template <int S>
__device__ __forceinline__ void store_states(std::uint32_t* __restrict__ pair, int m, const float (&al)[S]) {
    constexpr int W = cuda_state_words(S);
#pragma unroll
    for (int k = 0; k < W; ++k) {
        const __half2 h = __floats2half2_rn(al[2 * k], 2 * k + 1 < S ? al[2 * k + 1] : 0.0F);
        std::uint32_t w = 0;
        memcpy(&w, &h, sizeof w);
        pair[(m * W + k) * 32] = w;
    }
}

/// α ← normalise((α A or π) ∘ B[:, s]) in registers; returns the normaliser.
template <int S>
__device__ __forceinline__ float advance(const StepParams& prm, int m, float (&alpha)[S], const float* __restrict__ b,
                                         bool first) {
    float next[S];
    if (first) {
#pragma unroll
        for (int j = 0; j < S; ++j) next[j] = prm.pi[m * S + j] * __ldg(b + j);
    } else {
#pragma unroll
        for (int j = 0; j < S; ++j) next[j] = 0.0F;
#pragma unroll
        for (int i = 0; i < S; ++i) {
#pragma unroll
            for (int j = 0; j < S; ++j) next[j] = __fmaf_rn(alpha[i], prm.a[(m * S + i) * S + j], next[j]);
        }
#pragma unroll
        for (int j = 0; j < S; ++j) next[j] *= __ldg(b + j);
    }
    float c = 0.0F;
#pragma unroll
    for (int j = 0; j < S; ++j) c += next[j];
    const float inv = 1.0F / c;
#pragma unroll
    for (int j = 0; j < S; ++j) alpha[j] = next[j] * inv;
    return c;
}

/// One forward step of model m for a pair from its state `al` (in registers): advances it, stores
/// it back to the pair's words (`pair`: its word 0) and returns the step's log-likelihood.
template <int S>
__device__ __forceinline__ float forward(const StepParams& prm, int m, float (&al)[S], const float* __restrict__ bt,
                                         int symbol, bool first, std::uint32_t* __restrict__ pair) {
    const float* b = bt + (static_cast<std::size_t>(m) * prm.symbols + symbol) * S;
    const float l = logf(advance<S>(prm, m, al, b, first));
    store_states<S>(pair, m, al);
    return l;
}

/// M: the model count where known at compile time (every load of a pair's filter state can then be
/// issued before the first model's arithmetic), 0 where it is prm.models.
/// The shipped models' kernel (six models of six states) is held to 64 registers, four blocks an SM
/// (left to itself: 70 registers, three blocks; held: 8 bytes of spill): 1-2.5% faster on an H100
/// (kernels/PERF.md, 2026-12-23). The others keep what ptxas chooses (a minimum of 0 blocks; 1 would
/// not: the general kernel then takes 69 registers, and four more registers cost it 15%).
template <int S, int M>
__global__ void __launch_bounds__(kBlock, M == 6 && S == 6 ? 4 : 0)
    step_kernel(const StepParams prm, const pair_math::Ship* __restrict__ before,
                const pair_math::Ship* __restrict__ now, const std::uint8_t* __restrict__ observe,
                const std::uint8_t* __restrict__ actors, const std::uint8_t* __restrict__ turned,
                const std::uint32_t* __restrict__ rows, const float* __restrict__ bt, std::uint32_t* __restrict__ state,
                std::uint16_t* __restrict__ ring, int* __restrict__ symbol_out, std::uint32_t* __restrict__ results,
                std::uint32_t* __restrict__ chosen, const double* __restrict__ weights) {
    const std::uint32_t p = prm.first + blockIdx.x * blockDim.x + threadIdx.x;
    if (p >= prm.pairs) return;
    const std::size_t P = prm.stride;
    const std::uint32_t row = p / (prm.agents - 1);
    const std::uint32_t t = p - row * (prm.agents - 1);
    const std::uint32_t actor = rows == nullptr ? row : rows[row];  // nullptr: every row held
    const std::uint32_t global = actor * (prm.agents - 1) + t;
    const std::uint32_t target = t >= actor ? t + 1 : t;
    const pair_math::Ship a1 = now[actor];
    const pair_math::Ship t1 = now[target];
    const bool near = in_range(a1, t1, prm.max_range_m);
    const bool observed = near && a1.speed >= prm.min_actor_speed_mps && (observe == nullptr || observe[global] != 0) &&
                          (actors == nullptr || actors[actor] != 0);
    // The symbol before the pair's state is addressed: its float64 arithmetic is where the registers
    // run short, and an address held across it costs two.
    const int symbol =
        observed ? pair_math::symbol(prm.feature, prm.features, before[actor], before[target], a1, t1) : -1;
    // The pair's words (see the layout): α, then the scores from word A, then the count.
    constexpr int W = cuda_state_words(S);
    const int models = M > 0 ? M : prm.models;
    const int A = M > 0 ? M * W : static_cast<int>(score_word(prm.words, models));  // the M kernel: forgetting
    std::uint32_t* const mine = state + tile_base(p, M > 0 ? static_cast<std::size_t>(M * W + M + 1) : prm.words);
    const auto score_at = [&](int m) -> std::uint32_t& { return mine[(A + m) * 32]; };
    std::uint32_t& counted = mine[(A + models) * 32];
    int n = static_cast<int>(counted);
    float sc[kMaxModels];
    if (!near) {
        if (n > 0) {  // forget: the next step starts from π
            for (int m = 0; m < prm.models; ++m) score_at(m) = 0U;
            counted = 0U;
        }
        n = 0;
    } else if (observed) {
        if (prm.window > 0) {
            ring[static_cast<std::size_t>(n % prm.window) * P + p] = static_cast<std::uint16_t>(symbol);
            ++n;
            const int length = n < prm.window ? n : prm.window;
            for (int m = 0; m < prm.models; ++m) {
                float al[S];
                float ll = 0.0F;
                for (int k = 0; k < length; ++k) {
                    const int s = ring[static_cast<std::size_t>((n - length + k) % prm.window) * P + p];
                    const float* b = bt + (static_cast<std::size_t>(m) * prm.symbols + s) * S;
                    ll += logf(advance<S>(prm, m, al, b, k == 0));
                }
                sc[m] = ll;
                score_at(m) = __float_as_uint(ll);
            }
        } else {
            const bool first = n == 0;
            if constexpr (M > 0) {
                // Every load of the pair's filter state and scores first, then the arithmetic: M·W + M
                // loads in flight per thread instead of W + 1 per model in turn.
                float al[M][S] = {};
                float previous[M] = {};
                if (!first) {
#pragma unroll
                    for (int m = 0; m < M; ++m) {
                        load_states<S>(mine, m, al[m]);
                        previous[m] = __uint_as_float(score_at(m));
                    }
                }
#pragma unroll
                for (int m = 0; m < M; ++m)
                    sc[m] = prm.forgetting * previous[m] + forward(prm, m, al[m], bt, symbol, first, mine);
            } else {
                for (int m = 0; m < models; ++m) {
                    float al[S] = {};
                    if (!first) load_states<S>(mine, m, al);
                    const float l = forward(prm, m, al, bt, symbol, first, mine);
                    sc[m] = (first ? 0.0F : prm.forgetting * __uint_as_float(score_at(m))) + l;
                }
            }
            const bool manoeuvred = turned != nullptr && turned[actor] != 0 && n >= prm.manoeuvre_min_symbols;
            clamp_to_leader(sc, 1, models, manoeuvred ? prm.manoeuvre_margin : prm.switch_margin);
            for (int m = 0; m < models; ++m) score_at(m) = __float_as_uint(sc[m]);
            ++n;
        }
        counted = static_cast<std::uint32_t>(n);
    }
    if (symbol < 0) {
        for (int m = 0; m < prm.models; ++m) sc[m] = n > 0 ? __uint_as_float(score_at(m)) : 0.0F;
    }
    const Selected r = select_scores(sc, 1, n, score_weight(n, prm.select, weights, prm.weight_count), prm.select);
    symbol_out[p] = symbol;
    results[p] = pack_result(r.model, r.confidence);
    // The warp's live lanes from its first pair (launches start on a block's edge, so lane 0's pair
    // is p & ~31): worked out here rather than held from the start, where it cost the general
    // kernel a block per SM in registers.
    const std::uint32_t lane = p & 31U;
    const std::uint32_t left = prm.pairs - (p - lane);
    const unsigned live = left >= 32U ? 0xFFFFFFFFU : (1U << left) - 1U;
    const unsigned bits = __ballot_sync(live, r.model >= 0);
    if (lane == 0) chosen[p >> 5U] = bits;
}

/// history[row] = 1 where a pair of the row has a symbol or a result (others left as they are).
__global__ void __launch_bounds__(kBlock)
    history_kernel(std::uint32_t pairs, std::uint32_t per_row, const std::uint32_t* __restrict__ state,
                   std::uint32_t words, const std::uint32_t* __restrict__ results, std::uint8_t* __restrict__ history) {
    const std::uint32_t p = blockIdx.x * blockDim.x + threadIdx.x;
    if (p >= pairs) return;
    if (state[tile_base(p, words) + count_word(words) * 32] > 0 || has_model(results[p])) history[p / per_row] = 1;
}

/// The state arrays of one layout of rows, `pairs` local pairs: what moves when the rows change.
struct StateArrays {
    std::uint32_t* state;  // tiles of `words` words a pair
    std::uint16_t* ring;
    int* symbol;
    std::uint32_t* results;  // pack_result
    std::uint32_t pairs;
    std::uint32_t stride;  // of the ring's planes
};

/// A value per pair for `width` planes (plane k of pair p at k·P + p), from local pair `from` of
/// one layout to `to` of another.
template <typename T>
__device__ __forceinline__ void move_planes(const T* __restrict__ from_array, std::size_t from_stride, std::size_t from,
                                            T* __restrict__ to_array, std::size_t to_stride, std::size_t to,
                                            int width) {
    for (int k = 0; k < width; ++k) to_array[k * to_stride + to] = from_array[k * from_stride + from];
}

/// The new layout's pair p: its row's pair in the old layout where the row was held
/// (from_row[row] ≥ 0), otherwise no history.
__global__ void __launch_bounds__(kBlock)
    relayout_kernel(StateArrays to, StateArrays from, std::uint32_t per_row, const std::int32_t* __restrict__ from_row,
                    std::uint32_t words, int window) {
    const std::uint32_t p = blockIdx.x * blockDim.x + threadIdx.x;
    if (p >= to.pairs) return;
    const std::uint32_t row = p / per_row;
    const std::uint32_t k = p - row * per_row;
    const std::int32_t old_row = from_row[row];
    std::uint32_t* const mine = to.state + tile_base(p, words);
    if (old_row < 0) {
        // No history: every word zero (a count of 0 and scores of 0, as the cpu core holds them).
        for (std::uint32_t w = 0; w < words; ++w) mine[w * 32] = 0U;
        to.symbol[p] = -1;
        to.results[p] = kNoModel;
        return;
    }
    const std::size_t q = static_cast<std::size_t>(old_row) * per_row + k;
    const std::uint32_t* const theirs = from.state + tile_base(q, words);
    for (std::uint32_t w = 0; w < words; ++w) mine[w * 32] = theirs[w * 32];
    move_planes(from.ring, from.stride, q, to.ring, to.stride, p, window);
    to.symbol[p] = from.symbol[q];
    to.results[p] = from.results[q];
}

/// The new layout's pair p (every row held): the old layout's pair of the same two agents where both
/// were in it and its actor's row was held, otherwise no history (RecognitionCore::remap).
__global__ void __launch_bounds__(kBlock)
    remap_kernel(StateArrays to, StateArrays from, std::uint32_t agents, const std::int32_t* __restrict__ from_agent,
                 const std::int32_t* __restrict__ old_row_of, std::uint32_t old_per_row, std::uint32_t words,
                 int window) {
    const std::uint32_t p = blockIdx.x * blockDim.x + threadIdx.x;
    if (p >= to.pairs) return;
    const std::uint32_t per = agents - 1;
    const std::uint32_t ai = p / per;
    const std::uint32_t k = p - ai * per;
    const std::uint32_t ti = k >= ai ? k + 1 : k;
    const std::int32_t a = from_agent[ai], t = from_agent[ti];
    const std::int32_t old_row = a < 0 || t < 0 ? -1 : old_row_of[a];
    std::uint32_t* const mine = to.state + tile_base(p, words);
    if (old_row < 0) {
        // No history: every word zero (a count of 0 and scores of 0, as the cpu core holds them).
        for (std::uint32_t w = 0; w < words; ++w) mine[w * 32] = 0U;
        to.symbol[p] = -1;
        to.results[p] = kNoModel;
        return;
    }
    const auto ua = static_cast<std::uint32_t>(a), ut = static_cast<std::uint32_t>(t);
    const std::size_t q = static_cast<std::size_t>(old_row) * old_per_row + (ut > ua ? ut - 1 : ut);
    const std::uint32_t* const theirs = from.state + tile_base(q, words);
    for (std::uint32_t w = 0; w < words; ++w) mine[w * 32] = theirs[w * 32];
    move_planes(from.ring, from.stride, q, to.ring, to.stride, p, window);
    to.symbol[p] = from.symbol[q];
    to.results[p] = from.results[q];
}

/// A device buffer of T, freed on destruction.
template <typename T>
class DeviceArray {
public:
    DeviceArray() = default;
    DeviceArray(const DeviceArray&) = delete;
    DeviceArray& operator=(const DeviceArray&) = delete;
    ~DeviceArray() { release(); }
    void resize(std::size_t n) {
        if (n == size_) return;
        release();
        if (n > 0) NAVINT_CUDA(cudaMalloc(&data_, n * sizeof(T)));
        size_ = n;
    }
    T* data() const { return data_; }
    std::size_t size() const { return size_; }
    std::size_t bytes() const { return size_ * sizeof(T); }
    void swap(DeviceArray& other) noexcept {
        std::swap(data_, other.data_);
        std::swap(size_, other.size_);
    }

private:
    void release() {
        if (data_ != nullptr) cudaFree(data_);
        data_ = nullptr;
        size_ = 0;
    }
    T* data_ = nullptr;
    std::size_t size_ = 0;
};

/// A page-locked host buffer of T (fast, asynchronous copies), grown on demand.
template <typename T>
class PinnedArray {
public:
    PinnedArray() = default;
    PinnedArray(const PinnedArray&) = delete;
    PinnedArray& operator=(const PinnedArray&) = delete;
    ~PinnedArray() {
        if (data_ != nullptr) cudaFreeHost(data_);
    }
    /// Room for n (the contents not kept).
    void reserve(std::size_t n) { grow(n, 0); }
    /// Room for n, the first `keep` elements kept (no copy into the buffer may be in flight).
    void grow(std::size_t n, std::size_t keep) {
        if (n <= capacity_) return;
        T* old = data_;
        const std::size_t capacity = std::max(n, capacity_ * 2);
        NAVINT_CUDA(cudaMallocHost(&data_, capacity * sizeof(T)));
        if (old != nullptr) {
            std::memcpy(data_, old, keep * sizeof(T));
            cudaFreeHost(old);
        }
        capacity_ = capacity;
    }
    T* data() const { return data_; }
    std::size_t capacity() const { return capacity_; }

private:
    T* data_ = nullptr;
    std::size_t capacity_ = 0;
};

class CudaCore final : public RecognitionCore {
public:
    explicit CudaCore(const ModelSet& m) : p_(pack(m)) {
        if (p_.models > kMaxModels || p_.states > kMaxStates) {
            throw std::invalid_argument("the CUDA implementation takes at most " + std::to_string(kMaxModels) +
                                        " models of at most " + std::to_string(kMaxStates) + " states");
        }
        if (p_.window && p_.symbols > 65535) throw std::invalid_argument("window mode takes at most 65535 symbols");
        prm_.models = p_.models;
        prm_.symbols = p_.symbols;
        prm_.features = static_cast<int>(p_.features.size());
        prm_.window = p_.window ? p_.window_symbols : 0;
        prm_.forgetting = p_.forgetting;
        prm_.switch_margin = p_.switch_margin;
        prm_.manoeuvre_margin = p_.manoeuvre_margin;
        prm_.manoeuvre_min_symbols = p_.manoeuvre_min_symbols;
        prm_.max_range_m = p_.max_range_m;
        prm_.min_actor_speed_mps = p_.min_actor_speed_mps;
        prm_.select = p_.select;
        std::copy(p_.pi.begin(), p_.pi.end(), prm_.pi);
        std::copy(p_.a.begin(), p_.a.end(), prm_.a);
        std::copy(p_.features.begin(), p_.features.end(), prm_.feature);
        NAVINT_CUDA(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking));
        NAVINT_CUDA(cudaStreamCreateWithFlags(&copy_stream_, cudaStreamNonBlocking));
        for (cudaEvent_t& e : chunk_done_) NAVINT_CUDA(cudaEventCreateWithFlags(&e, cudaEventDisableTiming));
        prm_.weight_count = static_cast<int>(p_.weights.size());
        weights_.resize(p_.weights.size());
        NAVINT_CUDA(cudaMemcpy(weights_.data(), p_.weights.data(), weights_.bytes(), cudaMemcpyHostToDevice));
        bt_.resize(p_.bt.size());
        NAVINT_CUDA(cudaMemcpy(bt_.data(), p_.bt.data(), bt_.bytes(), cudaMemcpyHostToDevice));
        NAVINT_CUDA(cudaMallocHost(&found_, kMaxChunks * sizeof(int)));
    }
    ~CudaCore() override {
        if (found_ != nullptr) cudaFreeHost(found_);
        for (cudaEvent_t e : chunk_done_) {
            if (e != nullptr) cudaEventDestroy(e);
        }
        if (copy_stream_ != nullptr) cudaStreamDestroy(copy_stream_);
        if (stream_ != nullptr) cudaStreamDestroy(stream_);
    }
    void set_chunk_pairs(std::size_t pairs) override { chunk_pairs_ = pairs; }
    std::string_view name() const override { return "cuda"; }

    void resize(std::size_t agents) override {
        if (agents > 65536) throw std::invalid_argument("the CUDA implementation takes at most 65536 agents");
        agents_ = agents;
        ships_.resize(2 * agents);
        staging_.reserve(2 * agents);
        const bool manoeuvres = !p_.window && p_.manoeuvre_margin > 0.0F;
        turned_.resize(manoeuvres ? agents : 0);
        turned_staging_.reserve(manoeuvres ? agents : 0);
        actors_set_ = false;
        rows_.resize(agents);
        for (std::size_t i = 0; i < agents; ++i) rows_[i] = static_cast<std::uint32_t>(i);
        release();  // allocated at the first step, for the rows held then (set_actors may shrink them)
    }
    std::size_t agents() const override { return agents_; }
    void remap(std::span<const std::int32_t> from) override {
        check_remap(from, agents_);
        if (!allocated_ || from.size() > 65536) {
            resize(from.size());  // no state held yet: nothing to keep (or refused, with its reason)
            return;
        }
        // The old layout's arrays kept aside while the new one is made.
        DeviceArray<std::uint32_t> state;
        DeviceArray<std::uint16_t> ring;
        DeviceArray<int> symbol;
        DeviceArray<std::uint32_t> results;
        state.swap(state_);
        ring.swap(ring_);
        symbol.swap(symbol_);
        results.swap(results_);
        const std::size_t old_local = local_pairs(), old_per = per_row();
        const std::vector<std::int32_t> old_row_of = row_of_;
        resize(from.size());
        relayout(rows_);  // every row held, each pair from none
        const std::size_t n = local_pairs();
        if (n == 0 || old_local == 0) return;
        DeviceArray<std::int32_t> from_device, row_of_device;
        from_device.resize(from.size());
        row_of_device.resize(old_row_of.size());
        NAVINT_CUDA(
            cudaMemcpyAsync(from_device.data(), from.data(), from_device.bytes(), cudaMemcpyHostToDevice, stream_));
        NAVINT_CUDA(cudaMemcpyAsync(row_of_device.data(), old_row_of.data(), row_of_device.bytes(),
                                    cudaMemcpyHostToDevice, stream_));
        const StateArrays to{state_.data(),
                             ring_.data(),
                             symbol_.data(),
                             results_.data(),
                             static_cast<std::uint32_t>(n),
                             static_cast<std::uint32_t>(plane_stride(n))};
        const StateArrays old{state.data(),
                              ring.data(),
                              symbol.data(),
                              results.data(),
                              static_cast<std::uint32_t>(old_local),
                              static_cast<std::uint32_t>(plane_stride(old_local))};
        remap_kernel<<<static_cast<unsigned>((n + kBlock - 1) / kBlock), kBlock, 0, stream_>>>(
            to, old, static_cast<std::uint32_t>(agents_), from_device.data(), row_of_device.data(),
            static_cast<std::uint32_t>(old_per), static_cast<std::uint32_t>(words()), static_cast<int>(window()));
        NAVINT_CUDA_LAUNCHED("remap_kernel");
        NAVINT_CUDA(cudaStreamSynchronize(stream_));  // before the old arrays and the uploads' sources go
    }
    void prepare() override {
        if (!allocated_) relayout(rows_);
    }
    void set_actors(std::span<const std::uint8_t> actors) override {
        if (!actors.empty() && actors.size() != agents_)
            throw std::invalid_argument("recognition core: the actor flags do not match the layout");
        actors_set_ = !actors.empty();
        if (actors_set_) {
            actors_.resize(agents_);
            NAVINT_CUDA(cudaMemcpyAsync(actors_.data(), actors.data(), agents_, cudaMemcpyHostToDevice, stream_));
        }
        // The rows held: the actors', and those of any other actor whose pairs have a history (a
        // pair not observed keeps it, and its result). With min_symbols 0 a pair with no symbol is
        // selected too, so every row is held. As the cpu implementation does.
        const std::vector<std::uint8_t> history = rows_with_history();
        std::vector<std::uint32_t> rows;
        for (std::uint32_t i = 0; i < agents_; ++i) {
            if (!actors_set_ || actors[i] != 0 || p_.select.min_symbols == 0 || history[i] != 0) rows.push_back(i);
        }
        if (!allocated_) {
            rows_ = std::move(rows);
        } else if (rows != rows_) {
            relayout(rows);
        }
        NAVINT_CUDA(cudaStreamSynchronize(stream_));
    }

    std::span<const RecognizedPair> step(std::span<const pair_math::Ship> before, std::span<const pair_math::Ship> now,
                                         std::span<const std::uint8_t> observe) override {
        if (pairs() == 0) return {};
        if (before.size() != agents_ || now.size() != agents_ || (!observe.empty() && observe.size() != pairs())) {
            throw std::invalid_argument("recognition step: states or mask do not match the layout");
        }
        return run(before, now, [&]() -> const std::uint8_t* {
            if (observe.empty()) return nullptr;
            mask_.resize(pairs());
            NAVINT_CUDA(cudaMemcpyAsync(mask_.data(), observe.data(), pairs(), cudaMemcpyHostToDevice, stream_));
            return mask_.data();
        });
    }

    /// The list crosses to the card (4 bytes a pair listed, from page-locked memory) and marks a
    /// mask cleared there: at 10,000 ships seeing 150 each, 6 MB instead of a 100 MB mask from
    /// pageable memory (kernels/PERF.md, 2026-12-24, seventh session).
    std::span<const RecognizedPair> step_listed(std::span<const pair_math::Ship> before,
                                                std::span<const pair_math::Ship> now,
                                                std::span<const std::uint32_t> observed) override {
        if (pairs() == 0) return {};
        if (before.size() != agents_ || now.size() != agents_) {
            throw std::invalid_argument("recognition step: states do not match the layout");
        }
        if (observed.size() > std::numeric_limits<std::uint32_t>::max()) {
            throw std::invalid_argument("recognition step: more pairs listed than a step takes");
        }
        // Checked while copied into page-locked memory (the last step's copies have all finished).
        listed_staging_.reserve(observed.size());
        std::uint32_t* staged = listed_staging_.data();
        const auto total = static_cast<std::uint32_t>(pairs());
        for (std::size_t i = 0; i < observed.size(); ++i) {
            if (observed[i] >= total) throw listed_pair_out_of_range(observed[i], total);
            staged[i] = observed[i];
        }
        return run(before, now, [&]() -> const std::uint8_t* {
            mask_.resize(pairs());
            NAVINT_CUDA(cudaMemsetAsync(mask_.data(), 0, pairs(), stream_));
            if (!observed.empty()) {
                if (listed_.size() < observed.size()) listed_.resize(std::max(observed.size(), 2 * listed_.size()));
                NAVINT_CUDA(cudaMemcpyAsync(listed_.data(), staged, observed.size() * sizeof(std::uint32_t),
                                            cudaMemcpyHostToDevice, stream_));
                const auto count = static_cast<std::uint32_t>(observed.size());
                mark_kernel<<<(count + kBlock - 1) / kBlock, kBlock, 0, stream_>>>(mask_.data(), listed_.data(), count);
                NAVINT_CUDA_LAUNCHED("mark_kernel");
            }
            return mask_.data();
        });
    }

    /// A step: the ships to the card, then `upload_observed()` (queues what the pairs observed
    /// need on stream_, returns the device mask or nullptr for every pair), the chunks' kernels and
    /// their lists back.
    template <class UploadObserved>
    std::span<const RecognizedPair> run(std::span<const pair_math::Ship> before, std::span<const pair_math::Ship> now,
                                        UploadObserved&& upload_observed) {
        if (!allocated_) relayout(rows_);
        const std::size_t n = local_pairs();
        if (n == 0) return {};
        std::memcpy(staging_.data(), before.data(), agents_ * sizeof(pair_math::Ship));
        std::memcpy(staging_.data() + agents_, now.data(), agents_ * sizeof(pair_math::Ship));
        NAVINT_CUDA(cudaMemcpyAsync(ships_.data(), staging_.data(), 2 * agents_ * sizeof(pair_math::Ship),
                                    cudaMemcpyHostToDevice, stream_));
        if (turned_.size() > 0) {  // which ships manoeuvred: per ship here, not per pair on the card
            manoeuvres(before, now, p_.manoeuvre_cos_turn, p_.manoeuvre_speed_mps, turned_staging_.data());
            NAVINT_CUDA(
                cudaMemcpyAsync(turned_.data(), turned_staging_.data(), agents_, cudaMemcpyHostToDevice, stream_));
        }
        const std::uint8_t* mask = upload_observed();
        prm_.agents = static_cast<std::uint32_t>(agents_);
        prm_.stride = static_cast<std::uint32_t>(plane_stride(n));
        prm_.words = static_cast<std::uint32_t>(words());
        // Every chunk's kernel and compaction queued on stream_, each chunk's count marked by an event.
        const std::size_t chunk = chunk_size(n);
        const int chunks = static_cast<int>((n + chunk - 1) / chunk);
        for (int c = 0; c < chunks; ++c) {
            const std::size_t lo = static_cast<std::size_t>(c) * chunk;
            const std::size_t hi = std::min(n, lo + chunk);
            prm_.first = static_cast<std::uint32_t>(lo);
            prm_.pairs = static_cast<std::uint32_t>(hi);
            const auto blocks = static_cast<unsigned>((hi - lo + kBlock - 1) / kBlock);
            launch(blocks, mask);
            // The chunk's warps' counts, scanned into each warp's place in the list (and the total),
            // then the gather of the pairs their words mark.
            const auto w0 = static_cast<std::uint32_t>(lo / 32);
            const auto words = static_cast<std::uint32_t>((hi - lo + 31) / 32);
            count_kernel<<<(words + kBlock) / kBlock, kBlock, 0, stream_>>>(chosen_.data(), w0, words, counts_.data());
            NAVINT_CUDA_LAUNCHED("count_kernel");
            std::size_t temp = temp_.size();
            NAVINT_CUDA(cub::DeviceScan::ExclusiveSum(temp_.data(), temp, counts_.data(), offsets_.data(),
                                                      static_cast<std::int64_t>(words) + 1, stream_));
            gather_kernel<<<blocks, kBlock, 0, stream_>>>(
                results_.data(), chosen_.data(), offsets_.data(), static_cast<std::uint32_t>(lo),
                static_cast<std::uint32_t>(hi), static_cast<std::uint32_t>(per_row()),
                rows_.size() == agents_ ? nullptr : rows_device_.data(), compact_.data() + lo);
            NAVINT_CUDA_LAUNCHED("gather_kernel");
            NAVINT_CUDA(
                cudaMemcpyAsync(found_ + c, offsets_.data() + words, sizeof(int), cudaMemcpyDeviceToHost, stream_));
            NAVINT_CUDA(cudaEventRecord(chunk_done_[c], stream_));
        }
        // Each chunk's list, as soon as its count is known, straight into page-locked memory on the
        // copy stream while the next chunks compute, and handed out from there (valid until the next
        // step, as the interface says): no second copy on the host, which at 10,000 ships (12
        // million pairs with an intention, 196 MB) cost more than the copy across PCIe.
        std::size_t found = 0;
        for (int c = 0; c < chunks; ++c) {
            NAVINT_CUDA(cudaEventSynchronize(chunk_done_[c]));
            const auto k = static_cast<std::size_t>(found_[c]);
            if (k == 0) continue;
            if (found + k > out_.capacity()) {  // rarely (it doubles): the lists copied so far kept
                NAVINT_CUDA(cudaStreamSynchronize(copy_stream_));
                out_.grow(found + k, found);
            }
            NAVINT_CUDA(cudaMemcpyAsync(out_.data() + found, compact_.data() + static_cast<std::size_t>(c) * chunk,
                                        k * sizeof(RecognizedPair), cudaMemcpyDeviceToHost, copy_stream_));
            found += k;
        }
        NAVINT_CUDA(cudaStreamSynchronize(copy_stream_));
        return {out_.data(), found};
    }

    std::vector<PairIntent> all_results() const override {
        std::vector<PairIntent> out(pairs());
        for (std::size_t i = 0; i < out.size(); ++i) out[i].pair = static_cast<std::uint32_t>(i);
        if (!allocated_ || local_pairs() == 0) return out;
        std::vector<std::uint32_t> local(local_pairs());
        NAVINT_CUDA(cudaMemcpy(local.data(), results_.data(), results_.bytes(), cudaMemcpyDeviceToHost));
        // As a step hands the result out; the card does not hold the log-likelihood per symbol.
        const std::size_t per = per_row();
        for (std::size_t p = 0; p < local.size(); ++p) {
            PairIntent& r = out[rows_[p / per] * per + p % per];
            if (has_model(local[p])) {
                const RecognizedPair x = unpack_result(r.pair, local[p]);
                r.model = x.model;
                r.confidence = x.confidence();
            }
            r.log_likelihood_per_symbol = std::numeric_limits<float>::quiet_NaN();
        }
        return out;
    }
    int symbol(std::size_t pair) const override {
        const auto local = local_of(pair);
        return local ? read_one(symbol_.data() + *local) : -1;
    }
    std::vector<int> all_symbols() const override {
        std::vector<int> out(pairs(), -1);
        if (!allocated_ || local_pairs() == 0) return out;
        std::vector<int> local(local_pairs());
        NAVINT_CUDA(cudaMemcpy(local.data(), symbol_.data(), symbol_.bytes(), cudaMemcpyDeviceToHost));
        const std::size_t per = per_row();
        for (std::size_t r = 0; r < rows_.size(); ++r)
            std::copy_n(local.begin() + static_cast<std::ptrdiff_t>(r * per), per,
                        out.begin() + static_cast<std::ptrdiff_t>(rows_[r] * per));
        return out;
    }
    int symbol_count(std::size_t pair) const override {
        const auto local = local_of(pair);
        return local ? static_cast<int>(read_one(word_of(*local, count_word()))) : 0;
    }
    std::vector<double> log_likelihoods(std::size_t pair) const override {
        const auto local = local_of(pair);
        std::vector<double> out(static_cast<std::size_t>(p_.models), 0.0);
        if (!local) return out;
        for (int m = 0; m < p_.models; ++m) {
            const std::uint32_t bits = read_one(word_of(*local, score_word() + static_cast<std::size_t>(m)));
            float v = 0.0F;
            std::memcpy(&v, &bits, sizeof v);
            out[static_cast<std::size_t>(m)] = v;
        }
        return out;
    }
    std::size_t device_bytes() const override {
        return bt_.bytes() + weights_.bytes() + state_.bytes() + ring_.bytes() + symbol_.bytes() + results_.bytes() +
               compact_.bytes() + chosen_.bytes() + counts_.bytes() + offsets_.bytes() + ships_.bytes() +
               mask_.bytes() + listed_.bytes() + actors_.bytes() + turned_.bytes() + rows_device_.bytes() +
               temp_.bytes();
    }

private:
    template <typename T>
    T read_one(const T* device) const {
        T v{};
        NAVINT_CUDA(cudaMemcpy(&v, device, sizeof(T), cudaMemcpyDeviceToHost));
        return v;
    }
    std::size_t per_row() const { return agents_ < 2 ? 0 : agents_ - 1; }
    std::size_t local_pairs() const { return rows_.size() * per_row(); }
    /// A pair's words of state (see the layout), where its scores start, where its count is.
    std::size_t words() const {
        return static_cast<std::size_t>(cuda_tile_words(p_.models, p_.states, static_cast<int>(window())));
    }
    std::size_t score_word() const {
        return navint::kernels::score_word(static_cast<std::uint32_t>(words()), static_cast<std::uint32_t>(p_.models));
    }
    std::size_t count_word() const { return navint::kernels::count_word(static_cast<std::uint32_t>(words())); }
    /// Word w of local pair p on the device.
    const std::uint32_t* word_of(std::size_t p, std::size_t w) const {
        return state_.data() + tile_base(p, words()) + w * 32;
    }
    std::size_t window() const { return p_.window ? static_cast<std::size_t>(p_.window_symbols) : 0; }
    /// A global pair's index in the state arrays; nullopt where its actor's row is not held.
    std::optional<std::size_t> local_of(std::size_t pair) const {
        if (pair >= pairs()) throw std::out_of_range("recognition core: pair " + std::to_string(pair));
        if (!allocated_) return std::nullopt;
        const std::int32_t row = row_of_[pair / per_row()];
        if (row < 0) return std::nullopt;
        return static_cast<std::size_t>(row) * per_row() + pair % per_row();
    }
    /// One byte per agent: 1 where a pair of its row has a symbol or a result (computed on the device).
    std::vector<std::uint8_t> rows_with_history() {
        std::vector<std::uint8_t> by_agent(agents_, 0);
        const std::size_t n = local_pairs();
        if (!allocated_ || n == 0) return by_agent;
        DeviceArray<std::uint8_t> history;
        history.resize(rows_.size());
        NAVINT_CUDA(cudaMemsetAsync(history.data(), 0, history.bytes(), stream_));
        history_kernel<<<static_cast<unsigned>((n + kBlock - 1) / kBlock), kBlock, 0, stream_>>>(
            static_cast<std::uint32_t>(n), static_cast<std::uint32_t>(per_row()), state_.data(),
            static_cast<std::uint32_t>(words()), results_.data(), history.data());
        NAVINT_CUDA_LAUNCHED("history_kernel");
        std::vector<std::uint8_t> by_row(rows_.size());
        NAVINT_CUDA(cudaMemcpyAsync(by_row.data(), history.data(), by_row.size(), cudaMemcpyDeviceToHost, stream_));
        NAVINT_CUDA(cudaStreamSynchronize(stream_));
        for (std::size_t r = 0; r < rows_.size(); ++r) by_agent[rows_[r]] = by_row[r];
        return by_agent;
    }
    void release() {
        allocated_ = false;
        state_.resize(0);
        ring_.resize(0);
        symbol_.resize(0);
        results_.resize(0);
        compact_.resize(0);
        chosen_.resize(0);
        counts_.resize(0);
        offsets_.resize(0);
        temp_.resize(0);
        rows_device_.resize(0);
        row_of_.clear();
    }
    /// Holds the state of `rows`' pairs: a row held before keeps its pairs' state, a new one starts
    /// from none. Refused up front, with the sizes, where the device has not the memory for it.
    void relayout(const std::vector<std::uint32_t>& rows) {
        const std::size_t per = per_row(), n = rows.size() * per, stride = plane_stride(n);
        const std::size_t bytes = cuda_state_bytes(n, p_.models, p_.states, static_cast<int>(window()));
        std::size_t free = 0, total = 0;
        NAVINT_CUDA(cudaMemGetInfo(&free, &total));
        if (static_cast<double>(bytes) > 0.95 * static_cast<double>(free)) {
            throw std::runtime_error(
                "the cuda recognition core needs " + std::to_string(bytes / 1000000) + " MB of device memory for the " +
                std::to_string(n) + " pairs of " + std::to_string(agents_) + " ships it holds, more than the " +
                std::to_string(free / 1000000) + " MB free on the device: fewer ships or more recognizer shards");
        }
        DeviceArray<std::uint32_t> state;
        DeviceArray<int> symbol;
        DeviceArray<std::uint16_t> ring;
        DeviceArray<std::uint32_t> results;
        state.resize((n + 31) / 32 * 32 * words());
        ring.resize(stride * window());
        symbol.resize(n);
        results.resize(n);
        DeviceArray<std::uint32_t> rows_device;
        rows_device.resize(rows.size());
        std::vector<std::int32_t> from_row(rows.size(), -1);
        for (std::size_t r = 0; r < rows.size(); ++r) from_row[r] = allocated_ ? row_of_[rows[r]] : -1;
        DeviceArray<std::int32_t> from_row_device;
        from_row_device.resize(rows.size());
        if (n > 0) {
            NAVINT_CUDA(
                cudaMemcpyAsync(rows_device.data(), rows.data(), rows_device.bytes(), cudaMemcpyHostToDevice, stream_));
            NAVINT_CUDA(cudaMemcpyAsync(from_row_device.data(), from_row.data(), from_row_device.bytes(),
                                        cudaMemcpyHostToDevice, stream_));
            const StateArrays to{state.data(),
                                 ring.data(),
                                 symbol.data(),
                                 results.data(),
                                 static_cast<std::uint32_t>(n),
                                 static_cast<std::uint32_t>(stride)};
            const StateArrays from{state_.data(),
                                   ring_.data(),
                                   symbol_.data(),
                                   results_.data(),
                                   static_cast<std::uint32_t>(local_pairs()),
                                   static_cast<std::uint32_t>(plane_stride(local_pairs()))};
            relayout_kernel<<<static_cast<unsigned>((n + kBlock - 1) / kBlock), kBlock, 0, stream_>>>(
                to, from, static_cast<std::uint32_t>(per), from_row_device.data(), static_cast<std::uint32_t>(words()),
                static_cast<int>(window()));
            NAVINT_CUDA_LAUNCHED("relayout_kernel");
        }
        NAVINT_CUDA(cudaStreamSynchronize(stream_));  // before the old arrays and the uploads' sources go
        state_.swap(state);
        ring_.swap(ring);
        symbol_.swap(symbol);
        results_.swap(results);
        rows_device_.swap(rows_device);
        compact_.resize(n);
        const std::size_t words = (n + 31) / 32;  // of every local pair; a chunk's are fewer
        chosen_.resize(words);
        counts_.resize(words + 1);
        offsets_.resize(words + 1);
        std::size_t temp = 0;
        if (n > 0) {
            NAVINT_CUDA(cub::DeviceScan::ExclusiveSum(nullptr, temp, counts_.data(), offsets_.data(),
                                                      static_cast<std::int64_t>(words) + 1, stream_));
        }
        temp_.resize(temp);
        if (&rows != &rows_) rows_ = rows;
        row_of_.assign(agents_, -1);
        for (std::size_t r = 0; r < rows_.size(); ++r) row_of_[rows_[r]] = static_cast<std::int32_t>(r);
        allocated_ = true;
    }
    /// Local pairs per chunk of a step over n: all of them below twice chunk_pairs_ (0: always),
    /// else at least chunk_pairs_ and at most kMaxChunks chunks, whole blocks.
    std::size_t chunk_size(std::size_t n) const {
        if (chunk_pairs_ == 0 || n < 2 * chunk_pairs_) return n;
        const std::size_t size = std::max(chunk_pairs_, (n + kMaxChunks - 1) / kMaxChunks);
        return (size + kBlock - 1) / kBlock * kBlock;
    }
    void launch(unsigned blocks, const std::uint8_t* mask) {
        const pair_math::Ship* before = ships_.data();
        const pair_math::Ship* now = ships_.data() + agents_;
        const std::uint8_t* actors = actors_set_ ? actors_.data() : nullptr;
        const std::uint32_t* rows = rows_.size() == agents_ ? nullptr : rows_device_.data();
        const std::uint8_t* turned = turned_.size() > 0 ? turned_.data() : nullptr;
        // The six-model specialisation where it applies (forgetting), the general kernel otherwise.
        const bool six = p_.models == 6 && prm_.window == 0;
#define NAVINT_STEP(S)                                                                                              \
    case S:                                                                                                         \
        (six ? step_kernel<S, 6> : step_kernel<S, 0>)<<<blocks, kBlock, 0, stream_>>>(                              \
            prm_, before, now, mask, actors, turned, rows, bt_.data(), state_.data(), ring_.data(), symbol_.data(), \
            results_.data(), chosen_.data(), weights_.data());                                                      \
        break;
        switch (p_.states) {
            NAVINT_STEP(1)
            NAVINT_STEP(2)
            NAVINT_STEP(3)
            NAVINT_STEP(4)
            NAVINT_STEP(5)
            NAVINT_STEP(6)
            NAVINT_STEP(7)
            NAVINT_STEP(8)
            default:
                throw std::invalid_argument("unsupported state count");
        }
#undef NAVINT_STEP
        NAVINT_CUDA_LAUNCHED("step_kernel");
    }

    PackedModels p_;
    StepParams prm_{};
    cudaStream_t stream_ = nullptr;
    cudaStream_t copy_stream_ = nullptr;  // the lists' copies to the host, beside stream_'s work
    cudaEvent_t chunk_done_[kMaxChunks] = {};
    std::size_t chunk_pairs_ = kDefaultChunkPairs;
    std::size_t agents_ = 0;
    DeviceArray<float> bt_;
    DeviceArray<double> weights_;
    // The rows held (set_actors: a shard's actors), allocated at the first step; the arrays below are
    // over their pairs ("local" pairs), row after row.
    std::vector<std::uint32_t> rows_;
    std::vector<std::int32_t> row_of_;  // agent → its row in rows_, -1: not held
    bool allocated_ = false;
    DeviceArray<std::uint32_t> rows_device_;
    DeviceArray<std::uint32_t> state_;  // tiles of 32 pairs' filter state (see the layout)
    DeviceArray<std::uint16_t> ring_;
    DeviceArray<int> symbol_;
    DeviceArray<std::uint32_t> results_;  // pack_result
    DeviceArray<RecognizedPair> compact_;
    DeviceArray<std::uint32_t> chosen_;   // a word per warp of local pairs: which have an intention
    DeviceArray<int> counts_;             // a chunk's words' intentions, and a 0
    DeviceArray<int> offsets_;            // their exclusive scan: each word's place in the list, the total
    DeviceArray<pair_math::Ship> ships_;  // before, then now
    DeviceArray<std::uint8_t> mask_;      // global pairs
    DeviceArray<std::uint32_t> listed_;   // step_listed(): the pairs listed (grown, not shrunk)
    PinnedArray<std::uint32_t> listed_staging_;
    DeviceArray<std::uint8_t> actors_;  // set_actors(), while actors_set_
    DeviceArray<std::uint8_t> turned_;  // per ship, 1 where it manoeuvred this step (manoeuvre margin only)
    PinnedArray<std::uint8_t> turned_staging_;
    bool actors_set_ = false;
    DeviceArray<std::uint8_t> temp_;  // CUB's scratch (the scan)
    PinnedArray<pair_math::Ship> staging_;
    PinnedArray<RecognizedPair> out_;
    int* found_ = nullptr;  // page-locked, a count per chunk
};

}  // namespace

bool cuda_device_present(std::string* why) {
    int devices = 0;
    const cudaError_t e = cudaGetDeviceCount(&devices);
    if (e != cudaSuccess || devices == 0) {
        if (why != nullptr) *why = e != cudaSuccess ? cudaGetErrorString(e) : "no CUDA device";
        cudaGetLastError();  // clear the sticky error of a failed runtime initialisation
        return false;
    }
    return true;
}

CudaDeviceInfo identify_cuda_device() {
    CudaDeviceInfo info;
    int device = 0;
    NAVINT_CUDA(cudaGetDevice(&device));
    cudaDeviceProp prop{};
    NAVINT_CUDA(cudaGetDeviceProperties(&prop, device));
    info.name = prop.name;
    info.memory_bytes = prop.totalGlobalMem;
    info.multiprocessors = prop.multiProcessorCount;
    char bus[32] = {};
    NAVINT_CUDA(cudaDeviceGetPCIBusId(bus, sizeof bus, device));
    info.pci_bus_id = bus;
    return info;
}

CudaDeviceInfo measure_cuda_device() {
    CudaDeviceInfo info = identify_cuda_device();
    constexpr std::size_t kBytes = std::size_t{1} << 30;
    DeviceArray<std::uint8_t> from, to;
    from.resize(kBytes);
    to.resize(kBytes);
    NAVINT_CUDA(cudaMemset(from.data(), 0x5A, kBytes));
    cudaEvent_t start = nullptr, stop = nullptr;
    NAVINT_CUDA(cudaEventCreate(&start));
    NAVINT_CUDA(cudaEventCreate(&stop));
    std::vector<float> ms;
    for (int i = 0; i < 13; ++i) {
        NAVINT_CUDA(cudaEventRecord(start));
        NAVINT_CUDA(cudaMemcpy(to.data(), from.data(), kBytes, cudaMemcpyDeviceToDevice));
        NAVINT_CUDA(cudaEventRecord(stop));
        NAVINT_CUDA(cudaEventSynchronize(stop));
        float t = 0.0F;
        NAVINT_CUDA(cudaEventElapsedTime(&t, start, stop));
        if (i >= 3) ms.push_back(t);  // three warm-ups
    }
    cudaEventDestroy(start);
    cudaEventDestroy(stop);
    std::sort(ms.begin(), ms.end());
    const double median_s = 0.5 * (ms[4] + ms[5]) / 1000.0;
    info.copy_gb_per_s = 2.0 * static_cast<double>(kBytes) / median_s / 1e9;
    return info;
}

std::unique_ptr<RecognitionCore> make_cuda_core(const ModelSet& models) { return std::make_unique<CudaCore>(models); }

}  // namespace navint::kernels
