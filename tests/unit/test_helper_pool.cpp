// HelperPool (common/helper_pool.hpp): every item done once, at any helper count, chunk and run
// after run; an item's exception reaches the caller after the items taken are done; helpers that do
// not wake in time leave the caller to finish alone.

#include "navint/common/helper_pool.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

using navint::HelperPool;

TEST(HelperPool, EveryItemIsDoneOnceAtAnyHelperCountAndChunk) {
    for (const std::size_t helpers : {0U, 1U, 3U, 7U}) {
        HelperPool pool(helpers);
        EXPECT_EQ(pool.helpers(), helpers);
        for (const std::size_t n : {0U, 1U, 15U, 16U, 17U, 1000U}) {
            for (const std::size_t chunk : {0U, 1U, 16U, 5000U}) {
                std::vector<std::atomic<int>> done(n);
                pool.run(n, chunk, [&](std::size_t i) { done[i].fetch_add(1); });
                for (std::size_t i = 0; i < n; ++i)
                    ASSERT_EQ(done[i].load(), 1)
                        << helpers << " helpers, n " << n << ", chunk " << chunk << ", item " << i;
            }
        }
    }
}

TEST(HelperPool, RunAfterRunEachRunsItsOwnItems) {
    HelperPool pool(3);
    std::vector<long> sums;
    for (int run = 0; run < 2000; ++run) {
        std::atomic<long> sum{0};
        const std::size_t n = 1 + static_cast<std::size_t>(run % 97);
        pool.run(n, 2, [&](std::size_t i) { sum.fetch_add(static_cast<long>(i) + run); });
        const long k = static_cast<long>(n);
        ASSERT_EQ(sum.load(), k * (k - 1) / 2 + k * run) << "run " << run;
    }
}

TEST(HelperPool, TheHelpersTakeItemsWhenTheyCan) {
    // Slow items: with three helpers awake, more than the caller's thread works on them.
    HelperPool pool(3);
    std::mutex m;
    std::vector<std::thread::id> who;
    pool.run(64, 1, [&](std::size_t) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        std::lock_guard lock(m);
        who.push_back(std::this_thread::get_id());
    });
    ASSERT_EQ(who.size(), 64U);
    std::sort(who.begin(), who.end());
    EXPECT_GT(std::unique(who.begin(), who.end()) - who.begin(), 1);
}

TEST(HelperPool, AnItemsExceptionReachesTheCallerAndThePoolGoesOn) {
    HelperPool pool(3);
    std::atomic<int> done{0};
    EXPECT_THROW(pool.run(1000, 4,
                          [&](std::size_t i) {
                              if (i == 500) throw std::runtime_error("item 500");
                              done.fetch_add(1);
                          }),
                 std::runtime_error);
    EXPECT_LT(done.load(), 1000);
    std::atomic<int> after{0};
    pool.run(100, 4, [&](std::size_t) { after.fetch_add(1); });
    EXPECT_EQ(after.load(), 100);
}
