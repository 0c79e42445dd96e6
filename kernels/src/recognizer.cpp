#include "navint/kernels/recognizer.hpp"

#include "cores.hpp"
#include "navint/kernels/symbolizer.hpp"
#include "packed_models.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace navint::kernels {

std::string_view to_string(CoreKind kind) {
    switch (kind) {
        case CoreKind::serial:
            return "serial";
        case CoreKind::cpu:
            return "cpu";
        case CoreKind::cuda:
            return "cuda";
    }
    return "?";
}

std::optional<CoreKind> core_kind_from_string(std::string_view name) {
    for (const CoreKind k : {CoreKind::serial, CoreKind::cpu, CoreKind::cuda}) {
        if (name == to_string(k)) return k;
    }
    return std::nullopt;
}

bool cuda_available(std::string* why) {
#if defined(NAVINT_WITH_CUDA)
    return cuda_device_present(why);
#else
    if (why != nullptr) *why = "this build has no CUDA implementation (nvcc was not found when it was configured)";
    return false;
#endif
}

std::optional<CudaDeviceInfo> cuda_device_info() {
#if defined(NAVINT_WITH_CUDA)
    if (!cuda_available()) return std::nullopt;
    return measure_cuda_device();
#else
    return std::nullopt;
#endif
}

std::optional<std::string> cuda_device_summary() {
#if defined(NAVINT_WITH_CUDA)
    if (!cuda_available()) return std::nullopt;
    const CudaDeviceInfo d = identify_cuda_device();
    return fmt::format("{}, PCI {}, {:.1f} GiB", d.name, d.pci_bus_id,
                       static_cast<double>(d.memory_bytes) / static_cast<double>(1ULL << 30));
#else
    return std::nullopt;
#endif
}

std::invalid_argument listed_pair_out_of_range(std::uint32_t pair, std::size_t pairs) {
    return std::invalid_argument(fmt::format("recognition step: pair {} listed, of {} pairs", pair, pairs));
}

std::span<const RecognizedPair> RecognitionCore::step_listed(std::span<const pair_math::Ship> before,
                                                             std::span<const pair_math::Ship> now,
                                                             std::span<const std::uint32_t> observed) {
    const std::size_t n = pairs();
    for (const std::uint32_t p : observed) {
        if (p >= n) throw listed_pair_out_of_range(p, n);
    }
    if (n == 0) return step(before, now);
    if (listed_mask_.size() != n) listed_mask_.assign(n, 0);
    for (const std::uint32_t p : observed) listed_mask_[p] = 1;
    // Unmarked however the step ends: the mask's cost stays linear in the lists.
    struct Unmark {
        std::vector<std::uint8_t>& mask;
        std::span<const std::uint32_t> listed;
        ~Unmark() {
            for (const std::uint32_t p : listed) mask[p] = 0;
        }
    } unmark{listed_mask_, observed};
    return step(before, now, listed_mask_);
}

std::unique_ptr<RecognitionCore> make_core(CoreKind kind, const ModelSet& models) {
    switch (kind) {
        case CoreKind::serial:
            return make_serial_core(models);
        case CoreKind::cpu:
            return make_cpu_core(models);
        case CoreKind::cuda: {
            std::string why;
            if (!cuda_available(&why)) {
                spdlog::info("recognizer: no CUDA device ({}); using the CPU implementation", why);
                return make_cpu_core(models);
            }
#if defined(NAVINT_WITH_CUDA)
            return make_cuda_core(models);
#else
            return make_cpu_core(models);
#endif
        }
    }
    throw std::invalid_argument("unknown recognition core");
}

PackedModels pack(const ModelSet& m, int padded_states) {
    PackedModels p;
    p.models = static_cast<int>(m.models.size());
    p.symbols = m.symbols();
    p.states = padded_states;
    for (const auto& h : m.models) p.states = std::max(p.states, h.states);
    p.window = m.filter.mode == FilterConfig::Mode::window;
    p.window_symbols = std::max(1, m.filter.window_symbols);
    p.forgetting = static_cast<float>(m.filter.forgetting);
    p.switch_margin = static_cast<float>(m.filter.switch_margin);
    p.manoeuvre_margin = static_cast<float>(m.filter.manoeuvre_margin);
    p.manoeuvre_cos_turn = manoeuvre_cos_turn(m.filter);
    p.manoeuvre_speed_mps = m.filter.manoeuvre_speed_mps;
    p.manoeuvre_min_symbols = m.filter.manoeuvre_min_symbols;
    p.max_range_m = m.max_range_m;
    p.min_actor_speed_mps = m.min_actor_speed_mps;
    const auto nm = static_cast<std::size_t>(p.models);
    const auto n = static_cast<std::size_t>(p.states);
    const auto k = static_cast<std::size_t>(p.symbols);
    p.pi.assign(nm * n, 0.0F);
    p.a.assign(nm * n * n, 0.0F);
    p.bt.assign(nm * k * n, 0.0F);
    for (std::size_t mi = 0; mi < nm; ++mi) {
        const HmmModel& h = m.models[mi];
        const auto hn = static_cast<std::size_t>(h.states);
        for (std::size_t i = 0; i < hn; ++i) {
            p.pi[mi * n + i] = static_cast<float>(h.pi[i]);
            for (std::size_t j = 0; j < hn; ++j) p.a[(mi * n + i) * n + j] = static_cast<float>(h.a[i * hn + j]);
            for (std::size_t s = 0; s < k; ++s) p.bt[(mi * k + s) * n + i] = static_cast<float>(h.b[i * k + s]);
        }
    }
    p.features = feature_params(m.features);
    if (nm > 32) throw std::invalid_argument("at most 32 models");
    p.select.models = p.models;
    p.select.min_symbols = m.min_symbols;
    p.select.threshold = static_cast<float>(m.threshold_per_symbol);
    for (std::size_t mi = 0; mi < nm; ++mi) {
        if (m.models[mi].background) p.select.background_mask |= 1U << mi;
    }
    p.select.window = p.window ? p.window_symbols : 0;
    p.select.lambda = m.filter.forgetting;
    const double lambda = m.filter.forgetting;
    const double entries = lambda > 0.0 && lambda < 1.0 ? std::ceil(std::log(1e-9) / std::log(lambda)) + 1.0 : 2.0;
    p.weights.resize(static_cast<std::size_t>(std::clamp(entries, 2.0, 1048576.0)));
    for (std::size_t c = 0; c < p.weights.size(); ++c) {
        p.weights[c] =
            lambda >= 1.0 ? static_cast<double>(c) : (1.0 - std::pow(lambda, static_cast<double>(c))) / (1.0 - lambda);
    }
    return p;
}

PairIntent select(const ModelSet& models, std::span<const double> ll, int symbol_count) {
    PairIntent r;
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

void check_remap(std::span<const std::int32_t> from, std::size_t old_agents) {
    std::vector<std::uint8_t> seen(old_agents, 0);
    for (std::size_t i = 0; i < from.size(); ++i) {
        if (from[i] < 0) continue;
        const auto a = static_cast<std::size_t>(from[i]);
        if (a >= old_agents || seen[a] != 0) {
            throw std::invalid_argument("recognition core: remap gives agent " + std::to_string(i) + " the old index " +
                                        std::to_string(from[i]) +
                                        (a >= old_agents ? ", not an agent of the old layout" : ", given twice"));
        }
        seen[a] = 1;
    }
}

}  // namespace navint::kernels
