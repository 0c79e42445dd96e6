#include "navint/kernels/hmm.hpp"

#include "navint/common/random.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace navint::kernels {

namespace {

using Random = SplitMix64;

void normalise(double* row, std::size_t n) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += row[i];
    if (sum <= 0.0) {
        for (std::size_t i = 0; i < n; ++i) row[i] = 1.0 / static_cast<double>(n);
        return;
    }
    for (std::size_t i = 0; i < n; ++i) row[i] /= sum;
}

void apply_floor(std::vector<double>& values, std::size_t rows, std::size_t cols, double floor) {
    for (std::size_t r = 0; r < rows; ++r) {
        double* row = values.data() + r * cols;
        for (std::size_t c = 0; c < cols; ++c) row[c] = std::max(row[c], floor);
        normalise(row, cols);
    }
}

int draw(const double* probabilities, std::size_t n, double u) {
    double acc = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        acc += probabilities[i];
        if (u < acc) return static_cast<int>(i);
    }
    return static_cast<int>(n - 1);
}

void check_symbol(int symbol, int symbols) {
    if (symbol < 0 || symbol >= symbols)
        throw std::out_of_range("HMM symbol " + std::to_string(symbol) + " out of range");
}

}  // namespace

double forward_log_likelihood(const HmmModel& m, int symbols, std::span<const int> sequence) {
    const auto n = static_cast<std::size_t>(m.states);
    const auto k = static_cast<std::size_t>(symbols);
    std::vector<double> alpha(n);
    std::vector<double> next(n);
    double log_likelihood = 0.0;
    for (std::size_t t = 0; t < sequence.size(); ++t) {
        check_symbol(sequence[t], symbols);
        const auto o = static_cast<std::size_t>(sequence[t]);
        if (t == 0) {
            for (std::size_t i = 0; i < n; ++i) next[i] = m.pi[i] * m.b[i * k + o];
        } else {
            for (std::size_t j = 0; j < n; ++j) {
                double s = 0.0;
                for (std::size_t i = 0; i < n; ++i) s += alpha[i] * m.a[i * n + j];
                next[j] = s * m.b[j * k + o];
            }
        }
        const double scale = std::accumulate(next.begin(), next.end(), 0.0);
        if (!(scale > 0.0)) return -std::numeric_limits<double>::infinity();
        log_likelihood += std::log(scale);
        for (std::size_t i = 0; i < n; ++i) alpha[i] = next[i] / scale;
    }
    return log_likelihood;
}

double forward_probability_unscaled(const HmmModel& m, int symbols, std::span<const int> sequence) {
    const auto n = static_cast<std::size_t>(m.states);
    const auto k = static_cast<std::size_t>(symbols);
    std::vector<double> alpha(n);
    std::vector<double> next(n);
    for (std::size_t t = 0; t < sequence.size(); ++t) {
        const auto o = static_cast<std::size_t>(sequence[t]);
        for (std::size_t j = 0; j < n; ++j) {
            double s = 0.0;
            if (t == 0) {
                s = m.pi[j];
            } else {
                for (std::size_t i = 0; i < n; ++i) s += alpha[i] * m.a[i * n + j];
            }
            next[j] = s * m.b[j * k + o];
        }
        alpha = next;
    }
    return std::accumulate(alpha.begin(), alpha.end(), 0.0);
}

HmmModel random_model(Intention intention, int states, int symbols, std::uint64_t seed) {
    Random rng(seed);
    HmmModel m;
    m.intention = intention;
    m.states = states;
    const auto n = static_cast<std::size_t>(states);
    const auto k = static_cast<std::size_t>(symbols);
    m.pi.resize(n);
    m.a.resize(n * n);
    m.b.resize(n * k);
    for (auto& v : m.pi) v = 0.1 + rng.uniform();
    for (auto& v : m.a) v = 0.1 + rng.uniform();
    for (auto& v : m.b) v = 0.1 + rng.uniform();
    normalise(m.pi.data(), n);
    for (std::size_t i = 0; i < n; ++i) {
        normalise(m.a.data() + i * n, n);
        normalise(m.b.data() + i * k, k);
    }
    return m;
}

Sequence sample(const HmmModel& m, int symbols, std::size_t length, std::uint64_t seed) {
    Random rng(seed);
    const auto n = static_cast<std::size_t>(m.states);
    const auto k = static_cast<std::size_t>(symbols);
    Sequence out;
    out.reserve(length);
    int state = draw(m.pi.data(), n, rng.uniform());
    for (std::size_t t = 0; t < length; ++t) {
        if (t > 0) state = draw(m.a.data() + static_cast<std::size_t>(state) * n, n, rng.uniform());
        out.push_back(draw(m.b.data() + static_cast<std::size_t>(state) * k, k, rng.uniform()));
    }
    return out;
}

