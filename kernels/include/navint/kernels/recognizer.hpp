#pragma once
// The recognition core: for P ordered pairs and the model set's HMMs, one call per symbol step runs
// the forward algorithm for every pair × model and keeps each pair's filter state between calls.
// Implementations share this interface (the faiss pattern): a serial reference (one pair, one model
// at a time, recomputing the whole window: the thesis's serial baseline), a batched CPU one over
// structure-of-arrays, and (issue 5) a CUDA one.
//
// Filtering (model file "filter"):
//  - window: the log-likelihood of the last W symbols under each model, the forward algorithm run
//    from π over that window at every step. Old evidence leaves after W steps, so a ship that
//    changes its mind is recognized anew within W symbols.
//  - forgetting: α carried from step to step (normalised), the score decayed by λ per step and the
//    new log scale factor added: score_t = λ·score_{t-1} + log c_t. Cheaper (no window); evidence
//    fades with a time constant of 1/(1-λ) steps.

#include "navint/common/model.hpp"

#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace navint::kernels {

/// What was recognized for one pair.
struct PairResult {
    int model = -1;           // index into ModelSet::models, -1: none
    float confidence = 0.0F;  // posterior of that model among all (softmax of log-likelihoods)
    float log_likelihood_per_symbol = 0.0F;
};

class RecognizerBackend {
public:
    virtual ~RecognizerBackend() = default;
    virtual std::string_view name() const = 0;
    /// Tracks `pairs` pairs, all reset.
    virtual void resize(std::size_t pairs) = 0;
    /// Forgets a pair's history (a new actor or target took its slot).
    virtual void reset_pair(std::size_t pair) = 0;
    /// One symbol step: `symbols[p]` is the pair's new symbol, or -1 for no observation this step
    /// (the pair is then left as it was).
    virtual void step(std::span<const int> symbols) = 0;
    /// Log-likelihoods, pairs × models row-major, of each pair's window (or decayed score).
    virtual std::span<const double> log_likelihoods() const = 0;
    /// How many symbols each pair has seen since it was reset.
    virtual std::span<const int> symbol_counts() const = 0;
};

enum class BackendKind { serial, cpu };

std::unique_ptr<RecognizerBackend> make_backend(BackendKind kind, const ModelSet& models);

/// Selection: the most likely model for a pair, or none while it has fewer than min_symbols
/// symbols, when the best mean log-likelihood per symbol is below the threshold, or when the
/// background model is the most likely.
PairResult select(const ModelSet& models, std::span<const double> log_likelihoods, int symbol_count);

}  // namespace navint::kernels
