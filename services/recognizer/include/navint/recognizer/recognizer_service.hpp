#pragma once
// navint-recognizer as a component: low-level intent recognition of every ordered pair of ships
// from navint/world/state, published on navint/intent/low at every symbol step. While
// navint/visibility/views arrive, a pair is recognized only while its target sees its actor (the
// target's local view); without them, every pair (global knowledge). Frames are taken on
// Fast DDS's thread and processed on the service's own thread, newest first: a slow recognizer skips
// frames (counted) and never slows the simulator; symbols are sampled by simulation time, so a
// skipped frame never corrupts an HMM sequence.

#include "navint/common/model.hpp"
#include "navint/kernels/recognizer.hpp"

#include <cstdint>
#include <memory>
#include <string>

namespace navint::dds {
class Participant;
}

namespace navint::recognizer {

struct RecognizerOptions {
    std::string backend = "auto";   // cpu, serial, cuda, auto
    bool log_likelihoods = false;   // publish every model's log-likelihood per pair
    bool only_recognized = true;    // publish only pairs with an intention (not "none")
    std::uint32_t shard_index = 0;  // recognize the actors whose id ≡ shard_index (mod shard_count)
    std::uint32_t shard_count = 1;
};

/// "K/N" (0 ≤ K < N ≤ 65535) as {K, N}; ConfigError naming --shard otherwise.
std::pair<std::uint32_t, std::uint32_t> parse_shard(const std::string& text);

struct RecognizerStats {
    std::uint64_t frames_received = 0;
    std::uint64_t frames_processed = 0;
    std::uint64_t frames_dropped = 0;  // frames never processed (skipped to a newer one, or lost)
    std::uint64_t bad_samples = 0;     // non-finite poses, frames going backwards (ignored)
    std::uint64_t bad_views = 0;       // views non-finite or going backwards (ignored)
    std::uint64_t frames_failed = 0;   // processing threw (logged); the service went on
    std::uint64_t symbol_steps = 0;
    std::uint64_t steps_with_views = 0;  // symbol steps that used navint/visibility/views (local views)
    std::uint64_t publications = 0;
    // Wall time of the symbol steps, each from the frame's arrival at the worker to its intentions
    // written (views taken, recognition, publishing): the first, their sum, the slowest after it.
    double first_step_ms = 0.0;
    double step_ms_total = 0.0;
    double slowest_step_ms = 0.0;
};

/// Resolves --backend: "auto" picks CUDA when built and a device answers, else the CPU; "cuda"
/// without a device falls back to the CPU when the recognizer starts, with a log line saying so;
/// anything else is a ConfigError.
kernels::CoreKind resolve_backend(const std::string& requested);

class RecognizerService {
public:
    RecognizerService(dds::Participant& participant, ModelSet models, RecognizerOptions options = {});
    RecognizerService(const RecognizerService&) = delete;
    RecognizerService& operator=(const RecognizerService&) = delete;
    ~RecognizerService();

    void start();
    void stop();
    RecognizerStats stats() const;
    const std::string& backend() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace navint::recognizer
