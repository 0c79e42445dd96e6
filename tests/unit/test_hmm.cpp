#include "navint/common/random.hpp"
#include "navint/kernels/frame_recognizer.hpp"
#include "navint/kernels/half_state.hpp"
#include "navint/kernels/hmm.hpp"
#include "navint/kernels/random_fleet.hpp"
#include "navint/kernels/recognizer.hpp"
#include "navint/kernels/symbolizer.hpp"
#include "test_shards.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <numbers>
#include <thread>

using namespace navint;
using namespace navint::kernels;

namespace {

HmmModel two_state() {
    HmmModel m;
    m.states = 2;
    m.pi = {0.6, 0.4};
    m.a = {0.7, 0.3, 0.4, 0.6};
    m.b = {0.5, 0.4, 0.1, 0.1, 0.3, 0.6};  // 3 symbols
    return m;
}

ModelSet random_set(int symbols_features_dummy, FilterConfig filter, std::uint64_t seed) {
    (void)symbols_features_dummy;
    ModelSet s;
    s.features = thesis_features();  // 72 symbols
    s.filter = filter;
    s.min_symbols = 1;
    s.threshold_per_symbol = -1e9;
    const int states[] = {2, 3, 5, 4, 6};
    for (int i = 0; i < 5; ++i) {
        s.models.push_back(
            random_model(static_cast<Intention>(i), states[i], s.symbols(), seed + static_cast<std::uint64_t>(i)));
    }
    return s;
}

/// Two cores of `kind` over the same random models (forgetting 0.9), each laid out for `agents`
/// ships: one core stepped two ways, compared.
std::pair<std::unique_ptr<RecognitionCore>, std::unique_ptr<RecognitionCore>> twin_cores(CoreKind kind,
                                                                                         std::uint64_t seed,
                                                                                         std::size_t agents) {
    FilterConfig filter;
    filter.forgetting = 0.9;
    const ModelSet set = random_set(0, filter, seed);
    std::pair cores{make_core(kind, set), make_core(kind, set)};
    cores.first->resize(agents);
    cores.second->resize(agents);
    return cores;
}

}  // namespace

TEST(Forward, MatchesAHandComputedValue) {
    // α1 = π∘B[:,0] = (0.30, 0.04); α2 = (α1 A)∘B[:,2] = (0.226·0.1, 0.114·0.6) = (0.0226, 0.0684)
    const std::vector<int> seq{0, 2};
    EXPECT_NEAR(forward_probability_unscaled(two_state(), 3, seq), 0.0226 + 0.0684, 1e-12);
    EXPECT_NEAR(forward_log_likelihood(two_state(), 3, seq), std::log(0.091), 1e-12);
}

TEST(Forward, ScaledAgreesWithTheFloat64ReferenceOnRandomModels) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        const HmmModel m = random_model(Intention::pass, 2 + static_cast<int>(seed % 5), 7, seed);
        const auto seq = sample(m, 7, 40, seed + 100);
        const double reference = std::log(forward_probability_unscaled(m, 7, seq));
        EXPECT_NEAR(forward_log_likelihood(m, 7, seq), reference, 1e-9 * std::abs(reference)) << seed;
    }
}

TEST(Forward, NeverUnderflowsOverTenThousandSteps) {
    const HmmModel m = random_model(Intention::follow, 4, 72, 3);
    const auto seq = sample(m, 72, 10000, 4);
    EXPECT_EQ(forward_probability_unscaled(m, 72, seq), 0.0);  // the naive product underflows ...
    const double ll = forward_log_likelihood(m, 72, seq);
    EXPECT_TRUE(std::isfinite(ll));  // ... the scaled one does not
    EXPECT_LT(ll, -10000.0);
    EXPECT_GT(ll, -10000.0 * std::log(72.0) * 1.5);
}

TEST(BaumWelch, NeverDecreasesTheLikelihood) {
    const HmmModel truth = random_model(Intention::approach, 3, 6, 11);
    std::vector<Sequence> seqs;
    for (std::uint64_t i = 0; i < 10; ++i) seqs.push_back(sample(truth, 6, 80, 50 + i));
    BaumWelchOptions o;
    o.restarts = 1;
    o.max_iterations = 60;
    o.tolerance = 0.0;
    o.floor = 1e-12;  // a floor re-normalises and may cost a hair of likelihood: keep it negligible here
    const auto result = baum_welch(seqs, Intention::approach, 3, 6, o);
    ASSERT_GT(result.history.size(), 10U);
    for (std::size_t i = 1; i < result.history.size(); ++i) {
        EXPECT_GE(result.history[i], result.history[i - 1] - 1e-6 * std::abs(result.history[i - 1]))
            << "iteration " << i;
    }
}

TEST(BaumWelch, RecoversAKnownTwoStateModel) {
    HmmModel truth;
    truth.states = 2;
    truth.pi = {0.5, 0.5};
    truth.a = {0.95, 0.05, 0.05, 0.95};
    truth.b = {0.9, 0.1, 0.2, 0.8};
    std::vector<Sequence> seqs;
    for (std::uint64_t i = 0; i < 20; ++i) seqs.push_back(sample(truth, 2, 200, 900 + i));
    BaumWelchOptions o;
    o.restarts = 3;
    const auto r = baum_welch(seqs, Intention::pass, 2, 2, o);
    // States may come out in either order.
    const bool swapped = r.model.b[0] < r.model.b[2];
    const auto s = [&](int i) { return swapped ? 1 - i : i; };
    EXPECT_NEAR(r.model.b[static_cast<std::size_t>(s(0)) * 2 + 0], 0.9, 0.05);
    EXPECT_NEAR(r.model.b[static_cast<std::size_t>(s(1)) * 2 + 1], 0.8, 0.05);
    EXPECT_NEAR(r.model.a[static_cast<std::size_t>(s(0)) * 2 + static_cast<std::size_t>(s(0))], 0.95, 0.03);
    EXPECT_NEAR(r.model.a[static_cast<std::size_t>(s(1)) * 2 + static_cast<std::size_t>(s(1))], 0.95, 0.03);
}

