#pragma once
// The recognition core: one call per symbol step takes every ship's state (at the previous and the
// current step) and returns the intentions of all N·(N−1) ordered pairs. Inside, for every pair: the
// symbol from the two states (pair_math.hpp), gating (range, actor speed, an optional mask), one
// forward step of every model with the pair's filter state kept between calls, and the selection.
// Implementations share this interface (the faiss pattern):
//  - serial: the thesis's baseline, one pair and one model at a time in float64, the whole window
//    recomputed every step (window mode) or one filter step (forgetting mode);
//  - cpu: the batched implementation, float32, every pair × model of a step in one pass over
//    structure-of-arrays state, spread over the cores (OpenMP);
//  - cuda: the same on the GPU, the filter state resident on the device between steps, only the
//    compact list of pairs with an intention copied back.
//
// Filtering (model file "filter"):
//  - forgetting: α carried from step to step (normalised), the score decayed by λ per step and the
//    new log scale factor added: score_t = λ·score_{t-1} + log c_t. Evidence fades with a time
//    constant of 1/(1-λ) steps; the cost of a step does not depend on how long the memory is.
//  - window: the log-likelihood of the last W symbols under each model, the forward algorithm run
//    from π over that window at every step: W times the work of a forgetting step.

#include "navint/common/model.hpp"
#include "navint/kernels/pair_math.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace navint::kernels {

/// What was recognized for one pair.
struct PairResult {
    int model = -1;           // index into ModelSet::models, -1: none
    float confidence = 0.0F;  // posterior of that model among all (softmax of log-likelihoods)
};

/// The result of one pair, by pair index (see pair_index), as a core holds it for every pair.
struct PairIntent {
    std::uint32_t pair = 0;
    std::int32_t model = -1;
    float confidence = 0.0F;
    float log_likelihood_per_symbol = 0.0F;  // the best model's mean per symbol, against the threshold
};

/// A confidence in [0, 1] in 16 bits: round(confidence · 65535), to nearest even (one float
/// multiplication, then the rounding: the host and the card give the same bits for the same float).
NAVINT_HD std::uint16_t quantize_confidence(float confidence) {
#if defined(__CUDA_ARCH__)
    return static_cast<std::uint16_t>(__float2uint_rn(confidence * 65535.0F));
#else
    return static_cast<std::uint16_t>(std::lrint(confidence * 65535.0F));
#endif
}

/// A pair with an intention as a step hands it out: 8 bytes, half a PairIntent, because at 10,000
/// ships some 12 million of them cross from the GPU every frame (at 16 bytes a tenth of the frame,
/// a quarter at 1,000 ships: kernels/PERF.md, 2026-12-23). The confidence to 1/65535.
struct RecognizedPair {
    std::uint32_t pair = 0;
    std::uint16_t model = 0;         // index into ModelSet::models
    std::uint16_t confidence_q = 0;  // quantize_confidence(confidence)
    float confidence() const { return static_cast<float>(confidence_q) / 65535.0F; }
    PairResult result() const { return {model, confidence()}; }
};
static_assert(sizeof(RecognizedPair) == 8);

/// The step's record of a pair that has an intention (r.model >= 0), on the host and on the card.
NAVINT_HD RecognizedPair recognized(const PairIntent& r) {
    return {r.pair, static_cast<std::uint16_t>(r.model), quantize_confidence(r.confidence)};
}

/// Ordered pairs of N agents are numbered actor-major: actor·(N−1) + (target, skipping the actor).
constexpr std::size_t pair_index(std::size_t agents, std::size_t actor, std::size_t target) {
    return actor * (agents - 1) + (target > actor ? target - 1 : target);
}
constexpr std::pair<std::size_t, std::size_t> pair_agents(std::size_t agents, std::size_t pair) {
    const std::size_t actor = pair / (agents - 1);
    const std::size_t t = pair % (agents - 1);
    return {actor, t >= actor ? t + 1 : t};
}

/// remap()'s argument checked against the old layout's agent count; throws std::invalid_argument.
void check_remap(std::span<const std::int32_t> from, std::size_t old_agents);
/// The old layout's pair of the new layout's (actor, target), or -1 where either agent is new.
inline std::int64_t remapped_pair(std::span<const std::int32_t> from, std::size_t old_agents, std::size_t actor,
                                  std::size_t target) {
    const std::int32_t a = from[actor], t = from[target];
    if (a < 0 || t < 0) return -1;
    return static_cast<std::int64_t>(pair_index(old_agents, static_cast<std::size_t>(a), static_cast<std::size_t>(t)));
}

