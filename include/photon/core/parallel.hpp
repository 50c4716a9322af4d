#pragma once
/// \file
/// `parallel_for`: runs `body(begin, end)` over [0, n) in chunks on `threads` threads (the caller's
/// thread is one of them), on the kept threads of `thread_pool::shared()` (or, when a parallel_for
/// already holds the pool, on threads made for the call). Chunks are handed out from an atomic counter, so
/// uneven work (photons with long paths) balances itself; which thread runs which chunk is left to
/// chance, so `body` must write only to its own indices. The first exception thrown by a chunk is
/// rethrown on the caller's thread after every thread has stopped.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include <photon/core/thread_pool.hpp>

namespace photon {

/// The threads a `threads = 0` request means: every hardware thread (at least 1).
[[nodiscard]] inline unsigned hardware_threads() noexcept {
    return std::max(1u, std::thread::hardware_concurrency());
}

/// Calls body(begin, end) once for each chunk [c * chunk, min(n, (c + 1) * chunk)) of [0, n), on up
/// to `threads` threads (0: all hardware threads); on one thread, in order.
template <class Body>
void parallel_for(std::size_t n, unsigned threads, std::size_t chunk, Body&& body) {
    if (n == 0) return;
    chunk = std::max<std::size_t>(chunk, 1);
    const std::size_t chunks = (n + chunk - 1) / chunk;
    const unsigned workers =
        static_cast<unsigned>(std::min<std::size_t>(threads == 0 ? hardware_threads() : threads, chunks));
    if (workers <= 1) {
        for (std::size_t c = 0; c < chunks; ++c) body(c * chunk, std::min(n, (c + 1) * chunk));
        return;
    }
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    const auto work = [&]() noexcept {
        for (;;) {
            const std::size_t c = next.fetch_add(1, std::memory_order_relaxed);
            if (c >= chunks) return;
            try {
                body(c * chunk, std::min(n, (c + 1) * chunk));
            } catch (...) {
                const std::lock_guard lock(failure_mutex);
                if (!failure) failure = std::current_exception();
                next.store(chunks, std::memory_order_relaxed); // stop handing out chunks
                return;
            }
        }
    };
    if (!thread_pool::shared().try_run(workers - 1, work)) {
        std::vector<std::jthread> own;
        own.reserve(workers - 1);
        for (unsigned t = 1; t < workers; ++t) own.emplace_back(work);
        work();
    } // the jthreads join here
    if (failure) std::rethrow_exception(failure);
}

} // namespace photon