TEST(BaumWelch, CrossValidationPrefersEnoughStates) {
    // Three sticky states, each emitting mostly its own pair of symbols: one state cannot explain it.
    HmmModel truth;
    truth.states = 3;
    truth.pi = {1.0 / 3, 1.0 / 3, 1.0 / 3};
    truth.a = {0.9, 0.05, 0.05, 0.05, 0.9, 0.05, 0.05, 0.05, 0.9};
    truth.b.assign(3 * 8, 0.2 / 6.0);
    for (std::size_t i = 0; i < 3; ++i) truth.b[i * 8 + 2 * i] = truth.b[i * 8 + 2 * i + 1] = 0.4;
    std::vector<Sequence> seqs;
    for (std::uint64_t i = 0; i < 12; ++i) seqs.push_back(sample(truth, 8, 100, 300 + i));
    const int candidates[] = {1, 3};
    BaumWelchOptions o;
    o.restarts = 2;
    const auto cv = cross_validate_states(seqs, Intention::intercept, 8, candidates, 3, o);
    ASSERT_EQ(cv.mean_log_likelihood_per_symbol.size(), 2U);
    EXPECT_EQ(cv.best_states, 3);
}

TEST(Symbolizer, EachEvidenceVariable) {
    const Kinematics t0{{0, 0}, 0.0, 5.0};
    const Kinematics t1{{0, 10}, 0.0, 5.0};
    // An actor 1 km east heading west toward the target, closing.
    const Kinematics a0{{1000, 0}, deg_to_rad(270.0), 8.0};
    const Kinematics a1{{984, 0}, deg_to_rad(270.0), 8.0};
    auto value = [&](Feature f, const Kinematics& x0, const Kinematics& x1) {
        return feature_value({f, default_threshold(f)}, x0, t0, x1, t1);
    };
    EXPECT_EQ(value(Feature::distance_trend, a0, a1), 1);  // decreasing
    EXPECT_EQ(value(Feature::distance_trend, a1, a0), 0);  // increasing (time reversed)
    EXPECT_EQ(value(Feature::distance_trend, a0, a0), 2);  // only the target moved, 10 m across the line: ~0.05 m
    EXPECT_EQ(value(Feature::actor_faces_target, a0, a1), 1);
    EXPECT_EQ(value(Feature::target_faces_actor, a0, a1), 0);  // the target heads north, the actor is east
    EXPECT_EQ(value(Feature::headings_alike, a0, a1), 0);
    EXPECT_EQ(value(Feature::relative_speed, a0, a1), 0);     // faster
    EXPECT_EQ(value(Feature::target_aspect, a0, a1), 1);      // starboard of the target
    EXPECT_EQ(value(Feature::actor_speed_trend, a0, a1), 2);  // holding 8 m/s
    const Kinematics faster{{983, 0}, deg_to_rad(270.0), 8.6};
    const Kinematics slower{{985, 0}, deg_to_rad(270.0), 7.4};
    EXPECT_EQ(value(Feature::actor_speed_trend, a0, faster), 0);  // speeding up by 0.6 m/s, over the 0.5 default
    EXPECT_EQ(value(Feature::actor_speed_trend, a0, slower), 1);  // slowing down
    EXPECT_EQ(feature_value({Feature::actor_speed_trend, 1.0}, a0, t0, faster, t1), 2);  // within a 1 m/s threshold
    const Kinematics target_faster{{0, 10}, 0.0, 6.0};  // the target's own change is not the actor's
    EXPECT_EQ(feature_value({Feature::actor_speed_trend, 0.5}, a0, t0, a1, target_faster), 2);
    // Bearing from the actor to the target turns as the target moves north: from 270° toward 270.6°.
    EXPECT_EQ(value(Feature::bearing_trend, a0, a1), 0);
    const auto thesis = thesis_features();
    const int symbol = symbolize(thesis, a0, t0, a1, t1);
    EXPECT_EQ(symbol, (((1 * 3 + 0) * 2 + 1) * 2 + 0) * 2 + 0);
    EXPECT_LT(symbol, 72);
}

