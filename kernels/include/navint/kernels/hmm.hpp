#pragma once
// Discrete hidden Markov models: the scaled forward algorithm (never underflows), Baum-Welch over
// many sequences with random restarts, sampling, and k-fold cross-validation of the state count.

#include "navint/common/model.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace navint::kernels {

using Sequence = std::vector<int>;

/// log P(symbols | model) by the scaled forward algorithm: α normalised every step, the log of the
/// scale factors summed, so 10,000 steps or more never underflow.
double forward_log_likelihood(const HmmModel& model, int symbols, std::span<const int> sequence);

/// The same in plain (unscaled) probabilities, float64; only for tests on short sequences.
double forward_probability_unscaled(const HmmModel& model, int symbols, std::span<const int> sequence);

/// A random model with `states` states over `symbols` symbols (rows drawn uniformly, normalised).
HmmModel random_model(Intention intention, int states, int symbols, std::uint64_t seed);

/// Draws a sequence of `length` symbols from the model.
Sequence sample(const HmmModel& model, int symbols, std::size_t length, std::uint64_t seed);

struct BaumWelchOptions {
    int max_iterations = 100;
    double tolerance = 1e-4;  // stop when the total log-likelihood improves by less (relative)
    int restarts = 4;         // random initialisations; the best is kept
    double floor = 1e-4;      // smallest emission/transition probability (keeps unseen symbols possible)
    std::uint64_t seed = 1;
    // Back-off of the joint emissions toward the product of their per-variable marginals: each
    // M-step's B becomes (1 − backoff)·B + backoff·Π_f P(value of f | state), so a combination of
    // evidence the training never showed is as likely as its parts are, not the floor. `radices` are
    // the variables' alphabet sizes, first most significant (their product is the symbol count);
    // empty or backoff 0: the joint alone.
    double backoff = 0.0;
    std::vector<int> radices;
};

/// One M-step's back-off (BaumWelchOptions::backoff) of a states × symbols emission table in place.
void back_off_emissions(std::vector<double>& b, int states, std::span<const int> radices, double backoff);

struct BaumWelchResult {
    HmmModel model;
    double log_likelihood = 0.0;  // of the training sequences under the result
    std::vector<double> history;  // total log-likelihood per iteration of the best restart
};

/// Trains a model on several sequences. Deterministic for a seed.
BaumWelchResult baum_welch(std::span<const Sequence> sequences, Intention intention, int states, int symbols,
                           const BaumWelchOptions& options = {});

struct CrossValidation {
    int best_states = 0;
    std::vector<std::pair<int, double>> mean_log_likelihood_per_symbol;  // per state count, on held-out folds
};

/// k-fold cross-validation of the number of hidden states over `candidates`.
CrossValidation cross_validate_states(std::span<const Sequence> sequences, Intention intention, int symbols,
                                      std::span<const int> candidates, int folds, const BaumWelchOptions& options = {});

}  // namespace navint::kernels