namespace {

/// One Baum-Welch run from `model`; returns the final total log-likelihood.
double train_from(HmmModel& m, std::span<const Sequence> sequences, int symbols, const BaumWelchOptions& o,
                  std::vector<double>& history) {
    const auto n = static_cast<std::size_t>(m.states);
    const auto k = static_cast<std::size_t>(symbols);
    std::vector<double> pi_acc(n);
    std::vector<double> a_num(n * n);
    std::vector<double> b_num(n * k);
    std::vector<double> state_acc(n);  // Σ γ over all t (for B)
    std::vector<double> from_acc(n);   // Σ γ over t < T-1 (for A)
    double previous = -std::numeric_limits<double>::infinity();
    double total = previous;
    for (int iteration = 0; iteration < o.max_iterations; ++iteration) {
        std::fill(pi_acc.begin(), pi_acc.end(), 0.0);
        std::fill(a_num.begin(), a_num.end(), 0.0);
        std::fill(b_num.begin(), b_num.end(), 0.0);
        std::fill(state_acc.begin(), state_acc.end(), 0.0);
        std::fill(from_acc.begin(), from_acc.end(), 0.0);
        total = 0.0;
        for (const Sequence& seq : sequences) {
            const std::size_t len = seq.size();
            if (len == 0) continue;
            std::vector<double> alpha(len * n);
            std::vector<double> beta(len * n);
            std::vector<double> scale(len);
            // Forward, scaled.
            for (std::size_t t = 0; t < len; ++t) {
                const auto ot = static_cast<std::size_t>(seq[t]);
                double s = 0.0;
                for (std::size_t j = 0; j < n; ++j) {
                    double v = 0.0;
                    if (t == 0) {
                        v = m.pi[j];
                    } else {
                        for (std::size_t i = 0; i < n; ++i) v += alpha[(t - 1) * n + i] * m.a[i * n + j];
                    }
                    v *= m.b[j * k + ot];
                    alpha[t * n + j] = v;
                    s += v;
                }
                scale[t] = s > 0.0 ? s : 1e-300;
                for (std::size_t j = 0; j < n; ++j) alpha[t * n + j] /= scale[t];
                total += std::log(scale[t]);
            }
            // Backward with the same scale factors.
            for (std::size_t j = 0; j < n; ++j) beta[(len - 1) * n + j] = 1.0;
            for (std::size_t t = len - 1; t-- > 0;) {
                const auto on = static_cast<std::size_t>(seq[t + 1]);
                for (std::size_t i = 0; i < n; ++i) {
                    double v = 0.0;
                    for (std::size_t j = 0; j < n; ++j) v += m.a[i * n + j] * m.b[j * k + on] * beta[(t + 1) * n + j];
                    beta[t * n + i] = v / scale[t + 1];
                }
            }
            // Expected counts.
            for (std::size_t t = 0; t < len; ++t) {
                const auto ot = static_cast<std::size_t>(seq[t]);
                for (std::size_t i = 0; i < n; ++i) {
                    const double gamma = alpha[t * n + i] * beta[t * n + i];
                    if (t == 0) pi_acc[i] += gamma;
                    b_num[i * k + ot] += gamma;
                    state_acc[i] += gamma;
                    if (t + 1 < len) from_acc[i] += gamma;
                }
                if (t + 1 < len) {
                    const auto on = static_cast<std::size_t>(seq[t + 1]);
                    for (std::size_t i = 0; i < n; ++i) {
                        for (std::size_t j = 0; j < n; ++j) {
                            a_num[i * n + j] += alpha[t * n + i] * m.a[i * n + j] * m.b[j * k + on] *
                                                beta[(t + 1) * n + j] / scale[t + 1];
                        }
                    }
                }
            }
        }
        history.push_back(total);
        // Re-estimate, with a floor so symbols unseen in training stay possible.
        for (std::size_t i = 0; i < n; ++i) {
            m.pi[i] = pi_acc[i];
            for (std::size_t j = 0; j < n; ++j)
                m.a[i * n + j] = from_acc[i] > 0.0 ? a_num[i * n + j] / from_acc[i] : 0.0;
            for (std::size_t s = 0; s < k; ++s)
                m.b[i * k + s] = state_acc[i] > 0.0 ? b_num[i * k + s] / state_acc[i] : 0.0;
        }
        normalise(m.pi.data(), n);
        if (o.backoff > 0.0) {
            for (std::size_t i = 0; i < n; ++i) normalise(m.b.data() + i * k, k);
            back_off_emissions(m.b, static_cast<int>(n), o.radices, o.backoff);
        }
        apply_floor(m.a, n, n, o.floor);
        apply_floor(m.b, n, k, o.floor);
        if (iteration > 0 && std::abs(total - previous) <= o.tolerance * std::abs(previous)) break;
        previous = total;
    }
    return total;
}

}  // namespace