TEST(Symbolizer, ClosestApproachInMetresIsWhatTheEvidenceVariableThresholds) {
    // By hand: the target lies still at the origin; the actor 1 km west, 100 m north, heading east
    // at 10 m/s passes 100 m off it in 100 s; heading west it is opening.
    const Kinematics target{{0, 0}, 0.0, 0.0};
    const auto east = closest_approach_m({{-1000, 100}, deg_to_rad(90.0), 10.0}, target);
    ASSERT_TRUE(east.has_value());
    EXPECT_NEAR(*east, 100.0, 1e-9);
    EXPECT_FALSE(closest_approach_m({{-1000, 100}, deg_to_rad(270.0), 10.0}, target).has_value());
    EXPECT_FALSE(closest_approach_m({{-1000, 100}, 0.0, 0.0}, target).has_value()) << "no relative motion";
    // Random pairs: the evidence variable's value is the distance against its threshold (0 below it,
    // 1 below ten times it, 2 beyond or opening), so the trace's metres and the symbols agree.
    SplitMix64 rng(17);
    int near = 0, collision = 0;
    for (int i = 0; i < 20000; ++i) {
        const Kinematics t{
            {rng.uniform(-3000.0, 3000.0), rng.uniform(-3000.0, 3000.0)}, rng.uniform(0.0, 6.3), rng.uniform(0.0, 8.0)};
        const Kinematics a{{0, 0}, rng.uniform(0.0, 6.3), rng.uniform(0.0, 12.0)};
        const double threshold = 200.0;
        const int value = feature_value({Feature::closest_approach, threshold}, a, t, a, t);
        const auto cpa = closest_approach_m(a, t);
        const int expected = !cpa ? 2 : *cpa < threshold ? 0 : *cpa < 10.0 * threshold ? 1 : 2;
        ASSERT_EQ(value, expected) << "pair " << i << ", cpa " << cpa.value_or(-1.0);
        near += value == 1;
        collision += value == 0;
    }
    EXPECT_GT(near, 100);
    EXPECT_GT(collision, 100);
}

TEST(Symbolizer, ConstantDistanceWithinTheThreshold) {
    const Kinematics t0{{0, 0}, 0.0, 5.0};
    const Kinematics t1{{0, 10}, 0.0, 5.0};
    const Kinematics a0{{0, -300}, 0.0, 5.0};  // following 300 m astern at the same speed
    const Kinematics a1{{0, -290}, 0.0, 5.0};
    EXPECT_EQ(feature_value({Feature::distance_trend, 5.0}, a0, t0, a1, t1), 2);
    EXPECT_EQ(feature_value({Feature::bearing_trend, 0.5}, a0, t0, a1, t1), 2);
    EXPECT_EQ(feature_value({Feature::headings_alike, 45.0}, a0, t0, a1, t1), 1);
    EXPECT_EQ(feature_value({Feature::target_aspect, 0.0}, a0, t0, a1, t1), 2);  // astern
}

TEST(Cores, BatchedAndSerialAgree) {
    // Window, forgetting, forgetting with a switching margin small enough to bind often, and with a
    // wider one and a manoeuvre margin (turns of more than 8°: the fleet turns up to 11.5°).
    const std::pair<double, double> margins[] = {{-1.0, 0.0}, {0.0, 0.0}, {3.0, 0.0}, {8.0, 2.0}};
    constexpr std::size_t kAgents = 23;  // 506 pairs: not a multiple of anything
    for (const auto& [margin, manoeuvre] : margins) {
        FilterConfig filter;
        filter.mode = margin < 0.0 ? FilterConfig::Mode::window : FilterConfig::Mode::forgetting;
        filter.window_symbols = 12;
        filter.forgetting = 0.9;
        filter.switch_margin = std::max(margin, 0.0);
        filter.manoeuvre_margin = manoeuvre;
        filter.manoeuvre_turn_deg = 8.0;
        filter.manoeuvre_min_symbols = 2;
        // The batched core holds α in half precision between steps (the serial one in double): each
        // step's log-likelihood is off by at most ~2⁻¹¹ from that, summed over the forgetting's
        // 1/(1 − λ) = 10 steps of memory. The window recomputes α in float at every step.
        const double held = filter.mode == FilterConfig::Mode::window ? 0.0 : 10.0 / 2048.0;
        int ties = 0;           // selections that differ at a tie
        int clamped = 0;        // pairs whose lowest score sits at the margin
        int manoeuvre_cut = 0;  // pairs whose lowest score sits at the manoeuvre margin
        ModelSet set = random_set(0, filter, 77);
        set.max_range_m = 3000.0;       // some pairs out of range: they forget
        set.min_actor_speed_mps = 1.0;  // some actors too slow: not observed
        auto serial = make_core(CoreKind::serial, set);
        auto cpu = make_core(CoreKind::cpu, set);
        serial->resize(kAgents);
        cpu->resize(kAgents);
        RandomFleet fleet(kAgents, 4000.0, 5);
        std::vector<std::uint8_t> mask(serial->pairs());
        int recognized = 0;
        for (int t = 0; t < 40; ++t) {
            const std::vector<pair_math::Ship> before(fleet.ships().begin(), fleet.ships().end());
            fleet.advance(2.0);
            for (std::size_t p = 0; p < mask.size(); ++p) mask[p] = (p + static_cast<std::size_t>(t)) % 7 != 0;
            if (t == 25) {  // a shard's actors from here on
                std::vector<std::uint8_t> actors(kAgents);
                for (std::size_t i = 0; i < kAgents; ++i) actors[i] = i % 3 != 1;
                serial->set_actors(actors);
                cpu->set_actors(actors);
            }
            const auto a = serial->step(before, fleet.ships(), mask);
            const std::vector<RecognizedPair> a_copy(a.begin(), a.end());
            const auto b = cpu->step(before, fleet.ships(), mask);
            std::vector<bool> turned(kAgents);  // a turn of more than 8° at this step
            for (std::size_t i = 0; i < kAgents; ++i) {
                const pair_math::Ship& was = before[i];
                const pair_math::Ship& is = fleet.ships()[i];
                turned[i] = was.hx * is.hx + was.hy * is.hy < std::cos(8.0 * std::numbers::pi / 180.0);
            }
            for (std::size_t p = 0; p < serial->pairs(); ++p) {
                ASSERT_EQ(serial->symbol(p), cpu->symbol(p)) << "pair " << p << " step " << t;
                ASSERT_EQ(serial->symbol_count(p), cpu->symbol_count(p));
                const auto la = serial->log_likelihoods(p);
                const auto lb = cpu->log_likelihoods(p);
                ASSERT_EQ(la.size(), lb.size());
                for (std::size_t m = 0; m < la.size(); ++m)
                    ASSERT_NEAR(la[m], lb[m], held + 1e-5 * std::max(1.0, std::abs(la[m]))) << "pair " << p;
                if (filter.switch_margin > 0.0 && !la.empty()) {
                    const auto [lo, hi] = std::minmax_element(la.begin(), la.end());
                    ASSERT_GE(*lo, *hi - filter.switch_margin - 1e-9) << "a score below the margin, pair " << p;
                    clamped += *lo <= *hi - filter.switch_margin + 1e-9 && serial->symbol_count(p) > 0 ? 1 : 0;
                }
                if (filter.manoeuvre_margin > 0.0 && !la.empty() && serial->symbol(p) >= 0) {
                    const auto [lo, hi] = std::minmax_element(la.begin(), la.end());
                    const std::size_t actor = pair_agents(kAgents, p).first;
                    if (turned[actor] && serial->symbol_count(p) - 1 >= filter.manoeuvre_min_symbols) {
                        ASSERT_GE(*lo, *hi - filter.manoeuvre_margin - 1e-9) << "a turn's step kept a wider spread";
                        manoeuvre_cut += *lo <= *hi - filter.manoeuvre_margin + 1e-9 ? 1 : 0;
                    }
                }
            }
            ASSERT_EQ(a_copy.size(), b.size()) << "step " << t;
            for (std::size_t i = 0; i < b.size(); ++i) {
                ASSERT_EQ(a_copy[i].pair, b[i].pair);
                EXPECT_NEAR(a_copy[i].confidence(), b[i].confidence(), 1e-4 + held / 2.0);  // softmax: ≤ ½ per nat
                if (a_copy[i].model == b[i].model) continue;
                // Only a tie within the held state's precision may select the other model.
                const auto ll = serial->log_likelihoods(b[i].pair);
                EXPECT_NEAR(ll[static_cast<std::size_t>(a_copy[i].model)], ll[static_cast<std::size_t>(b[i].model)],
                            2.0 * held)
                    << "pair " << b[i].pair << " step " << t << ": another model selected, not at a tie";
                ++ties;
            }
            recognized += static_cast<int>(b.size());
        }
        EXPECT_GT(recognized, 0) << "nothing recognized: the comparison of selections would be empty";
        EXPECT_LE(ties * 200, recognized) << "ties that select another model: at most one in 200";
        if (filter.switch_margin > 0.0) {
            EXPECT_GT(clamped, 0) << "the switching margin never bound";
        }
        if (filter.manoeuvre_margin > 0.0) {
            EXPECT_GT(manoeuvre_cut, 0) << "the manoeuvre margin never bound";
        }
    }
}

