// thread_pool and parallel_for (photon/core/): every index once, the pool's threads kept and
// reused, and the calls that cannot have the pool (nested, concurrent) still right.
#include <photon/core/parallel.hpp>
#include <photon/core/thread_pool.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace {

using photon::parallel_for;
using photon::thread_pool;

// Runs parallel_for over [0, n) and returns how many times each index was visited (a range outside
// [0, n) or empty counts as a visit of index 0 too many). Catch2's assertions are not thread-safe,
// so the bodies only count.
std::vector<int> visits(std::size_t n, unsigned threads, std::size_t chunk) {
    std::vector<std::atomic<int>> seen(n);
    parallel_for(n, threads, chunk, [&](std::size_t begin, std::size_t end) {
        if (!(begin < end && end <= n)) {
            seen[0].fetch_add(1, std::memory_order_relaxed);
            return;
        }
        for (std::size_t i = begin; i < end; ++i) seen[i].fetch_add(1, std::memory_order_relaxed);
    });
    std::vector<int> out(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = seen[i].load();
    return out;
}

bool each_once(const std::vector<int>& v) {
    return std::all_of(v.begin(), v.end(), [](int k) { return k == 1; });
}

} // namespace

TEST_CASE("parallel_for visits every index once, for any thread count and chunk", "[core][parallel]") {
    for (unsigned threads : {1u, 2u, 3u, 4u, 0u})
        for (std::size_t chunk : {std::size_t(1), std::size_t(7), std::size_t(512), std::size_t(5000)})
            for (std::size_t n : {std::size_t(1), std::size_t(10), std::size_t(4097)}) {
                INFO("threads " << threads << ", chunk " << chunk << ", n " << n);
                CHECK(each_once(visits(n, threads, chunk)));
            }
    CHECK(visits(0, 2, 1).empty());
}

TEST_CASE("thread_pool runs a task once on each helper and the caller, on threads it keeps", "[core][parallel]") {
    thread_pool pool;
    std::mutex m;
    std::vector<std::thread::id> ids;
    auto task = [&]() noexcept {
        const std::lock_guard lock(m);
        ids.push_back(std::this_thread::get_id());
    };
    REQUIRE(pool.try_run(3, task));
    REQUIRE(ids.size() == 4);
    const std::set<std::thread::id> first(ids.begin(), ids.end());
    CHECK(first.size() == 4); // four different threads
    CHECK(first.count(std::this_thread::get_id()) == 1);
    CHECK(pool.size() == 3);

    // The same threads again, and no new one for fewer helpers.
    for (int round = 0; round < 200; ++round) {
        ids.clear();
        REQUIRE(pool.try_run(round % 4, task));
        REQUIRE(ids.size() == std::size_t(round % 4) + 1);
        for (const auto& id : ids) REQUIRE(first.count(id) == 1);
    }
    CHECK(pool.size() == 3);

    // More helpers than before: the pool grows, the old threads stay.
    ids.clear();
    REQUIRE(pool.try_run(5, task));
    CHECK(pool.size() == 5);
    const std::set<std::thread::id> grown(ids.begin(), ids.end());
    CHECK(grown.size() == 6);
    for (const auto& id : first) CHECK(grown.count(id) == 1);
}

TEST_CASE("thread_pool refuses a second call while one runs, from any thread, its own included", "[core][parallel]") {
    thread_pool pool;
    std::atomic<int> refused{0}, granted{0};
    auto inner = [&]() noexcept { granted.fetch_add(1); };
    auto task = [&]() noexcept {
        // Every participant asks for the pool it is running in: the caller's thread too.
        if (pool.try_run(1, inner)) granted.fetch_add(1);
        else refused.fetch_add(1);
    };
    REQUIRE(pool.try_run(2, task));
    CHECK(refused.load() == 3);
    CHECK(granted.load() == 0);
    REQUIRE(pool.try_run(1, inner)); // free again once the call returned
    CHECK(granted.load() == 2);
}

TEST_CASE("parallel_for runs on the shared pool's threads, the same ones call after call", "[core][parallel]") {
    std::mutex m;
    std::set<std::thread::id> before, after;
    const auto collect = [&](std::set<std::thread::id>& into) {
        // 2 chunks that wait for each other: each of the 2 threads takes exactly one.
        std::atomic<int> arrived{0};
        parallel_for(2, 2, 1, [&](std::size_t, std::size_t) {
            arrived.fetch_add(1);
            while (arrived.load() < 2) std::this_thread::yield();
            const std::lock_guard lock(m);
            into.insert(std::this_thread::get_id());
        });
    };
    collect(before);
    // What shows the pool is used: it has made a thread (a fallback to threads of the call's own
    // would leave it empty). Equal ids alone would not: an exited thread's id can be reused.
    REQUIRE(thread_pool::shared().size() >= 1);
    collect(after);
    CHECK(before.size() == 2);
    CHECK(before == after);
}

TEST_CASE("a parallel_for inside a parallel_for's body makes its own threads and stays right", "[core][parallel]") {
    // The outer call holds the shared pool, so every inner one is refused it and falls back.
    constexpr std::size_t outer = 8, inner = 1000;
    std::vector<std::vector<int>> seen(outer);
    parallel_for(outer, 2, 1, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) seen[i] = visits(inner, 2, 16);
    });
    for (const auto& v : seen) {
        REQUIRE(v.size() == inner);
        CHECK(each_once(v));
    }
}

TEST_CASE("parallel_for called from two threads at once: both right", "[core][parallel]") {
    std::vector<int> a, b;
    bool a_ok = false, b_ok = false;
    for (int round = 0; round < 50; ++round) {
        std::jthread other([&] { b = visits(20000, 2, 64); });
        a = visits(20000, 2, 64);
        other.join();
        a_ok = each_once(a);
        b_ok = each_once(b);
        if (!a_ok || !b_ok) break;
    }
    CHECK(a_ok);
    CHECK(b_ok);
}

TEST_CASE("a chunk's exception reaches the caller, and the pool works after it", "[core][parallel]") {
    std::atomic<int> calls{0};
    CHECK_THROWS_AS(parallel_for(1000, 2, 1,
                                 [&](std::size_t begin, std::size_t) {
                                     calls.fetch_add(1);
                                     if (begin == 500) throw std::runtime_error("chunk 500");
                                 }),
                    std::runtime_error);
    CHECK(calls.load() >= 1);
    // The pool was given back despite the exception, and parallel_for still works.
    int ran = 0;
    auto task = [&]() noexcept { ++ran; };
    CHECK(thread_pool::shared().try_run(0, task));
    CHECK(ran == 1);
    CHECK(each_once(visits(3000, 2, 10)));
}
