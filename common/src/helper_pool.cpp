#include "navint/common/helper_pool.hpp"

#include <algorithm>

namespace navint {

HelperPool::HelperPool(std::size_t helpers) {
    threads_.reserve(helpers);
    for (std::size_t i = 0; i < helpers; ++i) threads_.emplace_back([this] { help(); });
}

HelperPool::~HelperPool() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    threads_.clear();  // joins
}

void HelperPool::drain(Job& job) {
    try {
        for (;;) {
            const std::size_t first = job.next.fetch_add(job.chunk, std::memory_order_relaxed);
            if (first >= job.n) return;
            const std::size_t last = std::min(job.n, first + job.chunk);
            for (std::size_t i = first; i < last; ++i) (*job.work)(i);
        }
    } catch (...) {
        job.next.store(job.n, std::memory_order_relaxed);  // no more items taken
        std::lock_guard lock(job.error_mutex);
        if (!job.error) job.error = std::current_exception();
    }
}

void HelperPool::run(std::size_t n, std::size_t chunk, const std::function<void(std::size_t)>& work) {
    Job job;
    job.work = &work;
    job.n = n;
    job.chunk = std::max<std::size_t>(1, chunk);
    if (threads_.empty() || n <= job.chunk) {
        drain(job);
        if (job.error) std::rethrow_exception(job.error);
        return;
    }
    {
        std::lock_guard lock(mutex_);
        job_ = &job;
        ++generation_;
    }
    wake_.notify_all();
    drain(job);
    // Closed: a helper waking from now on finds no job. Those inside it finish the chunk they took.
    std::unique_lock lock(mutex_);
    job_ = nullptr;
    helpers_done_.wait(lock, [this] { return working_ == 0; });
    if (job.error) std::rethrow_exception(job.error);
}

void HelperPool::help() {
    std::size_t seen = 0;
    std::unique_lock lock(mutex_);
    for (;;) {
        wake_.wait(lock, [&] { return stop_ || (job_ != nullptr && generation_ != seen); });
        if (stop_) return;
        seen = generation_;
        Job& job = *job_;
        ++working_;
        lock.unlock();
        drain(job);
        lock.lock();
        if (--working_ == 0) helpers_done_.notify_one();
    }
}

}  // namespace navint