TEST(Cores, TheCpuCoresTwoBuildsAgreeBitForBit) {
    // The hot loop's baseline x86-64 build (half_state.hpp's conversions, separate multiplies and
    // adds where the CPU has no FMA) and its x86-64-v3 build (F16C, FMA): the same α, scores and
    // selections, in the forgetting filter (with a manoeuvre margin) and the window.
    if (cpu_build() != CpuBuild::x86_64_v3) GTEST_SKIP() << "this processor or build has no x86-64-v3 hot loop";
    for (const bool window : {false, true}) {
        FilterConfig filter;
        filter.mode = window ? FilterConfig::Mode::window : FilterConfig::Mode::forgetting;
        filter.window_symbols = 8;
        filter.forgetting = 0.9;
        filter.manoeuvre_margin = window ? 0.0 : 3.0;
        filter.manoeuvre_turn_deg = 8.0;
        const ModelSet set = random_set(0, filter, 29);
        auto v3 = make_core(CoreKind::cpu, set);
        auto base = make_core(CoreKind::cpu, set);
        constexpr std::size_t kAgents = 40;
        v3->resize(kAgents);
        base->resize(kAgents);
        RandomFleet fleet(kAgents, 3000.0, 9);
        for (int t = 0; t < 20; ++t) {
            const std::vector<pair_math::Ship> before(fleet.ships().begin(), fleet.ships().end());
            fleet.advance(2.0);
            v3->step(before, fleet.ships(), {});
            set_cpu_build(CpuBuild::baseline);
            ASSERT_EQ(cpu_build(), CpuBuild::baseline);
            base->step(before, fleet.ships(), {});
            set_cpu_build(CpuBuild::x86_64_v3);
            const auto a = v3->all_results();
            const auto b = base->all_results();
            for (std::size_t p = 0; p < a.size(); ++p) {
                ASSERT_EQ(a[p].model, b[p].model) << "pair " << p << " step " << t;
                ASSERT_EQ(a[p].confidence, b[p].confidence) << "pair " << p << " step " << t;
                ASSERT_EQ(v3->log_likelihoods(p), base->log_likelihoods(p)) << "pair " << p << " step " << t;
            }
        }
    }
}

