#include "navint/kernels/recognizer.hpp"

#include "navint/kernels/hmm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace navint::kernels {

namespace {

/// Symbols each pair has seen, as a ring buffer of the last W (window mode).
struct History {
    int window = 1;
    std::vector<int> ring;   // pairs × window
    std::vector<int> count;  // symbols seen per pair
    void resize(std::size_t pairs, int w) {
        window = w;
        ring.assign(pairs * static_cast<std::size_t>(w), 0);
        count.assign(pairs, 0);
    }
    void push(std::size_t p, int symbol) {
        ring[p * static_cast<std::size_t>(window) + static_cast<std::size_t>(count[p] % window)] = symbol;
        ++count[p];
    }
    /// The pair's window in time order.
    void window_of(std::size_t p, std::vector<int>& out) const {
        const int n = std::min(count[p], window);
        out.resize(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) {
            const int t = count[p] - n + i;
            out[static_cast<std::size_t>(i)] =
                ring[p * static_cast<std::size_t>(window) + static_cast<std::size_t>(t % window)];
        }
    }
};

/// The thesis's serial baseline: every pair, every model, the whole window recomputed, one at a time.
class SerialBackend final : public RecognizerBackend {
public:
    explicit SerialBackend(const ModelSet& m) : models_(m), symbols_(m.symbols()) {}
    std::string_view name() const override { return "serial"; }
    void resize(std::size_t pairs) override {
        history_.resize(pairs, models_.filter.mode == FilterConfig::Mode::window ? models_.filter.window_symbols : 1);
        ll_.assign(pairs * models_.models.size(), 0.0);
        alpha_.assign(pairs, {});
        for (auto& a : alpha_) reset_alpha(a);
    }
    void reset_pair(std::size_t p) override {
        history_.count[p] = 0;
        for (std::size_t m = 0; m < models_.models.size(); ++m) ll_[p * models_.models.size() + m] = 0.0;
        reset_alpha(alpha_[p]);
    }
    void step(std::span<const int> symbols) override {
        const std::size_t nm = models_.models.size();
        std::vector<int> window;
        for (std::size_t p = 0; p < symbols.size(); ++p) {
            if (symbols[p] < 0) continue;
            if (symbols[p] >= symbols_) throw std::out_of_range("symbol out of range");
            history_.push(p, symbols[p]);
            if (models_.filter.mode == FilterConfig::Mode::window) {
                history_.window_of(p, window);
                for (std::size_t m = 0; m < nm; ++m)
                    ll_[p * nm + m] = forward_log_likelihood(models_.models[m], symbols_, window);
            } else {
                for (std::size_t m = 0; m < nm; ++m) {
                    ll_[p * nm + m] = models_.filter.forgetting * ll_[p * nm + m] +
                                      filter_step(models_.models[m], alpha_[p][m], symbols[p], history_.count[p] == 1);
                }
            }
        }
    }
    std::span<const double> log_likelihoods() const override { return ll_; }
    std::span<const int> symbol_counts() const override { return history_.count; }

private:
    void reset_alpha(std::vector<std::vector<double>>& a) const {
        a.clear();
        for (const auto& m : models_.models) a.emplace_back(static_cast<std::size_t>(m.states), 0.0);
    }
    /// One step of the online filter; returns log of the scale factor.
    double filter_step(const HmmModel& m, std::vector<double>& alpha, int symbol, bool first) const {
        const auto n = static_cast<std::size_t>(m.states);
        const auto k = static_cast<std::size_t>(symbols_);
        std::vector<double> next(n);
        for (std::size_t j = 0; j < n; ++j) {
            double s = 0.0;
            if (first) {
                s = m.pi[j];
            } else {
                for (std::size_t i = 0; i < n; ++i) s += alpha[i] * m.a[i * n + j];
            }
            next[j] = s * m.b[j * k + static_cast<std::size_t>(symbol)];
        }
        const double c = std::accumulate(next.begin(), next.end(), 0.0);
        for (std::size_t j = 0; j < n; ++j) alpha[j] = next[j] / c;
        return std::log(c);
    }

