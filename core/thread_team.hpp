// A team of threads that runs the tasks of a stage, each task once, taken
// dynamically (core/stepper.cpp: the step's fixed parts, core/contacts.hpp
// kParts). Which thread runs a task never changes a result: every task writes
// its own data and every sum over tasks is formed in task order afterwards, so
// results are bit-identical for any thread count. A descheduled thread holds
// up the stage by at most the task it has taken.
//
// Each thread has a home block of the tasks (the same block every round and
// every phase), takes those first and only then helps with the others' blocks:
// part p's bodies, pairs and loads then stay in one core's cache from the
// contacts through the integration, round after round. (Taking the lowest task
// left, whichever thread, sent about half the data across cores every stage,
// and two threads gained little over one.)
//
// Between stages a worker spins (a stage is shorter than a sleeping thread's
// wake-up), and sleeps once it has waited 200 us (between calls of
// Scene::step, during a long pair-list rebuild).
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace grainlab {

// A spin-wait pause (the CPU's hint that this is a spin loop).
void pause_briefly();

// Waits until done() holds: spins briefly, then yields the core, so that on an
// oversubscribed machine the thread it waits for gets to run.
template <typename Done>
void wait_until(Done done) {
    for (unsigned spins = 0; !done(); ++spins) {
        if (spins < 4096)
            pause_briefly();
        else
            std::this_thread::yield();
    }
}

// A counter one thread advances and another waits on: spin, then block.
class Signal {
public:
    void post();
    void wait_for(std::uint64_t value);   // returns once the counter reaches `value`
    std::uint64_t value() const { return value_.load(std::memory_order_acquire); }

private:
    std::atomic<std::uint64_t> value_{0};
    std::mutex mutex_;
    std::condition_variable cv_;
};

class ThreadTeam {
public:
    static constexpr unsigned kMaxThreads = 64;

    explicit ThreadTeam(unsigned threads = 1) { reset(threads); }
    ThreadTeam(const ThreadTeam& other) : ThreadTeam(other.threads()) {}
    ThreadTeam& operator=(const ThreadTeam& other);
    ~ThreadTeam() { stop(); }

    // The calling thread and threads - 1 workers.
    unsigned threads() const { return static_cast<unsigned>(workers_.size()) + 1; }
    void reset(unsigned threads);   // 1 .. kMaxThreads; all of them active
    // How many of them take tasks from the next run on (1 .. threads()): the
    // others stay idle (and go to sleep). Results do not depend on it.
    void set_active(unsigned active);
    unsigned active() const { return active_.load(std::memory_order_relaxed); }

    // Calls job(t) once for each t in [0, tasks) and returns when all have
    // returned. The tasks are `phases` phases of tasks / phases tasks each
    // (t = phase * (tasks / phases) + p); a thread takes a phase's tasks only
    // once every task of the phases before it has been taken, so a task may
    // wait for tasks of earlier phases (never of its own or later ones)
    // without a deadlock. Within a phase, thread k of the active n takes the
    // p in [k P / n, (k + 1) P / n) in increasing order first, then what is
    // left of the other threads' blocks. The first exception a task throws is
    // rethrown here.
    static constexpr unsigned kMaxPhases = 4;
    static constexpr unsigned kMaxTasks = 0xffff;
    template <typename Job>
    void run(Job& job, unsigned tasks, unsigned phases = 1) {
        run_tasks([](void* j, unsigned task) { (*static_cast<Job*>(j))(task); }, &job, tasks, phases);
    }
    // Where thread k's block of a phase of P tasks among n active threads
    // begins: k P / n (block k is [block_begin(k), block_begin(k + 1))).
    static unsigned block_begin(unsigned k, unsigned per_phase, unsigned blocks) { return k * per_phase / blocks; }
    // The block [begin, end) that holds task p of a phase, for a job that orders
    // its work by the thread that will take it.
    static std::array<unsigned, 2> block_holding(unsigned p, unsigned per_phase, unsigned blocks) {
        unsigned k = 0;
        while (block_begin(k + 1, per_phase, blocks) <= p) ++k;
        return {block_begin(k, per_phase, blocks), block_begin(k + 1, per_phase, blocks)};
    }

private:
    using TaskFn = void (*)(void*, unsigned);
    void run_tasks(TaskFn fn, void* job, unsigned tasks, unsigned phases);
    void take_tasks(unsigned index);
    void work(unsigned index, std::uint64_t first);
    void stop();

    // A block's cursor: (round << 32) | (next << 16) | end. A thread takes
    // task `next` by advancing it while next < end; the round in the word
    // makes a late worker's exchange on last round's cursor fail, so it never
    // runs a task with another round's job. Each on its own cache line.
    struct alignas(64) Cursor {
        std::atomic<std::uint64_t> word{0};
    };

    std::vector<std::thread> workers_;
    Signal start_;
    // The round's job, published before its cursors and its number.
    std::atomic<TaskFn> fn_{nullptr};
    std::atomic<void*> job_{nullptr};
    std::atomic<unsigned> per_phase_{0}, phases_{0}, blocks_{0};
    std::atomic<std::uint64_t> published_{0};   // the round whose job and cursors are out
    Cursor cursors_[kMaxPhases * kMaxThreads];  // [phase * kMaxThreads + block]
    // Per thread, the tasks it finished this round, each on its own cache line:
    // a thread counts on a line no other thread writes (one shared counter
    // bumped per task by every thread moved that line between the cores at
    // each task), and at once, so the caller never waits for a descheduled
    // thread that has done its tasks. The caller sums them.
    struct alignas(64) Finished {
        std::atomic<unsigned> tasks{0};
    };
    Finished finished_[kMaxThreads];
    std::atomic<bool> quit_{false};
    std::atomic<unsigned> active_{1};
    std::uint64_t round_ = 0;   // the caller's
    std::mutex error_mutex_;
    std::exception_ptr error_;
    std::atomic<bool> failed_{false};   // error_ is set (the caller reads it only then)
};

}  // namespace grainlab