TEST(HalfState, RoundsToNearestEvenAsTheIeeeConversionDoes) {
    // Against GCC's _Float16 conversion (IEEE, nearest even): every 997th bit pattern of the
    // non-negative floats below 65520, and every float within a few units of the last place of a
    // half's value or of a midpoint between two (where rounding decides), normal and subnormal.
    const auto expect_same = [](std::uint32_t f) {
        const float x = std::bit_cast<float>(f);
        ASSERT_EQ(half_bits(x), std::bit_cast<std::uint16_t>(static_cast<_Float16>(x)))
            << "float bits " << std::hex << f;
    };
    for (std::uint32_t f = 0; f < 0x477FF000U; f += 997U) ASSERT_NO_FATAL_FAILURE(expect_same(f));
    for (std::uint32_t h = 0; h < 0x7BFFU; ++h) {
        const float v = static_cast<float>(std::bit_cast<_Float16>(static_cast<std::uint16_t>(h)));
        const float next = static_cast<float>(std::bit_cast<_Float16>(static_cast<std::uint16_t>(h + 1)));
        const auto mid = std::bit_cast<std::uint32_t>(v + (next - v) / 2.0F);  // exact: a half has 11 bits
        for (std::uint32_t d = 0; d < 3; ++d) {
            ASSERT_NO_FATAL_FAILURE(expect_same(mid + d));
            if (mid >= d) {
                ASSERT_NO_FATAL_FAILURE(expect_same(mid - d));
            }
            ASSERT_NO_FATAL_FAILURE(expect_same(std::bit_cast<std::uint32_t>(v) + d));
        }
    }
}

TEST(HalfState, EveryNonNegativeHalfReadsBackToItsValue) {
    for (std::uint32_t h = 0; h < 0x7C00U; ++h) {  // zero, subnormals, normals; not infinity or NaN
        const auto bits = static_cast<std::uint16_t>(h);
        const float v = half_value(bits);
        ASSERT_EQ(std::bit_cast<std::uint32_t>(v),
                  std::bit_cast<std::uint32_t>(static_cast<float>(std::bit_cast<_Float16>(bits))))
            << "half bits " << std::hex << h;
        ASSERT_EQ(half_bits(v), bits) << "half bits " << std::hex << h;
    }
}

TEST(Cores, TheBatchedCoreHoldsItsFilterStateInHalfPrecision) {
    // Two steps of one pair by hand, in the batched core's float operations: the second step's
    // score is what α rounded to the nearest half after the first gives (as the CUDA core holds
    // it), not what float α would.
    FilterConfig filter;
    filter.mode = FilterConfig::Mode::forgetting;
    filter.forgetting = 0.9;
    const ModelSet set = random_set(0, filter, 11);
    auto cpu = make_core(CoreKind::cpu, set);
    cpu->resize(2);
    RandomFleet fleet(2, 1500.0, 3);
    int symbols[2] = {-1, -1};
    for (int& s : symbols) {
        const std::vector<pair_math::Ship> before(fleet.ships().begin(), fleet.ships().end());
        fleet.advance(2.0);
        cpu->step(before, fleet.ships(), {});
        s = cpu->symbol(0);
        ASSERT_GE(s, 0);
    }
    const auto got = cpu->log_likelihoods(0);
    const auto k = static_cast<std::size_t>(set.symbols());
    int told_apart = 0;
    for (std::size_t m = 0; m < set.models.size(); ++m) {
        const HmmModel& h = set.models[m];
        const auto n = static_cast<std::size_t>(h.states);
        const auto b = [&](std::size_t j, int symbol) {
            return static_cast<float>(h.b[j * k + static_cast<std::size_t>(symbol)]);
        };
        std::vector<float> alpha(n);
        float c1 = 0.0F;
        for (std::size_t j = 0; j < n; ++j) c1 += alpha[j] = static_cast<float>(h.pi[j]) * b(j, symbols[0]);
        const float inv = 1.0F / c1;
        for (float& x : alpha) x *= inv;
        const auto second = [&](bool half) {
            float c2 = 0.0F;
            for (std::size_t j = 0; j < n; ++j) {
                float next = 0.0F;
                for (std::size_t i = 0; i < n; ++i) {
                    const float held = half ? static_cast<float>(static_cast<_Float16>(alpha[i])) : alpha[i];
                    next = std::fma(held, static_cast<float>(h.a[i * n + j]), next);
                }
                c2 += next * b(j, symbols[1]);
            }
            return static_cast<float>(filter.forgetting) * std::log(c1) + std::log(c2);
        };
        EXPECT_NEAR(got[m], second(true), 1e-6 * std::abs(got[m])) << "model " << m;
        told_apart += std::abs(second(true) - second(false)) > 1e-5 * std::abs(got[m]) ? 1 : 0;
    }
    EXPECT_GT(told_apart, 0) << "half and float α gave the same scores: the test tells nothing";
}

