// The thesis's serial baseline: every pair, then every model, one at a time, in float64; in window
// mode the whole window is recomputed with the forward algorithm at every step.

#include "cores.hpp"
#include "navint/kernels/hmm.hpp"
#include "navint/kernels/symbolizer.hpp"
#include "packed_models.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace navint::kernels {

namespace {

class SerialCore final : public RecognitionCore {
public:
    explicit SerialCore(const ModelSet& m)
        : models_(m),
          symbols_(m.symbols()),
          features_(feature_params(m.features)),
          window_(window_length(m)),
          manoeuvre_cos_turn_(manoeuvre_cos_turn(m.filter)) {}
    std::string_view name() const override { return "serial"; }
    void resize(std::size_t agents) override {
        agents_ = agents;
        const std::size_t p = pairs();
        history_.assign(p, {});
        count_.assign(p, 0);
        symbol_.assign(p, -1);
        ll_.assign(p * models_.models.size(), 0.0);
        alpha_.assign(p, {});
        for (auto& a : alpha_) reset_alpha(a);
        results_.assign(p, {});
        for (std::size_t i = 0; i < p; ++i) results_[i].pair = static_cast<std::uint32_t>(i);
        actors_.clear();
        turned_.clear();
    }
    void remap(std::span<const std::int32_t> from) override {
        check_remap(from, agents_);
        const std::size_t old_agents = agents_;
        auto history = std::move(history_);
        auto count = std::move(count_);
        auto symbol = std::move(symbol_);
        auto ll = std::move(ll_);
        auto alpha = std::move(alpha_);
        auto results = std::move(results_);
        resize(from.size());
        const std::size_t nm = models_.models.size();
        for (std::size_t p = 0; p < pairs(); ++p) {
            const auto [ai, ti] = pair_agents(agents_, p);
            const std::int64_t q = remapped_pair(from, old_agents, ai, ti);
            if (q < 0) continue;
            const auto o = static_cast<std::size_t>(q);
            history_[p] = std::move(history[o]);
            count_[p] = count[o];
            symbol_[p] = symbol[o];
            std::copy_n(ll.begin() + static_cast<std::ptrdiff_t>(o * nm), nm,
                        ll_.begin() + static_cast<std::ptrdiff_t>(p * nm));
            alpha_[p] = std::move(alpha[o]);
            results_[p] = results[o];
            results_[p].pair = static_cast<std::uint32_t>(p);
        }
    }
    void set_actors(std::span<const std::uint8_t> actors) override {
        if (!actors.empty() && actors.size() != agents_)
            throw std::invalid_argument("recognition core: the actor flags do not match the layout");
        actors_.assign(actors.begin(), actors.end());
    }
    std::size_t agents() const override { return agents_; }
    std::span<const RecognizedPair> step(std::span<const pair_math::Ship> before, std::span<const pair_math::Ship> now,
                                         std::span<const std::uint8_t> observe) override {
        const std::size_t nm = models_.models.size();
        std::vector<int> window;
        intents_.clear();
        if (models_.filter.mode == FilterConfig::Mode::forgetting && models_.filter.manoeuvre_margin > 0.0) {
            turned_.resize(agents_);
            manoeuvres(before, now, manoeuvre_cos_turn_, models_.filter.manoeuvre_speed_mps, turned_.data());
        }
        for (std::size_t p = 0; p < pairs(); ++p) {
            const auto [ai, ti] = pair_agents(agents_, p);
            const pair_math::Ship& a = now[ai];
            const pair_math::Ship& t = now[ti];
            symbol_[p] = -1;
            if (!in_range(a, t, models_.max_range_m)) {
                if (count_[p] > 0) reset(p);
            } else if (a.speed >= models_.min_actor_speed_mps && (observe.empty() || observe[p] != 0) &&
                       (actors_.empty() || actors_[ai] != 0)) {
                const int s = pair_math::symbol(features_.data(), static_cast<int>(features_.size()), before[ai],
                                                before[ti], a, t);
                symbol_[p] = s;
                history_[p].push_back(s);
                if (history_[p].size() > static_cast<std::size_t>(window_)) history_[p].erase(history_[p].begin());
                ++count_[p];
                for (std::size_t m = 0; m < nm; ++m) {
                    if (models_.filter.mode == FilterConfig::Mode::window) {
                        ll_[p * nm + m] = forward_log_likelihood(models_.models[m], symbols_, history_[p]);
                    } else {
                        ll_[p * nm + m] = models_.filter.forgetting * ll_[p * nm + m] +
                                          filter_step(models_.models[m], alpha_[p][m], s, count_[p] == 1);
                    }
                }
                if (models_.filter.mode == FilterConfig::Mode::forgetting) {
                    const FilterConfig& f = models_.filter;
                    // count_ already counts this step's symbol.
                    const bool manoeuvred =
                        !turned_.empty() && turned_[ai] != 0 && count_[p] - 1 >= f.manoeuvre_min_symbols;
                    clamp_to_leader(ll_.data() + p * nm, 1, static_cast<int>(nm),
                                    manoeuvred ? f.manoeuvre_margin : f.switch_margin);
                }
            }
            results_[p] = select(models_, std::span(ll_).subspan(p * nm, nm), count_[p]);
            results_[p].pair = static_cast<std::uint32_t>(p);
            if (results_[p].model >= 0) intents_.push_back(recognized(results_[p]));
        }
        return intents_;
    }
    std::vector<PairIntent> all_results() const override { return results_; }
    int symbol(std::size_t pair) const override { return symbol_.at(pair); }
    std::vector<int> all_symbols() const override { return symbol_; }
    std::vector<double> log_likelihoods(std::size_t pair) const override {
        const std::size_t nm = models_.models.size();
        return {ll_.begin() + static_cast<std::ptrdiff_t>(pair * nm),
                ll_.begin() + static_cast<std::ptrdiff_t>((pair + 1) * nm)};
    }
    int symbol_count(std::size_t pair) const override { return count_.at(pair); }

private:
    static int window_length(const ModelSet& m) {
        return m.filter.mode == FilterConfig::Mode::window ? std::max(1, m.filter.window_symbols) : 1;
    }
    void reset(std::size_t p) {
        count_[p] = 0;
        history_[p].clear();
        std::fill_n(ll_.begin() + static_cast<std::ptrdiff_t>(p * models_.models.size()), models_.models.size(), 0.0);
        reset_alpha(alpha_[p]);
    }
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
    std::vector<pair_math::FeatureParams> features_;
    int window_;
    double manoeuvre_cos_turn_;         // cos(filter.manoeuvre_turn_deg)
    std::vector<std::uint8_t> turned_;  // per agent: manoeuvred at this step (manoeuvres())
    std::size_t agents_ = 0;
    std::vector<std::uint8_t> actors_;       // set_actors(); empty: all
    std::vector<std::vector<int>> history_;  // per pair: the last W symbols
    std::vector<int> count_;
    std::vector<int> symbol_;
    std::vector<double> ll_;
    std::vector<std::vector<std::vector<double>>> alpha_;  // per pair, per model
    std::vector<PairIntent> results_;
    std::vector<RecognizedPair> intents_;
};

}  // namespace

std::unique_ptr<RecognitionCore> make_serial_core(const ModelSet& models) {
    return std::make_unique<SerialCore>(models);
}

}  // namespace navint::kernels
