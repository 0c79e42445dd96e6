// Parity of the CUDA implementation with the CPU one, on fresh random models and ship states at
// several sizes (pair counts that are not multiples of the block size), in one piece and in chunks.
// Skips, saying why, where no CUDA device answers (CI has none); runs on the GPU machines.

#include "navint/kernels/hmm.hpp"
#include "navint/kernels/random_fleet.hpp"
#include "navint/kernels/recognizer.hpp"
#include "test_shards.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <span>
#include <string>

using namespace navint;
using namespace navint::kernels;

namespace {

/// `count` random models (six, as shipped, unless told; the CUDA core has a kernel of its own for
/// six) over the default evidence variables and the actor's speed trend (7776 symbols), the last the
/// background. A manoeuvre margin, where given, binds at turns of more than 8° (the fleet turns up to 17°).
ModelSet random_models(FilterConfig::Mode mode, std::uint64_t seed, double switch_margin = 0.0,
                       double manoeuvre_margin = 0.0, int count = 6) {
    ModelSet s;
    s.features = {
        {Feature::distance_trend, 5.0},      {Feature::bearing_trend, 0.15},  {Feature::actor_faces_target, 1.0},
        {Feature::target_faces_actor, 30.0}, {Feature::headings_alike, 30.0}, {Feature::target_aspect, 0.0},
        {Feature::closest_approach, 60.0},   {Feature::relative_speed, 2.5},  {Feature::actor_speed_trend, 0.2}};
    s.filter.mode = mode;
    s.filter.window_symbols = 9;
    s.filter.forgetting = 0.95;
    s.filter.switch_margin = switch_margin;
    s.filter.manoeuvre_margin = manoeuvre_margin;
    s.filter.manoeuvre_turn_deg = 8.0;
    s.min_symbols = 2;
    s.threshold_per_symbol = -9.0;  // between random models' typical scores: both outcomes occur
    s.max_range_m = 2500.0;
    s.min_actor_speed_mps = 1.0;
    const int states[] = {6, 5, 6, 3, 6, 4, 2, 5};
    for (int i = 0; i < count; ++i) {
        s.models.push_back(random_model(static_cast<Intention>(i % 5), states[i], s.symbols(),
                                        seed * 31 + static_cast<std::uint64_t>(i)));
    }
    s.models.back().background = true;
    return s;
}

/// One step's results on both cores: every pair's symbol and the compact lists pair by pair, with
/// the scores and counts of every `sampled`-th pair (every pair where `sampled` ≥ the pair count).
/// float32 on both sides, summed in another order: a pair whose decision sits on a tie — two
/// models' scores equal to 1e-4 or at the switching or manoeuvre margin, or the score per symbol at the
/// threshold — may go either way (counted in `ties`). Anything else is a real difference, and the
/// scores themselves must always agree.
void expect_same_step(const RecognitionCore& cpu, const RecognitionCore& cuda,
                      const std::vector<RecognizedPair>& expected, std::span<const RecognizedPair> got,
                      const ModelSet& models, const std::string& where, std::size_t sampled, std::size_t& ties) {
    ASSERT_EQ(cpu.all_symbols(), cuda.all_symbols()) << where;
    // Each core's every-pair results are its list's, pair for pair, and none for the pairs not in it.
    const std::vector<PairIntent> all_cpu = cpu.all_results(), all_cuda = cuda.all_results();
    const auto same_as_list = [&](const std::vector<PairIntent>& all, std::span<const RecognizedPair> list,
                                  const char* name) {
        ASSERT_EQ(all.size(), cpu.pairs()) << name;
        std::size_t listed = 0;
        for (std::size_t p = 0; p < all.size(); ++p) {
            ASSERT_EQ(all[p].pair, p) << name << ": unwritten result, " << where;
            if (listed < list.size() && list[listed].pair == p) {
                const RecognizedPair& x = list[listed++];
                ASSERT_EQ(all[p].model, x.model) << name << ", " << where << ", pair " << p;
                ASSERT_EQ(quantize_confidence(all[p].confidence), x.confidence_q)
                    << name << ", " << where << ", pair " << p;
            } else {
                ASSERT_LT(all[p].model, 0) << name << ", " << where << ", pair " << p << ": a result not in the list";
            }
        }
        ASSERT_EQ(listed, list.size()) << name << ", " << where << ": the list out of pair order";
    };
    ASSERT_NO_FATAL_FAILURE(same_as_list(all_cpu, expected, "cpu"));
    ASSERT_NO_FATAL_FAILURE(same_as_list(all_cuda, got, "cuda"));
    std::map<std::uint32_t, RecognizedPair> on_cpu, on_gpu;
    for (const RecognizedPair& x : expected) on_cpu[x.pair] = x;
    for (const RecognizedPair& x : got) on_gpu[x.pair] = x;
    ASSERT_EQ(on_gpu.size(), got.size()) << where << ": a pair twice in the compact list";
    ASSERT_TRUE(std::is_sorted(got.begin(), got.end(),
                               [](const RecognizedPair& x, const RecognizedPair& y) { return x.pair < y.pair; }))
        << where << ": the compact list out of pair order";
    std::set<std::uint32_t> pairs_seen;
    for (const auto& [pair, x] : on_cpu) pairs_seen.insert(pair);
    for (const auto& [pair, x] : on_gpu) pairs_seen.insert(pair);
    for (const std::uint32_t pair : pairs_seen) {
        const auto c = on_cpu.find(pair);
        const auto g = on_gpu.find(pair);
        if (c != on_cpu.end() && g != on_gpu.end() && c->second.model == g->second.model) {
            ASSERT_NEAR(c->second.confidence(), g->second.confidence(), 1e-4) << where;
            continue;
        }
        const auto la = cpu.log_likelihoods(pair);
        const auto lb = cuda.log_likelihoods(pair);
        for (std::size_t m = 0; m < la.size(); ++m)
            ASSERT_NEAR(la[m], lb[m], 1e-4 * std::max(1.0, std::abs(la[m]))) << where << ", pair " << pair;
        std::vector<double> sorted(la.begin(), la.end());
        std::sort(sorted.rbegin(), sorted.rend());
        const double tol = 2e-4 * std::max(1.0, std::abs(sorted[0]));
        const double gap = sorted.size() > 1 ? sorted[0] - sorted[1] : 1e9;
        const double switching = models.filter.switch_margin;
        const double manoeuvring = models.filter.manoeuvre_margin;
        const bool models_tie = gap <= tol || (switching > 0.0 && gap <= switching + tol) ||
                                (manoeuvring > 0.0 && gap <= manoeuvring + tol);
        const PairIntent& shown = all_cpu[pair];  // the card does not hold the score per symbol
        const bool threshold_tie = std::abs(shown.log_likelihood_per_symbol - models.threshold_per_symbol) <=
                                   1e-3 * std::max(1.0, std::abs(models.threshold_per_symbol));
        ASSERT_TRUE(models_tie || threshold_tie)
            << where << ", pair " << pair << ": cpu model " << (c != on_cpu.end() ? int{c->second.model} : -1)
            << ", cuda model " << (g != on_gpu.end() ? int{g->second.model} : -1) << ", top scores " << gap
            << " apart, per symbol " << shown.log_likelihood_per_symbol << ": not a tie";
        ++ties;
    }
    const std::size_t stride = 1 + cpu.pairs() / std::max<std::size_t>(sampled, 1);
    for (std::size_t p = 0; p < cpu.pairs(); p += stride) {
        ASSERT_EQ(cpu.symbol_count(p), cuda.symbol_count(p)) << where << ", pair " << p;
        const auto la = cpu.log_likelihoods(p);
        const auto lb = cuda.log_likelihoods(p);
        ASSERT_EQ(la.size(), lb.size());
        for (std::size_t m = 0; m < la.size(); ++m)
            ASSERT_NEAR(la[m], lb[m], 1e-4 * std::max(1.0, std::abs(la[m]))) << where << ", pair " << p;
    }
}

}  // namespace