TEST(FrameRecognizer, SaysAtWhichStepsTheManoeuvreMarginHeldAPair) {
    // Ship 2 steams north at 5 m/s past ship 1, lying still 2 km east; a symbol step every 2 s.
    // It turns 30° at 4 s (its pair's second step: too young), 90° at 14 s, speeds up 2 m/s at 20 s.
    const auto bound_at = [](double manoeuvre_margin) {
        FilterConfig filter;
        filter.mode = FilterConfig::Mode::forgetting;
        filter.manoeuvre_margin = manoeuvre_margin;  // turns over 20°, speed changes over 1 m/s, 3 symbols before
        ModelSet models = random_set(0, filter, 7);
        models.symbol_period_s = 2.0;
        FrameRecognizer recognizer(models, CoreKind::cpu);
        AgentSample actor{2, {{0.0, 0.0}, 0.0, 5.0}};
        const AgentSample target{1, {{2000.0, 0.0}, 0.0, 0.0}};
        std::vector<double> bound;
        for (int t = 0; t <= 24; t += 2) {
            if (t == 4) actor.kinematics.heading_rad = deg_to_rad(30.0);
            if (t == 14) actor.kinematics.heading_rad = deg_to_rad(120.0);
            if (t == 20) actor.kinematics.speed_mps = 7.0;
            const std::vector<AgentSample> agents{actor, target};
            EXPECT_EQ(recognizer.observe(t, agents), t > 0) << t;
            if (recognizer.manoeuvre_margin_bound(2, 1)) bound.push_back(t);
            EXPECT_FALSE(recognizer.manoeuvre_margin_bound(1, 2)) << "ship 1 lies still: no symbol";
            const double h = actor.kinematics.heading_rad;
            actor.kinematics.position.x_m += 2.0 * actor.kinematics.speed_mps * std::sin(h);
            actor.kinematics.position.y_m += 2.0 * actor.kinematics.speed_mps * std::cos(h);
        }
        return bound;
    };
    EXPECT_EQ(bound_at(3.0), (std::vector<double>{14.0, 20.0}));
    EXPECT_TRUE(bound_at(0.0).empty()) << "no manoeuvre margin";
}

TEST(FrameRecognizer, SymbolStepsFallAtThePhasePastEachPeriod) {
    FilterConfig filter;
    filter.mode = FilterConfig::Mode::forgetting;
    ModelSet models = random_set(0, filter, 7);
    models.symbol_period_s = 2.0;
    const std::vector<AgentSample> agents{{1, {{0.0, 0.0}, 0.0, 5.0}}, {2, {{500.0, 0.0}, 0.0, 5.0}}};
    const auto steps_with = [&](double phase_s) {
        FrameRecognizer recognizer(models, CoreKind::cpu);
        recognizer.set_symbol_phase(phase_s);
        EXPECT_EQ(recognizer.symbol_phase(), phase_s);
        std::vector<double> steps;
        for (int frame = 3; frame <= 30; ++frame) {  // 0.3 to 3.0 s, a frame every 0.1 s; starts late
            const double t = frame / 10.0;
            if (recognizer.observe(t, agents)) steps.push_back(t);
        }
        return steps;
    };
    // The first frame (0.3 s) only starts the layout; steps then at each phase + k × 2 s after it.
    EXPECT_EQ(steps_with(0.0), (std::vector<double>{2.0}));
    EXPECT_EQ(steps_with(0.5), (std::vector<double>{0.5, 2.5}));
    EXPECT_EQ(steps_with(1.5), (std::vector<double>{1.5}));

    FrameRecognizer recognizer(models, CoreKind::cpu);
    EXPECT_THROW(recognizer.set_symbol_phase(2.0), std::invalid_argument) << "not less than the period";
    EXPECT_THROW(recognizer.set_symbol_phase(-0.5), std::invalid_argument);
    recognizer.observe(0.0, agents);
    EXPECT_THROW(recognizer.set_symbol_phase(1.0), std::invalid_argument) << "after the first frame";
}

TEST(Cores, PairIndexingRoundTrips) {
    for (std::size_t n : {2U, 3U, 17U}) {
        std::size_t expected = 0;
        for (std::size_t a = 0; a < n; ++a) {
            for (std::size_t t = 0; t < n; ++t) {
                if (a == t) continue;
                ASSERT_EQ(pair_index(n, a, t), expected);
                ASSERT_EQ(pair_agents(n, expected), std::pair(a, t));
                ++expected;
            }
        }
    }
}

// A shard's actor flags are a mask of whole rows, handed over once instead of every step; resize
// clears them.
TEST(Cores, ActorFlagsAreARowMask) {
    for (const CoreKind kind : {CoreKind::serial, CoreKind::cpu}) {
        constexpr std::size_t kAgents = 19;
        auto [flagged, masked] = twin_cores(kind, 91, kAgents);
        const std::vector<std::uint8_t> actors = test_support::shard_actors(kAgents, 2, 4);
        flagged->set_actors(actors);
        EXPECT_THROW(flagged->set_actors(std::vector<std::uint8_t>(kAgents + 1, 1)), std::invalid_argument);
        std::vector<std::uint8_t> rows(masked->pairs());
        for (std::size_t p = 0; p < rows.size(); ++p) rows[p] = actors[pair_agents(kAgents, p).first];
        RandomFleet fleet(kAgents, 3000.0, 9);
        std::size_t recognized = 0;
        for (int t = 0; t < 20; ++t) {
            const std::vector<pair_math::Ship> before(fleet.ships().begin(), fleet.ships().end());
            fleet.advance(2.0);
            const auto a = flagged->step(before, fleet.ships());
            const std::vector<RecognizedPair> a_copy(a.begin(), a.end());
            const auto b = masked->step(before, fleet.ships(), rows);
            ASSERT_EQ(a_copy.size(), b.size()) << to_string(kind) << " step " << t;
            for (std::size_t i = 0; i < b.size(); ++i) {
                ASSERT_EQ(a_copy[i].pair, b[i].pair);
                ASSERT_EQ(a_copy[i].model, b[i].model);
                EXPECT_TRUE(actors[pair_agents(kAgents, b[i].pair).first]) << "an actor left out was recognized";
            }
            ASSERT_EQ(flagged->all_symbols(), masked->all_symbols());
            recognized += b.size();
        }
        EXPECT_GT(recognized, 0U) << to_string(kind);
        flagged->resize(kAgents);  // the flags go with the layout
        masked->resize(kAgents);
        const std::vector<pair_math::Ship> before(fleet.ships().begin(), fleet.ships().end());
        fleet.advance(2.0);
        flagged->step(before, fleet.ships());
        masked->step(before, fleet.ships());
        EXPECT_EQ(flagged->all_symbols(), masked->all_symbols()) << to_string(kind) << ": flags kept after resize";
    }
}