void back_off_emissions(std::vector<double>& b, int states, std::span<const int> radices, double backoff) {
    if (backoff <= 0.0 || radices.empty()) return;
    std::size_t k = 1;
    for (int r : radices) k *= static_cast<std::size_t>(r);
    const auto n = static_cast<std::size_t>(states);
    if (b.size() != n * k) throw std::invalid_argument("back-off: the radices do not make the symbol count");
    const std::size_t f_count = radices.size();
    std::vector<double> marginal;  // per variable, per value: offsets below
    std::vector<std::size_t> offset(f_count + 1, 0);
    for (std::size_t f = 0; f < f_count; ++f) offset[f + 1] = offset[f] + static_cast<std::size_t>(radices[f]);
    std::vector<int> digits(f_count);
    for (std::size_t i = 0; i < n; ++i) {
        double* row = b.data() + i * k;
        marginal.assign(offset.back(), 0.0);
        for (std::size_t s = 0; s < k; ++s) {
            std::size_t rest = s;
            for (std::size_t f = f_count; f-- > 0;) {
                const auto r = static_cast<std::size_t>(radices[f]);
                marginal[offset[f] + rest % r] += row[s];
                rest /= r;
            }
        }
        for (std::size_t s = 0; s < k; ++s) {
            std::size_t rest = s;
            double product = 1.0;
            for (std::size_t f = f_count; f-- > 0;) {
                const auto r = static_cast<std::size_t>(radices[f]);
                product *= marginal[offset[f] + rest % r];
                rest /= r;
            }
            row[s] = (1.0 - backoff) * row[s] + backoff * product;
        }
    }
}

BaumWelchResult baum_welch(std::span<const Sequence> sequences, Intention intention, int states, int symbols,
                           const BaumWelchOptions& options) {
    for (const Sequence& s : sequences) {
        for (int o : s) check_symbol(o, symbols);
    }
    BaumWelchResult best;
    best.log_likelihood = -std::numeric_limits<double>::infinity();
    for (int r = 0; r < std::max(1, options.restarts); ++r) {
        HmmModel m = random_model(intention, states, symbols, options.seed * 7919 + static_cast<std::uint64_t>(r));
        std::vector<double> history;
        train_from(m, sequences, symbols, options, history);
        // The likelihood of the model as finally re-estimated (the loop's last total is one step behind).
        double ll = 0.0;
        for (const Sequence& s : sequences) ll += forward_log_likelihood(m, symbols, s);
        if (ll > best.log_likelihood) {
            best.model = std::move(m);
            best.log_likelihood = ll;
            best.history = std::move(history);
        }
    }
    return best;
}

CrossValidation cross_validate_states(std::span<const Sequence> sequences, Intention intention, int symbols,
                                      std::span<const int> candidates, int folds, const BaumWelchOptions& options) {
    CrossValidation cv;
    double best = -std::numeric_limits<double>::infinity();
    const int k = std::max(2, std::min<int>(folds, static_cast<int>(sequences.size())));
    for (int states : candidates) {
        double held_out = 0.0;
        std::size_t held_symbols = 0;
        for (int fold = 0; fold < k; ++fold) {
            std::vector<Sequence> train;
            std::vector<const Sequence*> test;
            for (std::size_t i = 0; i < sequences.size(); ++i) {
                if (static_cast<int>(i % static_cast<std::size_t>(k)) == fold) {
                    test.push_back(&sequences[i]);
                } else {
                    train.push_back(sequences[i]);
                }
            }
            BaumWelchOptions o = options;
            o.seed = options.seed + static_cast<std::uint64_t>(fold) * 131 + static_cast<std::uint64_t>(states);
            const auto result = baum_welch(train, intention, states, symbols, o);
            for (const Sequence* s : test) {
                held_out += forward_log_likelihood(result.model, symbols, *s);
                held_symbols += s->size();
            }
        }
        const double per_symbol = held_symbols > 0 ? held_out / static_cast<double>(held_symbols) : held_out;
        cv.mean_log_likelihood_per_symbol.emplace_back(states, per_symbol);
        if (per_symbol > best) {
            best = per_symbol;
            cv.best_states = states;
        }
    }
    return cv;
}

}  // namespace navint::kernels