TEST(CudaCore, AgreesWithTheCpuCore) {
    std::string why;
    if (!cuda_available(&why))
        GTEST_SKIP() << "no CUDA device here (" << why << "): the parity test runs on a GPU host";
    std::uint64_t seed = 1;
    // Forgetting, forgetting with a switching margin that binds, with a wide one and a manoeuvre
    // margin that binds (with six models, then four), window.
    struct Filter {
        double margin, manoeuvre;
        int models;
    };
    const Filter filters[] = {{0.0, 0.0, 6}, {3.0, 0.0, 6}, {30.0, 2.0, 6}, {30.0, 2.0, 4}, {-1.0, 0.0, 6}};
    for (const auto& [margin, manoeuvre, count] : filters) {
        const auto mode = margin < 0.0 ? FilterConfig::Mode::window : FilterConfig::Mode::forgetting;
        for (const std::size_t agents : {2U, 3U, 17U, 33U, 130U, 701U}) {
            ++seed;
            const ModelSet models = random_models(mode, seed, std::max(margin, 0.0), manoeuvre, count);
            auto cpu = make_core(CoreKind::cpu, models);
            auto cuda = make_core(CoreKind::cuda, models);
            ASSERT_EQ(cuda->name(), "cuda");
            // In chunks (set_chunk_pairs) at 33 ships (five, the last of 32 pairs) and 701 (eight),
            // in one piece at 130; the default chunks only past 4 million pairs.
            if (agents == 33 || agents == 701) cuda->set_chunk_pairs(64);
            if (agents == 130) cuda->set_chunk_pairs(0);
            cpu->resize(agents);
            cuda->resize(agents);
            if (agents % 2 == 1) {  // at odd sizes the state allocated ahead of the first step (prepare)
                const std::size_t before = cuda->device_bytes();
                cpu->prepare();
                cuda->prepare();
                EXPECT_GT(cuda->device_bytes(), before) << "agents " << agents << ": prepare allocated nothing";
            }
            RandomFleet fleet(agents, 3000.0, seed);
            std::vector<std::uint8_t> mask(cpu->pairs());
            std::size_t recognized = 0;
            std::size_t unrecognized = 0;
            std::size_t ties = 0;
            for (int step = 0; step < 14; ++step) {
                const std::vector<pair_math::Ship> before(fleet.ships().begin(), fleet.ships().end());
                fleet.advance(2.0, 0.3);
                for (std::size_t p = 0; p < mask.size(); ++p)
                    mask[p] = (p * 7 + static_cast<std::size_t>(step)) % 11 != 0;
                // Every pair, a mask, or (every fourth step) the mask's pairs listed to the card
                // (step_listed: in reverse order, some twice) while the cpu core takes the mask.
                const bool masked = step % 2 == 1;
                const bool listed = step % 4 == 3;
                if (step == 8 && agents > 2) {  // a shard's actors from here on: every third one left out
                    std::vector<std::uint8_t> actors(agents);
                    for (std::size_t i = 0; i < agents; ++i) actors[i] = i % 3 != 1;
                    cpu->set_actors(actors);
                    cuda->set_actors(actors);
                }
                const auto a = cpu->step(before, fleet.ships(), masked ? mask : std::span<const std::uint8_t>());
                const std::vector<RecognizedPair> expected(a.begin(), a.end());
                const auto b = listed
                                   ? cuda->step_listed(before, fleet.ships(), test_support::listed_pairs(mask))
                                   : cuda->step(before, fleet.ships(), masked ? mask : std::span<const std::uint8_t>());
                const std::string where = std::to_string(count) + " models, agents " + std::to_string(agents) +
                                          ", step " + std::to_string(step) + (listed ? " (listed)" : "");
                ASSERT_NO_FATAL_FAILURE(expect_same_step(*cpu, *cuda, expected, b, models, where, 97, ties));
                recognized += b.size();
                unrecognized += cpu->pairs() - b.size();
            }
            // Ties are rare: at most one recognized pair in ten thousand (and a few).
            EXPECT_LE(ties * 10000, recognized + 10000) << "agents " << agents << ": " << ties << " ties";
            if (agents >= 17) {
                EXPECT_GT(recognized, 0U) << "agents " << agents;
                EXPECT_GT(unrecognized, 0U) << "agents " << agents;
            }
        }
    }
}

