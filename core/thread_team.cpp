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
        if (index < active_.load(std::memory_order_relaxed)) take_tasks(index);
    }
}

namespace {
constexpr std::uint64_t cursor_word(std::uint64_t round, unsigned next, unsigned end) {
    return (round << 32) | (std::uint64_t(next) << 16) | end;
}
}  // namespace

// Takes and runs tasks of the published round, phase by phase, its own block
// first, until none is left. The job read before an exchange belongs to the
// round that exchange confirms: a round's job is replaced only after all its
// tasks finished, when no cursor of that round has a task left to take.
//
// Another thread's block it takes from only once that block's cursor has
// stood still for eight times the time its own tasks took on average (at once
// if it had none): the owner is then descheduled or late, not busy with a task.
// Taking from a working owner, to even out a small imbalance, moved that
// part's bodies and pairs to the other core and back every step: 2 threads
// ran 5792 disks at 11.0-11.4 ns per particle-step with it, 9.55 without.
void ThreadTeam::take_tasks(unsigned index) {
    using Clock = std::chrono::steady_clock;
    const std::uint64_t round = published_.load(std::memory_order_seq_cst);
    const unsigned per_phase = per_phase_.load(std::memory_order_seq_cst);
    const unsigned phases = std::min(phases_.load(std::memory_order_seq_cst), kMaxPhases);
    const unsigned blocks = std::min(blocks_.load(std::memory_order_seq_cst), kMaxThreads);
    const TaskFn fn = fn_.load(std::memory_order_seq_cst);
    void* job = job_.load(std::memory_order_seq_cst);
    if (index >= blocks) return;
    std::atomic<unsigned>& finished = finished_[index].tasks;
    for (unsigned phase = 0; phase < phases; ++phase) {
        Clock::duration patience{};
        for (unsigned j = 0; j < blocks; ++j) {
            std::atomic<std::uint64_t>& cursor = cursors_[phase * kMaxThreads + (index + j) % blocks].word;
            const auto began = Clock::now();
            unsigned ran = 0;
            std::uint64_t seen = 0;
            Clock::time_point seen_at{};
            for (std::uint64_t word = cursor.load(std::memory_order_seq_cst);;) {
                if ((word >> 32) != (round & 0xffffffffu)) return;   // that round is over
                const unsigned next = unsigned(word >> 16) & 0xffffu, end = unsigned(word) & 0xffffu;
                if (next >= end) break;
                if (j > 0 && patience > Clock::duration::zero()) {
                    const auto now = Clock::now();
                    if (word != seen) {
                        seen = word, seen_at = now;   // the owner took a task: it is working
                    }
                    if (now - seen_at < patience) {
                        pause_briefly();
                        word = cursor.load(std::memory_order_seq_cst);
                        continue;
                    }
                }
                if (!cursor.compare_exchange_weak(word, word + (1u << 16), std::memory_order_seq_cst)) continue;
                try {
                    fn(job, phase * per_phase + next);
                } catch (...) {
                    std::lock_guard<std::mutex> lock(error_mutex_);
                    if (!error_) error_ = std::current_exception();
                    failed_.store(true, std::memory_order_relaxed);
                }
                finished.store(finished.load(std::memory_order_relaxed) + 1, std::memory_order_release);
                ++ran;
                word = cursor.load(std::memory_order_seq_cst);
            }
            if (j == 0 && ran > 0) patience = 8 * (Clock::now() - began) / ran;
        }
    }
}

void ThreadTeam::run_tasks(TaskFn fn, void* job, unsigned tasks, unsigned phases) {
    if (phases == 0 || phases > kMaxPhases || tasks % phases != 0 || tasks > kMaxTasks)
        throw InputError(message("ThreadTeam: ", tasks, " tasks in ", phases, " phases (1 .. ", kMaxPhases,
                                 " phases of equal size, at most ", kMaxTasks, " tasks)"));
    if (workers_.empty() || active() == 1) {
        for (unsigned t = 0; t < tasks; ++t) fn(job, t);
        return;
    }
    // Every cursor of the last round is spent (all its tasks finished), so a
    // late worker of that round takes nothing while the job below changes.
    ++round_;
    const unsigned per_phase = tasks / phases, blocks = active();
    // Plain stores, made visible by the release of the round's number: as
    // sequentially consistent ones each waited for its cache line to come back
    // from the core that read it last round, one after another (1.1 us a round
    // on this host, where a line takes ~0.2 us between the cores; the step of
    // 5792 disks on two threads is ~50 us). Only the phases in use: a round
    // reads no other cursor.
    fn_.store(fn, std::memory_order_relaxed);
    job_.store(job, std::memory_order_relaxed);
    per_phase_.store(per_phase, std::memory_order_relaxed);
    phases_.store(phases, std::memory_order_relaxed);
    blocks_.store(blocks, std::memory_order_relaxed);
    for (unsigned b = 0; b < blocks; ++b) finished_[b].tasks.store(0, std::memory_order_relaxed);
    for (unsigned phase = 0; phase < phases; ++phase)
        for (unsigned b = 0; b < blocks; ++b) {
            const unsigned begin = block_begin(b, per_phase, blocks), end = block_begin(b + 1, per_phase, blocks);
            cursors_[phase * kMaxThreads + b].word.store(cursor_word(round_ & 0xffffffffu, begin, end),
                                                         std::memory_order_relaxed);
        }
    published_.store(round_, std::memory_order_release);
    start_.post();
    take_tasks(0);
    wait_until([&] {
        unsigned done = 0;
        for (unsigned b = 0; b < blocks; ++b) done += finished_[b].tasks.load(std::memory_order_acquire);
        return done == tasks;
    });
    // The lock only where a task failed (taking it cost ~0.2 us a round).
    if (!failed_.load(std::memory_order_acquire)) return;
    std::exception_ptr error;
    {
        std::lock_guard<std::mutex> lock(error_mutex_);
        error = std::exchange(error_, nullptr);
        failed_.store(false, std::memory_order_relaxed);
    }
    if (error) std::rethrow_exception(error);
}

}  // namespace grainlab
