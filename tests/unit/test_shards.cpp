// Sharded recognition (`navint-recognizer --shard K/N`): N recognizers that each take the actors
// whose id is K mod N together recognize exactly what one recognizer does, pair for pair; and the
// pairs in view given as a list (as the service has them) recognize what the same filter does.

#include "navint/kernels/frame_recognizer.hpp"
#include "navint/kernels/random_fleet.hpp"
#include "navint/recognizer/recognizer_service.hpp"
#include "navint/simulator/runner.hpp"

#include "navint/common/error.hpp"
#include "navint/common/random.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

using namespace navint;

namespace {

const std::filesystem::path kScenarios(NAVINT_SCENARIOS_DIR);

using Key = std::tuple<std::uint32_t, std::uint32_t, int, float>;  // actor, target, model, confidence

std::vector<Key> keys(const std::vector<kernels::Recognition>& r) {
    std::vector<Key> out;
    for (const auto& x : r) out.emplace_back(x.actor, x.target, x.result.model, x.result.confidence);
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

TEST(Shards, TogetherRecognizeExactlyWhatOneRecognizerDoes) {
    const Scenario scenario = load_scenario(kScenarios / "blockade.json");
    const ModelSet models = load_model_set(kScenarios / "models" / "default.json");
    constexpr std::uint32_t kShards = 3;
    kernels::FrameRecognizer whole(models, kernels::CoreKind::cpu);
    std::vector<std::unique_ptr<kernels::FrameRecognizer>> shards;
    for (std::uint32_t k = 0; k < kShards; ++k) {
        shards.push_back(std::make_unique<kernels::FrameRecognizer>(models, kernels::CoreKind::cpu));
        shards.back()->set_shard(k, kShards);
    }
    kernels::FrameRecognizer listed(models, kernels::CoreKind::cpu);
    sim::Runner runner(scenario);
    std::vector<kernels::AgentSample> agents;
    // A pair filter as the service uses with local views: only even targets "see" their actors.
    const auto filter = [](std::uint32_t, std::uint32_t target) { return target % 2 == 0 || target == 1; };
    // The same pairs as (actor, target) list, with a pair of an unknown ship and a self-pair to skip.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> in_view{{999, 2}, {2, 2}};
    for (const auto& a : scenario.agents) {
        for (const auto& b : scenario.agents) {
            if (a.id != b.id && filter(a.id, b.id)) in_view.emplace_back(a.id, b.id);
        }
    }
    int steps = 0, recognized = 0;
    for (int f = 0; f < static_cast<int>(500 * scenario.physics_hz); ++f) {
        runner.step();
        const auto states = runner.world().states();
        agents.resize(states.size());
        for (std::size_t i = 0; i < states.size(); ++i) {
            agents[i] = {scenario.agents[i].id, {states[i].position, states[i].heading_rad, states[i].speed_mps}};
        }
        const double t = runner.world().sim_time_s();
        const bool stepped = whole.observe(t, agents, filter);
        std::vector<kernels::Recognition> merged;
        ASSERT_EQ(listed.observe(t, agents, in_view), stepped);
        for (std::uint32_t k = 0; k < kShards; ++k) {
            // The last shard gets the list: shards and lists together.
            ASSERT_EQ(k + 1 < kShards ? shards[k]->observe(t, agents, filter) : shards[k]->observe(t, agents, in_view),
                      stepped);
            for (const auto& r : shards[k]->recognitions()) {
                EXPECT_EQ(r.actor % kShards, k) << "shard " << k << " recognized actor " << r.actor;
                merged.push_back(r);
            }
        }
        if (!stepped) continue;
        ++steps;
        recognized += static_cast<int>(whole.recognitions().size());
        ASSERT_EQ(keys(merged), keys(whole.recognitions())) << "at t=" << t;
        ASSERT_EQ(keys(listed.recognitions()), keys(whole.recognitions())) << "at t=" << t;
    }
    EXPECT_GT(steps, 200);
    EXPECT_GT(recognized, 500);  // the comparison saw real intentions, not empty lists
    // all_pairs of a shard: only its actors.
    for (const auto& r : shards[1]->all_pairs()) EXPECT_EQ(r.actor % kShards, 1U);
}

TEST(Shards, ParseKOverN) {
    EXPECT_EQ(recognizer::parse_shard("0/1"), std::pair(0U, 1U));
    EXPECT_EQ(recognizer::parse_shard("3/4"), std::pair(3U, 4U));
    for (const char* bad : {"4/4", "1", "/2", "1/", "-1/2", "1/0", "a/b", "1/2/3", "0/70000", ""}) {
        EXPECT_THROW(recognizer::parse_shard(bad), ConfigError) << bad;
    }
    kernels::FrameRecognizer r(load_model_set(kScenarios / "models" / "default.json"), kernels::CoreKind::cpu);
    EXPECT_THROW(r.set_shard(2, 2), std::invalid_argument);
}

// The service's case: the pairs in view change every step, the ships come in any order, one ship
// leaves and another takes its place (as many ships, a new layout), and ids are small (a simulator's)
// or large (AIS's MMSIs). A list recognizes what the same pairs as a filter do, step for step.
TEST(Shards, AListThatChangesEveryStepRecognizesWhatTheSameFilterDoes) {
    const Scenario scenario = load_scenario(kScenarios / "blockade.json");
    const ModelSet models = load_model_set(kScenarios / "models" / "default.json");
    for (const std::uint32_t scale : {1U, 1000003U}) {
        kernels::FrameRecognizer filtered(models, kernels::CoreKind::cpu);
        kernels::FrameRecognizer listed(models, kernels::CoreKind::cpu);
        kernels::FrameRecognizer in_order(models, kernels::CoreKind::cpu);  // the ships always by id
        sim::Runner runner(scenario);
        std::vector<kernels::AgentSample> agents, by_id;
        int steps = 0, recognized = 0, differed = 0;
        std::vector<Key> previous;
        for (int f = 0; f < static_cast<int>(400 * scenario.physics_hz); ++f) {
            runner.step();
            const auto states = runner.world().states();
            const double t = runner.world().sim_time_s();
            agents.clear();
            for (std::size_t i = 0; i < states.size(); ++i) {
                std::uint32_t id = scenario.agents[i].id;
                if (i == 0 && t > 200.0) id = 77;  // from 200 s the first ship is another (as many ships)
                agents.push_back({id * scale, {states[i].position, states[i].heading_rad, states[i].speed_mps}});
            }
            by_id = agents;
            std::sort(by_id.begin(), by_id.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
            // Every 7th frame the ships in reverse order.
            if (f % 7 == 3) std::reverse(agents.begin(), agents.end());
            // Who sees whom changes with every 2 s step: a pair is in view in two steps of three.
            const auto step_of = static_cast<std::uint32_t>(t / models.symbol_period_s);
            const auto filter = [step_of](std::uint32_t actor, std::uint32_t target) {
                return (actor / 7 + 3 * (target / 7) + step_of) % 3 != 0;
            };
            std::vector<std::pair<std::uint32_t, std::uint32_t>> in_view;
            for (const auto& a : agents) {
                for (const auto& b : agents) {
                    if (a.id != b.id && filter(a.id, b.id)) in_view.emplace_back(a.id, b.id);
                }
            }
            const bool stepped = filtered.observe(t, agents, filter);
            ASSERT_EQ(listed.observe(t, agents, in_view), stepped) << "at t=" << t;
            ASSERT_EQ(in_order.observe(t, by_id, filter), stepped) << "at t=" << t;
            if (!stepped) continue;
            ++steps;
            const std::vector<Key> now = keys(filtered.recognitions());
            recognized += static_cast<int>(now.size());
            differed += now != previous ? 1 : 0;
            previous = now;
            ASSERT_EQ(keys(listed.recognitions()), now) << "ids ×" << scale << ", at t=" << t;
            ASSERT_EQ(keys(in_order.recognitions()), now) << "ids ×" << scale << ", at t=" << t;
            // A step's list made into ship ids is what every pair's result says (each made apart).
            std::vector<kernels::Recognition> held;
            for (const kernels::Recognition& r : listed.all_pairs())
                if (r.result.model >= 0) held.push_back(r);
            ASSERT_EQ(keys(held), now) << "ids ×" << scale << ", at t=" << t;
        }
        EXPECT_GT(steps, 150);
        EXPECT_GT(recognized, 300);  // real intentions compared
        EXPECT_GT(differed, 20);     // and they changed from step to step
    }
}

// Past 65,536 pairs listed and as many intentions, the frame recognizer makes the list into pair
// indices and the intentions into ship ids on several threads (FrameRecognizer::finish): what it
// hands out is still what every pair's result says and what the same pairs as a filter give, with
// a shard's actors and without.
TEST(Shards, LongListsMadeOverOnSeveralThreadsRecognizeWhatTheFilterDoes) {
    ModelSet models = load_model_set(kScenarios / "models" / "default.json");
    // Laxer than the shipped threshold, so that a shard's half of the random fleet has more than
    // 65,536 pairs with an intention (the shipped models give it about 59,000).
    models.threshold_per_symbol -= 2.0;
    constexpr std::size_t kShips = 1000;  // 999,000 pairs
    for (const std::uint32_t shards : {1U, 2U}) {
        kernels::FrameRecognizer filtered(models, kernels::CoreKind::cpu);
        kernels::FrameRecognizer listed(models, kernels::CoreKind::cpu);
        filtered.set_shard(shards - 1, shards);
        listed.set_shard(shards - 1, shards);
        kernels::RandomFleet fleet(kShips, 1500.0, 21);
        std::size_t most = 0;
        for (int step = 0; step < 6; ++step) {
            std::vector<kernels::AgentSample> agents;
            for (std::size_t i = 0; i < kShips; ++i) {
                const kernels::pair_math::Ship& s = fleet.ships()[i];
                agents.push_back(
                    {static_cast<std::uint32_t>(3 * i + 5), {{s.x, s.y}, std::atan2(s.hx, s.hy), s.speed}});
            }
            fleet.advance(models.symbol_period_s);
            const auto filter = [step](std::uint32_t actor, std::uint32_t target) {
                return (actor + 2 * target + static_cast<std::uint32_t>(step)) % 5 != 0;
            };
            std::vector<std::pair<std::uint32_t, std::uint32_t>> in_view;
            for (const auto& a : agents) {
                for (const auto& b : agents) {
                    if (filter(a.id, b.id)) in_view.emplace_back(a.id, b.id);  // a ship and itself too
                }
            }
            const double t = step * models.symbol_period_s;
            const bool stepped = filtered.observe(t, agents, filter);
            ASSERT_EQ(listed.observe(t, agents, in_view), stepped);
            if (step == 0) continue;  // the first frame only starts the layout
            const std::vector<Key> now = keys(filtered.recognitions());
            ASSERT_EQ(keys(listed.recognitions()), now) << shards << " shard(s), step " << step;
            std::vector<kernels::Recognition> held;
            for (const kernels::Recognition& r : listed.all_pairs())
                if (r.result.model >= 0) held.push_back(r);
            ASSERT_EQ(keys(held), now) << shards << " shard(s), step " << step;
            most = std::max(most, now.size());
        }
        EXPECT_GT(most, std::size_t{1} << 16) << shards << " shard(s): too few intentions to be made over in pieces";
    }
}

TEST(Layouts, ShipsComingAndGoingCostOnlyTheirOwnPairs) {
    // Half the blockade's ships are present throughout; each of the others comes and goes (a fifth of
    // them change at every step). The pairs of the ships present throughout must be recognized
    // exactly as by a recognizer that never saw the others, by every core and by a shard.
    const Scenario scenario = load_scenario(kScenarios / "blockade.json");
    const ModelSet models = load_model_set(kScenarios / "models" / "default.json");
    struct Twin {
        std::unique_ptr<kernels::FrameRecognizer> alone, among;
    };
    std::vector<Twin> twins;
    for (const auto kind : {kernels::CoreKind::serial, kernels::CoreKind::cpu}) {
        twins.push_back({std::make_unique<kernels::FrameRecognizer>(models, kind),
                         std::make_unique<kernels::FrameRecognizer>(models, kind)});
    }
    twins.push_back({std::make_unique<kernels::FrameRecognizer>(models, kernels::CoreKind::cpu),
                     std::make_unique<kernels::FrameRecognizer>(models, kernels::CoreKind::cpu)});
    twins.back().alone->set_shard(1, 2);
    twins.back().among->set_shard(1, 2);
    const auto steady = [&](std::size_t i) { return i % 2 == 0; };
    std::vector<std::uint8_t> present(scenario.agents.size(), 1);
    SplitMix64 rng(7);
    sim::Runner runner(scenario);
    std::vector<kernels::AgentSample> all, few;
    int steps = 0, compared = 0, layouts = 0;
    for (int f = 0; f < static_cast<int>(400 * scenario.physics_hz); ++f) {
        runner.step();
        const double t = runner.world().sim_time_s();
        const auto states = runner.world().states();
        const bool step = twins.front().alone->steps_at(t);
        if (step) {
            for (std::size_t i = 0; i < present.size(); ++i) {
                if (!steady(i) && rng.uniform() < 0.2) {
                    present[i] ^= 1U;
                    ++layouts;
                }
            }
        }
        all.clear();
        few.clear();
        for (std::size_t i = 0; i < states.size(); ++i) {
            const kernels::AgentSample s{scenario.agents[i].id,
                                         {states[i].position, states[i].heading_rad, states[i].speed_mps}};
            if (steady(i)) few.push_back(s);
            if (steady(i) || present[i] != 0) all.push_back(s);
        }
        for (Twin& twin : twins) {
            const bool a = twin.alone->observe(t, few);
            const bool b = twin.among->observe(t, all);
            ASSERT_EQ(a, b);
            if (!a) continue;
            std::vector<kernels::Recognition> kept;
            for (const auto& r : twin.among->recognitions()) {
                const auto is_steady = [&](std::uint32_t id) {
                    for (std::size_t i = 0; i < scenario.agents.size(); ++i) {
                        if (scenario.agents[i].id == id) return steady(i);
                    }
                    return false;
                };
                if (is_steady(r.actor) && is_steady(r.target)) kept.push_back(r);
            }
            ASSERT_EQ(keys(kept), keys(twin.alone->recognitions())) << twin.among->core_name() << " at t=" << t;
            compared += static_cast<int>(kept.size());
        }
        steps += step ? 1 : 0;
    }
    EXPECT_GT(steps, 150);
    EXPECT_GT(layouts, 100);   // ships came and went at most steps
    EXPECT_GT(compared, 300);  // and the pairs compared had intentions
}