// step_listed (the pairs observed as a list of pair indices, as with local views) is step() over
// the mask of the same pairs: the list in any order and with repeats, an empty list (no pair
// observed), a list with an index past the pairs refused and the core stepping on as before.
TEST(Cores, AListOfPairsObservedIsTheStepOverTheirMask) {
    for (const CoreKind kind : {CoreKind::serial, CoreKind::cpu}) {
        constexpr std::size_t kAgents = 23;
        auto [listed, masked] = twin_cores(kind, 95, kAgents);
        RandomFleet fleet(kAgents, 3000.0, 13);
        std::size_t recognized = 0, unobserved_with_history = 0;
        for (int t = 0; t < 24; ++t) {
            const std::vector<pair_math::Ship> before(fleet.ships().begin(), fleet.ships().end());
            fleet.advance(2.0);
            std::vector<std::uint8_t> mask(masked->pairs(), 0);
            for (std::size_t p = 0; p < mask.size(); ++p) {  // every sixth step nothing is observed
                mask[p] = t % 6 != 5 && (p * 13 + static_cast<std::size_t>(t) * 5) % 7 < 3 ? 1 : 0;
            }
            const std::vector<std::uint32_t> list = test_support::listed_pairs(mask);
            if (t == 7) {
                std::vector<std::uint32_t> bad = list;
                bad.push_back(static_cast<std::uint32_t>(listed->pairs()));
                EXPECT_THROW(listed->step_listed(before, fleet.ships(), bad), std::invalid_argument) << to_string(kind);
            }
            const auto a = listed->step_listed(before, fleet.ships(), list);
            const std::vector<RecognizedPair> a_copy(a.begin(), a.end());
            const auto b = masked->step(before, fleet.ships(), mask);
            ASSERT_EQ(a_copy.size(), b.size()) << to_string(kind) << " step " << t;
            for (std::size_t i = 0; i < b.size(); ++i) {
                ASSERT_EQ(a_copy[i].pair, b[i].pair) << to_string(kind) << " step " << t;
                ASSERT_EQ(a_copy[i].model, b[i].model) << to_string(kind) << " step " << t;
                ASSERT_EQ(a_copy[i].confidence_q, b[i].confidence_q) << to_string(kind) << " step " << t;
                if (mask[b[i].pair] == 0) ++unobserved_with_history;
            }
            ASSERT_EQ(listed->all_symbols(), masked->all_symbols()) << to_string(kind) << " step " << t;
            recognized += b.size();
        }
        EXPECT_GT(recognized, 0U) << to_string(kind);
        EXPECT_GT(unobserved_with_history, 0U) << to_string(kind) << ": no pair kept a result while not observed";
    }
}

// A shard's cpu core holds state for its actors' rows only (given them before its first step), and
// when the actors change it keeps every row with a history: what it recognizes is, step by step,
// what the serial core (which holds every pair) recognizes with the same flags.
TEST(Cores, AShardsCpuCoreHoldsOnlyItsRowsAndAgreesWithTheSerialOneAsTheyChange) {
    FilterConfig filter;
    filter.forgetting = 0.9;
    const ModelSet set = random_set(0, filter, 93);
    constexpr std::size_t kAgents = 24;
    auto full = make_core(CoreKind::cpu, set);
    full->resize(kAgents);
    auto cpu = make_core(CoreKind::cpu, set);
    auto serial = make_core(CoreKind::serial, set);
    cpu->resize(kAgents);
    serial->resize(kAgents);
    RandomFleet fleet(kAgents, 3000.0, 11);
    std::size_t recognized = 0;
    for (int t = 0; t < 36; ++t) {
        if (const auto actors = test_support::shard_change_at(t, kAgents)) {
            const auto held_cpu = test_support::models_of(cpu->all_results()),
                       held_serial = test_support::models_of(serial->all_results());
            cpu->set_actors(*actors);
            serial->set_actors(*actors);
            // What the last step recognized stands across the change of the rows held.
            ASSERT_EQ(test_support::models_of(cpu->all_results()), held_cpu) << "step " << t;
            ASSERT_EQ(test_support::models_of(serial->all_results()), held_serial) << "step " << t;
        }
        const std::vector<pair_math::Ship> before(fleet.ships().begin(), fleet.ships().end());
        fleet.advance(2.0);
        full->step(before, fleet.ships());
        const auto a = serial->step(before, fleet.ships());
        const std::vector<RecognizedPair> a_copy(a.begin(), a.end());
        const auto b = cpu->step(before, fleet.ships());
        if (t == 0) {
            EXPECT_GT(cpu->host_bytes(), 0U);
            EXPECT_LE(cpu->host_bytes(), full->host_bytes() / 4 + 64)
                << "a quarter of the actors: a quarter of the state (or less)";
        }
        ASSERT_EQ(a_copy.size(), b.size()) << "step " << t;
        for (std::size_t i = 0; i < b.size(); ++i) {
            ASSERT_EQ(a_copy[i].pair, b[i].pair) << "step " << t;
            ASSERT_EQ(a_copy[i].model, b[i].model);
            EXPECT_NEAR(a_copy[i].confidence(), b[i].confidence(), 1e-4);
        }
        ASSERT_EQ(serial->all_symbols(), cpu->all_symbols()) << "step " << t;
        const auto ra = serial->all_results(), rb = cpu->all_results();
        ASSERT_EQ(ra.size(), rb.size());
        for (std::size_t p = 0; p < ra.size(); ++p) {
            ASSERT_EQ(ra[p].pair, rb[p].pair);
            ASSERT_EQ(ra[p].model, rb[p].model) << "pair " << p << " step " << t;
            ASSERT_EQ(serial->symbol_count(p), cpu->symbol_count(p)) << "pair " << p << " step " << t;
            const auto la = serial->log_likelihoods(p), lb = cpu->log_likelihoods(p);
            ASSERT_EQ(la.size(), lb.size());
            for (std::size_t m = 0; m < la.size(); ++m)
                ASSERT_NEAR(la[m], lb[m], 1e-5 * std::max(1.0, std::abs(la[m]))) << "pair " << p;
        }
        recognized += b.size();
    }
    EXPECT_GT(recognized, 0U);
    EXPECT_EQ(cpu->host_bytes(), full->host_bytes()) << "every actor again: every row held";
    EXPECT_THROW(cpu->symbol(cpu->pairs()), std::out_of_range);
}