// A shard's CUDA core holds state for its actors' rows only (given them before its first step), and
// when the actors change it keeps every row with a history: step by step, what the cpu core (which
// does the same, and agrees with the serial one: Cores.AShardsCpuCoreHolds…) recognizes, every
// pair's count and scores included. A quarter of the actors take about a quarter of the memory.
TEST(CudaCore, AShardsCoreHoldsOnlyItsRowsAndAgreesWithTheCpuOneAsTheyChange) {
    std::string why;
    if (!cuda_available(&why))
        GTEST_SKIP() << "no CUDA device here (" << why << "): the parity test runs on a GPU host";
    const ModelSet models = random_models(FilterConfig::Mode::forgetting, 77, 0.0, 2.0);  // a manoeuvre margin too
    constexpr std::size_t kAgents = 301;
    auto full = make_core(CoreKind::cuda, models);
    auto cpu = make_core(CoreKind::cpu, models);
    auto cuda = make_core(CoreKind::cuda, models);
    full->resize(kAgents);
    cpu->resize(kAgents);
    cuda->resize(kAgents);
    RandomFleet fleet(kAgents, 3000.0, 5);
    std::vector<std::uint8_t> mask(cpu->pairs());
    std::size_t recognized = 0, ties = 0;
    for (int step = 0; step < 36; ++step) {
        if (const auto actors = test_support::shard_change_at(step, kAgents)) {
            const auto held_cpu = test_support::models_of(cpu->all_results()),
                       held_cuda = test_support::models_of(cuda->all_results());
            cpu->set_actors(*actors);
            cuda->set_actors(*actors);
            // What the last step recognized stands across the change of the rows held.
            ASSERT_EQ(test_support::models_of(cpu->all_results()), held_cpu) << "step " << step;
            ASSERT_EQ(test_support::models_of(cuda->all_results()), held_cuda) << "step " << step;
        }
        const std::vector<pair_math::Ship> before(fleet.ships().begin(), fleet.ships().end());
        fleet.advance(2.0, 0.3);
        for (std::size_t p = 0; p < mask.size(); ++p) mask[p] = (p * 7 + static_cast<std::size_t>(step)) % 11 != 0;
        const auto observe = step % 2 == 1 ? std::span<const std::uint8_t>(mask) : std::span<const std::uint8_t>();
        full->step(before, fleet.ships(), observe);
        const auto a = cpu->step(before, fleet.ships(), observe);
        const std::vector<RecognizedPair> expected(a.begin(), a.end());
        const auto b = step % 4 == 3 ? cuda->step_listed(before, fleet.ships(), test_support::listed_pairs(mask))
                                     : cuda->step(before, fleet.ships(), observe);
        if (step == 1) {
            EXPECT_GT(cuda->device_bytes(), 0U);
            EXPECT_LT(cuda->device_bytes() * 3, full->device_bytes())
                << "a quarter of the actors: about a quarter of the device memory";
        }
        ASSERT_NO_FATAL_FAILURE(
            expect_same_step(*cpu, *cuda, expected, b, models, "step " + std::to_string(step), cpu->pairs(), ties));
        recognized += b.size();
    }
    EXPECT_GT(recognized, 0U);
    EXPECT_LE(ties * 10000, recognized + 10000) << ties << " ties";
    EXPECT_GE(cuda->device_bytes() + 4096, full->device_bytes()) << "every actor again: every row held";
    EXPECT_THROW(cuda->symbol(cuda->pairs()), std::out_of_range);
}

