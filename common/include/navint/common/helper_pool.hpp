#pragma once
// Threads that help a caller through a list of independent items, where they can. The caller works
// through the items itself and waits only for the helpers that took some: a helper that was not
// scheduled in time (the host's cores busy with other services) finds the list done and goes back
// to sleep, so a run never takes much longer than the caller alone would (OpenMP's closing barrier
// waits for every thread of the team, which on a busy host cost more than the work).

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace navint {

class HelperPool {
public:
    /// `helpers` threads besides the caller's (0: the caller works alone).
    explicit HelperPool(std::size_t helpers);
    ~HelperPool();
    HelperPool(const HelperPool&) = delete;
    HelperPool& operator=(const HelperPool&) = delete;

    std::size_t helpers() const { return threads_.size(); }

    /// work(i) for every i in [0, n), in chunks of `chunk` taken in turn by the caller and any helper
    /// that wakes in time; returns when all are done. The first exception a work item throws stops
    /// the items not yet taken and is thrown here once the others taken are done. One run at a time.
    void run(std::size_t n, std::size_t chunk, const std::function<void(std::size_t)>& work);

private:
    struct Job {
        const std::function<void(std::size_t)>* work = nullptr;
        std::size_t n = 0;
        std::size_t chunk = 1;
        std::atomic<std::size_t> next{0};
        std::mutex error_mutex;
        std::exception_ptr error;  // the first a work item threw
    };
    static void drain(Job& job);
    void help();

    std::mutex mutex_;
    std::condition_variable wake_;          // helpers: a job was posted, or the pool stops
    std::condition_variable helpers_done_;  // the caller: the last helper of a job left it
    Job* job_ = nullptr;                    // the open job, while its caller still posts it
    std::size_t generation_ = 0;            // jobs posted, so that a helper takes each at most once
    std::size_t working_ = 0;               // helpers inside the open or closing job
    bool stop_ = false;
    std::vector<std::jthread> threads_;
};

}  // namespace navint