    ModelSet models_;
    int symbols_;
    History history_;
    std::vector<double> ll_;
    std::vector<std::vector<std::vector<double>>> alpha_;  // per pair, per model
};

/// Batched CPU implementation over structure-of-arrays: models padded to the largest state count,
/// emissions stored transposed (symbol-major) so a step reads one contiguous row per symbol, and the
/// filter state of every pair × model in one array. The same layout the CUDA twin uses.
class CpuBackend final : public RecognizerBackend {
public:
    explicit CpuBackend(const ModelSet& m) : models_(m), symbols_(m.symbols()), nm_(m.models.size()) {
        for (const auto& h : m.models) n_ = std::max<std::size_t>(n_, static_cast<std::size_t>(h.states));
        const auto k = static_cast<std::size_t>(symbols_);
        pi_.assign(nm_ * n_, 0.0);
        a_.assign(nm_ * n_ * n_, 0.0);
        bt_.assign(nm_ * k * n_, 0.0);
        for (std::size_t mi = 0; mi < nm_; ++mi) {
            const HmmModel& h = m.models[mi];
            const auto hn = static_cast<std::size_t>(h.states);
            for (std::size_t i = 0; i < hn; ++i) {
                pi_[mi * n_ + i] = h.pi[i];
                for (std::size_t j = 0; j < hn; ++j) a_[(mi * n_ + i) * n_ + j] = h.a[i * hn + j];
                for (std::size_t s = 0; s < k; ++s) bt_[(mi * k + s) * n_ + i] = h.b[i * k + s];
            }
        }
        window_mode_ = m.filter.mode == FilterConfig::Mode::window;
    }
    std::string_view name() const override { return "cpu"; }
    void resize(std::size_t pairs) override {
        pairs_ = pairs;
        history_.resize(pairs, window_mode_ ? models_.filter.window_symbols : 1);
        ll_.assign(pairs * nm_, 0.0);
        alpha_.assign(pairs * nm_ * n_, 0.0);
        scratch_.assign(n_, 0.0);
        window_.reserve(static_cast<std::size_t>(models_.filter.window_symbols));
    }
    void reset_pair(std::size_t p) override {
        history_.count[p] = 0;
        std::fill_n(ll_.begin() + static_cast<std::ptrdiff_t>(p * nm_), nm_, 0.0);
        std::fill_n(alpha_.begin() + static_cast<std::ptrdiff_t>(p * nm_ * n_), nm_ * n_, 0.0);
    }
    void step(std::span<const int> symbols) override {
        for (std::size_t p = 0; p < symbols.size() && p < pairs_; ++p) {
            const int symbol = symbols[p];
            if (symbol < 0) continue;
            if (symbol >= symbols_) throw std::out_of_range("symbol out of range");
            history_.push(p, symbol);
            if (window_mode_) {
                history_.window_of(p, window_);
                for (std::size_t mi = 0; mi < nm_; ++mi) {
                    double* alpha = alpha_.data() + (p * nm_ + mi) * n_;
                    double ll = 0.0;
                    for (std::size_t t = 0; t < window_.size(); ++t) ll += advance(mi, alpha, window_[t], t == 0);
                    ll_[p * nm_ + mi] = ll;
                }
            } else {
                const bool first = history_.count[p] == 1;
                for (std::size_t mi = 0; mi < nm_; ++mi) {
                    double* alpha = alpha_.data() + (p * nm_ + mi) * n_;
                    ll_[p * nm_ + mi] =
                        models_.filter.forgetting * ll_[p * nm_ + mi] + advance(mi, alpha, symbol, first);
                }
            }
        }
    }
    std::span<const double> log_likelihoods() const override { return ll_; }
    std::span<const int> symbol_counts() const override { return history_.count; }

private:
    /// α ← normalise((α A or π) ∘ B[:, symbol]); returns log of the normaliser.
    double advance(std::size_t mi, double* alpha, int symbol, bool first) {
        const double* a = a_.data() + mi * n_ * n_;
        const double* b =
            bt_.data() + (mi * static_cast<std::size_t>(symbols_) + static_cast<std::size_t>(symbol)) * n_;
        double c = 0.0;
        for (std::size_t j = 0; j < n_; ++j) {
            double s = 0.0;
            if (first) {
                s = pi_[mi * n_ + j];
            } else {
                for (std::size_t i = 0; i < n_; ++i) s += alpha[i] * a[i * n_ + j];
            }
            scratch_[j] = s * b[j];
            c += scratch_[j];
        }
        const double inv = 1.0 / c;
        for (std::size_t j = 0; j < n_; ++j) alpha[j] = scratch_[j] * inv;
        return std::log(c);
    }

    ModelSet models_;
    int symbols_;
    std::size_t nm_;
    std::size_t n_ = 0;
    bool window_mode_ = true;
    std::size_t pairs_ = 0;
    std::vector<double> pi_, a_, bt_;  // padded model parameters
    History history_;
    std::vector<double> ll_;
    std::vector<double> alpha_;
    std::vector<double> scratch_;
    std::vector<int> window_;
};

}  // namespace

std::unique_ptr<RecognizerBackend> make_backend(BackendKind kind, const ModelSet& models) {
    switch (kind) {
        case BackendKind::serial:
            return std::make_unique<SerialBackend>(models);
        case BackendKind::cpu:
            return std::make_unique<CpuBackend>(models);
    }
    throw std::invalid_argument("unknown backend");
}

PairResult select(const ModelSet& models, std::span<const double> ll, int symbol_count) {
    PairResult r;
    if (symbol_count < models.min_symbols || ll.empty()) return r;
    const auto best = std::max_element(ll.begin(), ll.end());
    if (!std::isfinite(*best)) return r;
    double denominator = 0.0;
    for (double v : ll) denominator += std::exp(v - *best);
    const int effective = models.filter.mode == FilterConfig::Mode::window
                              ? std::min(symbol_count, models.filter.window_symbols)
                              : symbol_count;
    // Mean log-likelihood per symbol: over the window, or over the decayed weights Σ λ^i of the
    // forgetting filter ((1 - λⁿ) / (1 - λ), or n when λ = 1).
    const double lambda = models.filter.forgetting;
    const double weight = models.filter.mode == FilterConfig::Mode::window || lambda >= 1.0
                              ? static_cast<double>(effective)
                              : (1.0 - std::pow(lambda, static_cast<double>(effective))) / (1.0 - lambda);
    const double per_symbol = *best / weight;
    r.log_likelihood_per_symbol = static_cast<float>(per_symbol);
    if (per_symbol < models.threshold_per_symbol) return r;
    const auto index = static_cast<std::size_t>(best - ll.begin());
    if (index < models.models.size() && models.models[index].background) return r;  // "none" is most likely
    r.model = static_cast<int>(index);
    r.confidence = static_cast<float>(1.0 / denominator);
    return r;
}

}  // namespace navint::kernels