// A step hands out 8 bytes a pair with an intention: the pair, the model and the confidence to
// 1/65535, rounded to nearest (even at a tie); each core's list is its every-pair results so.
TEST(Cores, AStepsListIsEachResultInEightBytes) {
    EXPECT_EQ(quantize_confidence(0.0F), 0U);
    EXPECT_EQ(quantize_confidence(1.0F), 65535U);
    EXPECT_EQ(quantize_confidence(0.5F), 32768U);  // 32767.5: to the even neighbour
    EXPECT_EQ(quantize_confidence(2.0F / 65535.0F), 2U);
    SplitMix64 rng(5);
    for (int i = 0; i < 100000; ++i) {
        const auto c = static_cast<float>(rng.uniform(0.0, 1.0));
        const RecognizedPair r{7, 3, quantize_confidence(c)};
        ASSERT_LE(std::abs(r.confidence() - c), 0.5F / 65535.0F + 1e-7F) << c;
        ASSERT_EQ(r.result().model, 3);
    }
    FilterConfig filter;
    filter.forgetting = 0.9;
    const ModelSet set = random_set(0, filter, 41);
    for (const CoreKind kind : {CoreKind::serial, CoreKind::cpu}) {
        auto core = make_core(kind, set);
        constexpr std::size_t kAgents = 20;
        core->resize(kAgents);
        RandomFleet fleet(kAgents, 3000.0, 3);
        std::size_t listed = 0;
        for (int t = 0; t < 12; ++t) {
            const std::vector<pair_math::Ship> before(fleet.ships().begin(), fleet.ships().end());
            fleet.advance(2.0);
            const auto list = core->step(before, fleet.ships());
            const auto all = core->all_results();
            std::size_t i = 0;
            for (const PairIntent& r : all) {
                if (r.model < 0) continue;
                ASSERT_LT(i, list.size()) << to_string(kind) << " step " << t;
                ASSERT_EQ(list[i].pair, r.pair);
                ASSERT_EQ(list[i].model, r.model);
                ASSERT_EQ(list[i].confidence_q, quantize_confidence(r.confidence));
                ++i;
            }
            ASSERT_EQ(i, list.size()) << to_string(kind) << " step " << t << ": a listed pair without a result";
            listed += list.size();
        }
        EXPECT_GT(listed, 0U) << to_string(kind);
    }
}

// The services step the core on a worker thread of their own; OpenMP's omp_set_num_threads() would
// have set the count of the thread that called it only (the worker used one thread per core).
TEST(Cores, ThreadCountHoldsOnEveryThread) {
    set_cpu_threads(1);
    int seen = 0;
    std::thread([&seen] { seen = cpu_threads(); }).join();
    EXPECT_EQ(seen, 1);
    set_cpu_threads(3);
    std::thread([&seen] { seen = cpu_threads(); }).join();
    EXPECT_EQ(seen, 3);
    set_cpu_threads(0);  // one per core
    std::thread([&seen] { seen = cpu_threads(); }).join();
    EXPECT_GE(seen, 1);
    EXPECT_EQ(seen, cpu_threads());
}

TEST(Selection, PicksTheMostLikelyOrNone) {
    ModelSet set;
    set.features = thesis_features();
    set.min_symbols = 3;
    set.threshold_per_symbol = -3.0;
    set.filter.window_symbols = 10;
    const std::vector<double> ll{-20.0, -12.0, -30.0};
    EXPECT_EQ(select(set, ll, 2).model, -1);  // too few symbols
    const auto r = select(set, ll, 10);
    EXPECT_EQ(r.model, 1);
    EXPECT_NEAR(r.confidence, 1.0 / (1.0 + std::exp(-8.0) + std::exp(-18.0)), 1e-6);
    EXPECT_EQ(select(set, std::vector<double>{-40.0, -35.0}, 10).model, -1);  // -3.5 per symbol: below the threshold
    // A background model that wins means no intention.
    set.models.resize(3);
    set.models[1].background = true;
    EXPECT_EQ(select(set, ll, 10).model, -1);
    set.models[1].background = false;
    set.models[2].background = true;
    EXPECT_EQ(select(set, ll, 10).model, 1);
}