class RecognitionCore {
public:
    virtual ~RecognitionCore() = default;
    virtual std::string_view name() const = 0;
    /// N agents: all N·(N−1) ordered pairs, every history reset.
    virtual void resize(std::size_t agents) = 0;
    virtual std::size_t agents() const = 0;
    /// A new layout of from.size() agents that keeps what it can: from[i] is agent i's index in the
    /// old layout, or -1 for an agent new to it. Every pair of two kept agents keeps its history,
    /// symbol count and result; the pairs of a new agent start from none. A ship arriving or leaving
    /// costs only its own pairs. Clears set_actors(), as resize() does. Throws std::invalid_argument
    /// for an index that is not an agent of the old layout, or one given twice.
    virtual void remap(std::span<const std::int32_t> from) = 0;
    std::size_t pairs() const { return agents() < 2 ? 0 : agents() * (agents() - 1); }
    /// One symbol step. `before` and `now` hold every agent's state at the previous and at this step,
    /// in the same order. `observe`, when not empty, has one byte per pair: 0 means the pair is not
    /// observed this step (no symbol; it keeps its history). A pair farther apart than the model
    /// set's max_range_m forgets its history; an actor slower than min_actor_speed_mps is not
    /// observed. Returns the pairs with an intention, in pair order (valid until the next call).
    virtual std::span<const RecognizedPair> step(std::span<const pair_math::Ship> before,
                                                 std::span<const pair_math::Ship> now,
                                                 std::span<const std::uint8_t> observe = {}) = 0;
    /// step() with the pairs observed given as a list of pair indices (pair_index; any order,
    /// repeats allowed) instead of a mask: a pair not listed is not observed this step. What a
    /// recognizer with local views has, a few hundred pairs a ship rather than N·(N−1). The CUDA
    /// implementation sends the list to the card and marks its mask there, instead of an
    /// N·(N−1)-byte mask across PCIe every step; the default marks a mask of its own (and unmarks
    /// it after) and calls step(). Throws std::invalid_argument for an index not below pairs().
    virtual std::span<const RecognizedPair> step_listed(std::span<const pair_math::Ship> before,
                                                        std::span<const pair_math::Ship> now,
                                                        std::span<const std::uint32_t> observed);
    /// The actors whose pairs this core observes (a recognizer shard's): one byte per agent, 0 for
    /// an actor whose pairs are never observed, as if masked out at every step. Empty: every actor.
    /// Holds for the following steps, until the next call or resize() (which clears it). A shard
    /// hands over N bytes once per layout instead of an N·(N−1) mask every step. The cpu
    /// implementation then holds state only for the rows of its actors (and of any actor whose
    /// pairs have a history already): given before the first step, a shard of k of N actors holds
    /// k·(N−1) pairs. The other rows have no symbol, count or result.
    virtual void set_actors(std::span<const std::uint8_t> actors) = 0;
    /// Allocates the state of the layout's pairs (after resize() and set_actors()) now, which the
    /// first step() does otherwise; `bench recognize` times the two apart (prepare_ms,
    /// first_step_ms). Nothing where the state is held already, or where a core allocates nothing
    /// ahead (serial). On an H200 it took 2-3 ms at 10,000-16,000 ships, so the services leave it
    /// to the first step (kernels/PERF.md, 2026-12-24).
    virtual void prepare() {}
    /// Every pair's result after the latest step (model -1 where none), in pair order. The CUDA
    /// implementation copies it from the device (for inspection, not for every frame) and holds a
    /// result as a step hands it out: the confidence to 1/65535, the log-likelihood per symbol not
    /// at all (NaN).
    virtual std::vector<PairIntent> all_results() const = 0;
    /// A pair's symbol at the latest step (-1: none).
    virtual int symbol(std::size_t pair) const = 0;
    /// Every pair's symbol at the latest step, in pair order (copied from the device for CUDA).
    virtual std::vector<int> all_symbols() const = 0;
    /// A pair's score per model: the log-likelihood of its window, or the decayed score.
    virtual std::vector<double> log_likelihoods(std::size_t pair) const = 0;
    /// Symbols the pair has seen since it was reset.
    virtual int symbol_count(std::size_t pair) const = 0;
    /// CUDA: a step over at least twice this many local pairs runs in chunks of at least this many
    /// (at most eight), each chunk's intentions crossing to the host while the next computes; 0: in
    /// one piece. The default, 2²² (4,194,304), was the best of 2¹⁹–2²³ at 3,162 ships on an H200
    /// (`navint bench recognize --cuda-chunk-pairs N`, kernels/PERF.md). Others ignore it.
    virtual void set_chunk_pairs(std::size_t pairs) { static_cast<void>(pairs); }
    /// Device memory held (CUDA), bytes.
    virtual std::size_t device_bytes() const { return 0; }
    /// Host memory held for the pairs' state (cpu), bytes.
    virtual std::size_t host_bytes() const { return 0; }

private:
    std::vector<std::uint8_t> listed_mask_;  // step_listed's default: every byte 0 between calls
};