// A new layout that keeps the pairs of the ships it keeps (remap: ships leave and arrive) gives on
// the card what it gives on the cpu core, step by step, a shard's rows included.
TEST(CudaCore, ARemappedLayoutKeepsWhatTheCpuOneKeeps) {
    std::string why;
    if (!cuda_available(&why))
        GTEST_SKIP() << "no CUDA device here (" << why << "): the parity test runs on a GPU host";
    for (const auto mode : {FilterConfig::Mode::forgetting, FilterConfig::Mode::window}) {
        const ModelSet models = random_models(mode, 91, 0.0, mode == FilterConfig::Mode::forgetting ? 2.0 : 0.0);
        constexpr std::size_t kFleet = 160;
        RandomFleet fleet(kFleet, 3000.0, 9);
        // The layout: the fleet's ships whose index passes the step's rule, in fleet order.
        const auto layout_at = [](int step) {
            std::vector<std::size_t> in;
            for (std::size_t i = 0; i < kFleet; ++i) {
                if (step < 5 ? i % 3 != 2 : step < 10 ? i % 4 != 3 : i % 5 != 1) in.push_back(i);
            }
            return in;
        };
        auto cpu = make_core(CoreKind::cpu, models);
        auto cuda = make_core(CoreKind::cuda, models);
        std::vector<std::size_t> in = layout_at(0);
        cpu->resize(in.size());
        cuda->resize(in.size());
        std::size_t recognized = 0, ties = 0, kept = 0;
        for (int step = 0; step < 16; ++step) {
            if (const auto next = layout_at(step); next != in) {
                std::vector<std::int32_t> from(next.size(), -1);
                for (std::size_t i = 0; i < next.size(); ++i) {
                    const auto it = std::find(in.begin(), in.end(), next[i]);
                    if (it != in.end()) from[i] = static_cast<std::int32_t>(it - in.begin());
                }
                cpu->remap(from);
                cuda->remap(from);
                in = next;
                // The kept pairs' counts carried over on both.
                for (std::size_t p = 0; p < cpu->pairs(); p += 37) {
                    ASSERT_EQ(cpu->symbol_count(p), cuda->symbol_count(p)) << "pair " << p;
                    kept += cpu->symbol_count(p) > 0 ? 1 : 0;
                }
            }
            if (step == 12) {
                std::vector<std::uint8_t> actors(in.size());
                for (std::size_t i = 0; i < in.size(); ++i) actors[i] = i % 2;
                cpu->set_actors(actors);
                cuda->set_actors(actors);
            }
            std::vector<pair_math::Ship> before, now;
            for (const std::size_t i : in) before.push_back(fleet.ships()[i]);
            fleet.advance(2.0, 0.3);
            for (const std::size_t i : in) now.push_back(fleet.ships()[i]);
            const auto a = cpu->step(before, now);
            const std::vector<RecognizedPair> expected(a.begin(), a.end());
            const auto b = cuda->step(before, now);
            ASSERT_NO_FATAL_FAILURE(
                expect_same_step(*cpu, *cuda, expected, b, models, "step " + std::to_string(step), 97, ties));
            recognized += b.size();
        }
        EXPECT_GT(recognized, 0U);
        EXPECT_GT(kept, 0U) << "histories carried across the new layouts";
        EXPECT_LE(ties * 10000, recognized + 10000) << ties << " ties";
    }
}

TEST(CudaCore, WithoutADeviceFallsBackToTheCpu) {
    if (cuda_available()) GTEST_SKIP() << "a CUDA device answers here";
    const ModelSet models = random_models(FilterConfig::Mode::forgetting, 3);
    EXPECT_EQ(make_core(CoreKind::cuda, models)->name(), "cpu");
}
