#pragma once
/// \file
/// `thread_pool`: the threads `parallel_for` runs on, kept between calls. Starting and joining a
/// std::thread costs ~64 us on the 2-core test machine; an SPPM iteration calls parallel_for ~16
/// times, so threads made afresh each call cost ~1.5 % of a small render's time. A kept thread
/// sleeps on its own futex (std::atomic::wait) between calls and wakes when given a task.
///
/// One call at a time: `try_run` claims the pool (an atomic flag, so the claiming thread may ask
/// again from inside its own task), or returns false at once when another call holds it (a
/// parallel_for inside a parallel_for's body, or two user threads calling at once); the caller then
/// makes threads of its own, as parallel_for always did, so no call waits for another.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

namespace photon {

class thread_pool {
public:
    thread_pool() = default;
    thread_pool(const thread_pool&) = delete;
    thread_pool& operator=(const thread_pool&) = delete;
    ~thread_pool() {
        for (auto& w : workers_) {
            w->stop = true;
            w->go.fetch_add(1, std::memory_order_release);
            w->go.notify_one();
        }
        for (auto& w : workers_) w->thread.join();
    }

    /// The pool parallel_for uses, made on first use and never destroyed: its threads sleep until
    /// the process ends, so a parallel_for during static destruction, or from a thread still
    /// running at exit, still finds it.
    [[nodiscard]] static thread_pool& shared() {
        static thread_pool& pool = *new thread_pool;
        return pool;
    }

    /// Runs `task()` on `helpers` of the pool's threads (made when first needed) and on the calling
    /// thread, and returns when every one has returned. `task` must not throw. Returns false, having
    /// run nothing, when another call holds the pool. Throws std::system_error if a thread cannot be
    /// made (nothing run then either).
    template <class Task>
    bool try_run(unsigned helpers, Task& task) {
        // Task may be a const type (a const lambda): the pointer keeps its constness in `run`.
        return try_run(helpers, [](const void* t) noexcept { (*static_cast<Task*>(const_cast<void*>(t)))(); }, &task);
    }

    /// The same with the task as a function and its argument: `run(task)` on each thread. (The
    /// template above is only this call: what does not depend on the task is compiled once.)
    [[gnu::noinline]] bool try_run(unsigned helpers, void (*run)(const void*) noexcept, const void* task) {
        if (busy_.exchange(true, std::memory_order_acquire)) return false;
        struct release {
            std::atomic<bool>& busy;
            ~release() { busy.store(false, std::memory_order_release); }
        } const claimed{busy_};
        while (workers_.size() < helpers) {
            worker& w = *workers_.emplace_back(std::make_unique<worker>()); // may throw: nothing started
            try {
                w.thread = std::jthread([&w, this] { loop(w); });
            } catch (...) { // no thread for it: it must not stay to be handed a task
                workers_.pop_back();
                throw;
            }
        }
        remaining_.store(helpers, std::memory_order_relaxed);
        for (unsigned i = 0; i < helpers; ++i) {
            worker& w = *workers_[i];
            w.run = run;
            w.task = task;
            w.go.fetch_add(1, std::memory_order_release); // publishes run and task
            w.go.notify_one();
        }
        run(task);
        for (unsigned left; (left = remaining_.load(std::memory_order_acquire)) != 0;)
            remaining_.wait(left, std::memory_order_acquire);
        return true;
    }

    /// The threads made so far (read it while no call runs).
    [[nodiscard]] std::size_t size() const noexcept { return workers_.size(); }

private:
    // One kept thread. Its own cache line for `go`: the caller writes each worker's in turn. `go`
    // is 4 bytes, the size libstdc++ waits on with a futex of its own (wider ones share a table of
    // waiters); it is only compared for a change, so its wrapping is harmless.
    struct alignas(64) worker {
        std::atomic<std::uint32_t> go{0}; // bumped once per task (and to stop)
        void (*run)(const void*) noexcept = nullptr;
        const void* task = nullptr;
        bool stop = false; // written before the last bump of go, read after it
        std::jthread thread;
    };

    void loop(worker& w) {
        std::uint32_t seen = 0;
        for (;;) {
            w.go.wait(seen, std::memory_order_acquire);
            seen = w.go.load(std::memory_order_acquire);
            if (w.stop) return;
            w.run(w.task);
            // After this the caller may return and hand this worker its next task: touch nothing
            // of w but go (in wait) from here on.
            if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) remaining_.notify_one();
        }
    }

    std::atomic<bool> busy_{false};                // set by the call that runs
    std::vector<std::unique_ptr<worker>> workers_; // only grows; workers never move
    std::atomic<unsigned> remaining_{0};           // helpers still running the current task
};

} // namespace photon
