#include "core/thread_team.hpp"

#include <algorithm>
#include <chrono>
#include <utility>

#include "core/error.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define GRAINLAB_PAUSE() _mm_pause()
#else
#define GRAINLAB_PAUSE() std::this_thread::yield()
#endif

namespace grainlab {

namespace {
constexpr auto kSpinFor = std::chrono::microseconds(200);
}

void pause_briefly() { GRAINLAB_PAUSE(); }

void Signal::post() {
    value_.fetch_add(1, std::memory_order_release);
    // An empty critical section orders this post after a waiter's last check
    // of the counter under the lock: no wake-up is lost.
    { std::lock_guard<std::mutex> lock(mutex_); }
    cv_.notify_all();
}

void Signal::wait_for(std::uint64_t target) {
    if (value() >= target) return;
    const auto until = std::chrono::steady_clock::now() + kSpinFor;
    for (unsigned spins = 1;; ++spins) {
        GRAINLAB_PAUSE();
        if (value() >= target) return;
        if (spins % 256 == 0 && std::chrono::steady_clock::now() > until) break;
    }
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return value() >= target; });
}

ThreadTeam& ThreadTeam::operator=(const ThreadTeam& other) {
    if (this != &other) reset(other.threads());
    return *this;
}

void ThreadTeam::reset(unsigned threads) {
    if (threads == 0 || threads > kMaxThreads)
        throw InputError(message("threads must be in [1, ", kMaxThreads, "], got ", threads));
    if (threads == this->threads()) return;
    stop();
    quit_.store(false, std::memory_order_relaxed);
    const std::uint64_t first = start_.value() + 1;
    for (unsigned k = 1; k < threads; ++k) workers_.emplace_back([this, k, first] { work(k, first); });
    active_.store(threads, std::memory_order_relaxed);
}

void ThreadTeam::set_active(unsigned active) { active_.store(std::clamp(active, 1u, threads()), std::memory_order_relaxed); }

void ThreadTeam::stop() {
    if (workers_.empty()) return;
    quit_.store(true, std::memory_order_relaxed);
    start_.post();
    for (std::thread& t : workers_) t.join();
    workers_.clear();
}

void ThreadTeam::work(unsigned index, std::uint64_t first) {
    for (std::uint64_t wake = first;;) {
        start_.wait_for(wake);
        if (quit_.load(std::memory_order_relaxed)) return;
        // Posts it slept through are rounds already over: wait for the next one.
        wake = start_.value() + 1;
        if (index < active_.load(std::memory_order_relaxed)) take_tasks();
    }
}

// Takes and runs tasks of the current round until none is left. The job read
// before the exchange belongs to the round the exchange confirms: the caller
// publishes the next round's job only after every task of this one finished.
void ThreadTeam::take_tasks() {
    for (;;) {
        std::uint64_t next = next_.load(std::memory_order_seq_cst);
        const auto task = static_cast<unsigned>(next & 0xffffffffu);
        if (task >= tasks_.load(std::memory_order_seq_cst)) return;
        const TaskFn fn = fn_.load(std::memory_order_seq_cst);
        void* job = job_.load(std::memory_order_seq_cst);
        if (!next_.compare_exchange_weak(next, next + 1, std::memory_order_seq_cst)) continue;
        try {
            fn(job, task);
        } catch (...) {
            std::lock_guard<std::mutex> lock(error_mutex_);
            if (!error_) error_ = std::current_exception();
        }
        finished_.fetch_add(1, std::memory_order_release);
    }
}

void ThreadTeam::run_tasks(TaskFn fn, void* job, unsigned tasks) {
    if (workers_.empty() || active() == 1) {
        for (unsigned t = 0; t < tasks; ++t) fn(job, t);
        return;
    }
    ++round_;
    // Close the last round before the new job is published: a worker that
    // read the last round's counter (all its tasks taken) and then this
    // round's task count would otherwise take a task by a compare-exchange
    // on the old counter, run it with the new job, and the task would run
    // twice (TSan caught it: Threads.StateHashIsTheSameForOneToFourThreads).
    // seq_cst: seeing the new count orders that worker after the closing.
    next_.store((round_ << 32) | 0xffffffffu, std::memory_order_seq_cst);
    fn_.store(fn, std::memory_order_seq_cst);
    job_.store(job, std::memory_order_seq_cst);
    tasks_.store(tasks, std::memory_order_seq_cst);
    finished_.store(0, std::memory_order_relaxed);
    next_.store(round_ << 32, std::memory_order_release);
    start_.post();
    take_tasks();
    wait_until([&] { return finished_.load(std::memory_order_acquire) == tasks; });
    std::exception_ptr error;
    {
        std::lock_guard<std::mutex> lock(error_mutex_);
        error = std::exchange(error_, nullptr);
    }
    if (error) std::rethrow_exception(error);
}

}  // namespace grainlab