enum class CoreKind { serial, cpu, cuda };

std::string_view to_string(CoreKind kind);
/// "serial", "cpu", "cuda"; nullopt for anything else.
std::optional<CoreKind> core_kind_from_string(std::string_view name);

/// Whether this build has the CUDA implementation and a device answers; `why` says why not.
bool cuda_available(std::string* why = nullptr);

/// The CUDA implementation's window-mode symbol ring is a plane per symbol, `pairs` long rounded
/// up to 64 elements, so that every plane is aligned as the first (cuda_core.cu).
constexpr std::size_t cuda_plane_stride(std::size_t pairs) { return (pairs + 63) / 64 * 64; }

/// The CUDA implementation's 32-bit words of α per model and pair: two states' half-precision
/// values each.
constexpr int cuda_state_words(int states) { return (states + 1) / 2; }

/// The CUDA implementation's 32-bit words of filter state per pair (α's words in forgetting mode,
/// `window_symbols` == 0; a score per model; the symbol count), held in tiles of 32 pairs.
constexpr int cuda_tile_words(int models, int states, int window_symbols) {
    return (window_symbols > 0 ? 0 : models * cuda_state_words(states)) + models + 1;
}

/// Device bytes the CUDA implementation holds for `pairs` pairs of `models` models of at most
/// `states` states (`window_symbols` > 0: the window filter's symbol ring instead of α): the tiles
/// and the ring above, each pair's symbol, result and its compacted copy. What it allocates for a
/// layout and refuses past the free memory; what `bench recognize` refuses past the card's.
constexpr std::size_t cuda_state_bytes(std::size_t pairs, int models, int states, int window_symbols) {
    const std::size_t tiles = (pairs + 31) / 32;
    const std::size_t ring =
        window_symbols > 0 ? cuda_plane_stride(pairs) * static_cast<std::size_t>(window_symbols) * 2 : 0;  // uint16
    return tiles * 32 * 4 * static_cast<std::size_t>(cuda_tile_words(models, states, window_symbols)) + ring +
           pairs * (4 /* symbol */ + 4 /* result */ + sizeof(RecognizedPair) /* compacted */) +
           (tiles + 1) * 12 /* a word per warp: which pairs have an intention, count, place */;
}

/// The device the CUDA implementation runs on.
struct CudaDeviceInfo {
    std::string name;
    std::size_t memory_bytes = 0;
    int multiprocessors = 0;
    double copy_gb_per_s = 0.0;  // a 1 GiB device-to-device copy, bytes read plus written, median of 10
    std::string pci_bus_id;      // which card of several, whatever CUDA_VISIBLE_DEVICES numbers it
};
/// The device, its copy bandwidth measured; nullopt where cuda_available() is false.
std::optional<CudaDeviceInfo> cuda_device_info();
/// The device the CUDA implementation runs on, in words, without measuring anything: "NVIDIA H100
/// 80GB HBM3, PCI 0000:1b:00.0, 79.2 GiB" (what a recognizer logs at its start, so that shards on
/// several GPUs show which card each took); nullopt where cuda_available() is false.
std::optional<std::string> cuda_device_summary();

/// Threads of the cpu implementation (OpenMP) in this process, whichever thread steps it: at most
/// n (0: one per core).
void set_cpu_threads(int n);
/// What set_cpu_threads() gave, one per core resolved.
int cpu_threads();

/// The builds of the cpu implementation's hot loop: baseline x86-64, and x86-64-v3 (AVX2, FMA,
/// F16C) where the compiler can make it. Both give the same results bit for bit.
enum class CpuBuild { baseline, x86_64_v3 };
/// The build this process's cpu implementation runs: the best the processor has, unless
/// set_cpu_build() asked for the baseline (for benchmarks and tests of both).
CpuBuild cpu_build();
/// Asks for `build` where the processor and this binary have it (the baseline otherwise).
void set_cpu_build(CpuBuild build);
std::string_view to_string(CpuBuild build);

/// The implementation asked for. `cuda` where no device answers (or the build has no CUDA) falls
/// back to `cpu` with one log line saying so.
std::unique_ptr<RecognitionCore> make_core(CoreKind kind, const ModelSet& models);

/// Selection: the most likely model for a pair, or none while it has fewer than min_symbols
/// symbols, when the best mean log-likelihood per symbol is below the threshold, or when the
/// background model is the most likely. The float64 reference of what every core does.
/// Its pair index is the caller's to fill in.
PairIntent select(const ModelSet& models, std::span<const double> log_likelihoods, int symbol_count);

}  // namespace navint::kernels
