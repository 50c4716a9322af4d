// The sharded photon pass (trace/batch_sharing.hpp) checked without MPI: R = 1, 2, 3 simulated
// processes (threads, bytes through memory) with 1 or 2 threads each must give exactly the
// one-process pass: the same records in the same order with the same bits, and the same
// pass_stats (every count, the give-up flag and note), for passes stopped by the "N stored" rule
// in the middle of a batch (several records a path: the last path is cut), by the give-up bound
// (no record) and by the cap (rare records); and a process that throws makes every process throw
// its message (all throw the same sharing_failure). The oracle is the one-process run, itself checked against a by-hand replay in
// emission_test.cpp.
#include "airball.hpp"
#include "record_policies.hpp"
#include "../support/memory_sharing.hpp"

#include <photon/trace/jensen.hpp>
#include <photon/trace/tracer.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

using photon::dvec3;
using scene_t = photon::scene<photon::sphere, photon::plane>;

namespace {

using photon::test::airball;
using photon::test::airball_two_lights;
using photon::test::never_records;
using photon::test::rare_records;
using photon::test::record_every_hit;
using photon::test::tickets;

/// Throws at the first event of every path when `fail` is set (the failing process). The other
/// processes' paths wait at their events until the failing process has traced one: with chunks
/// claimed as the processes come free, a fast process could otherwise claim every chunk of every
/// batch (it did once in CI, under load), and the failing one would trace nothing and never throw.
/// A batch has 8 chunks here, so the failing process always finds one while the others wait.
struct throws_when {
    bool fail;
    std::atomic<bool>* failed_once;
    template <class Hit, class Rng, class Sink>
    photon::event_step at_event(const photon::path_event<Hit>&, Rng&, Sink&) const {
        if (fail) {
            failed_once->store(true);
            throw std::domain_error("injected failure on this rank");
        }
        while (!failed_once->load()) std::this_thread::sleep_for(std::chrono::microseconds(50));
        return photon::event_step::stop(photon::path_end::absorbed);
    }
};

struct pass {
    std::vector<photon::photon_t> records;
    std::vector<std::uint64_t> emitted; // per light
    photon::pass_stats stats;
};

/// The bits of every field (not memcmp: padding bytes are indeterminate).
template <class V>
bool same_bits(const V& a, const V& b) {
    for (int k = 0; k < V::length(); ++k)
        if (std::memcmp(&a[k], &b[k], sizeof(a[k])) != 0) return false;
    return true;
}
bool same_record(const photon::photon_t& a, const photon::photon_t& b) {
    return same_bits(a.position(), b.position()) && same_bits(a.direction(), b.direction()) &&
           same_bits(a.power(), b.power()) && a.surface() == b.surface();
}
bool same_record(const photon::deposit& a, const photon::deposit& b) {
    return same_bits(a.position, b.position) && same_bits(a.direction, b.direction) &&
           same_bits(a.normal, b.normal) && same_bits(a.power, b.power) && a.surface == b.surface &&
           a.bounces == b.bounces && a.specular_path == b.specular_path;
}
/// The same records in the same order with the same bits.
template <class T>
bool same_records(const std::vector<T>& a, const std::vector<T>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!same_record(a[i], b[i])) return false;
    return true;
}

void check_same_stats(const photon::pass_stats& a, const photon::pass_stats& b) {
    CHECK(a.kind == b.kind);
    CHECK(a.requested == b.requested);
    CHECK(a.stored == b.stored);
    CHECK(a.emitted == b.emitted);
    CHECK(a.escaped == b.escaped);
    CHECK(a.bounce_limit == b.bounce_limit);
    CHECK(a.opaque_first_hit == b.opaque_first_hit);
    CHECK(a.non_finite == b.non_finite);
    CHECK(a.absorbed == b.absorbed);
    CHECK(a.skipped == b.skipped);
    CHECK(a.gave_up == b.gave_up);
    CHECK(a.streams == b.streams);
    CHECK(a.note == b.note);
}

enum class which { every_hit, rare, never };

template <class Bundle>
pass run(const scene_t& s, which w, unsigned threads, std::size_t batch, photon::batch_sharing* sharing) {
    photon::photon_tracer<scene_t, Bundle> tracer(s, {.seed = 5,
                                                      .give_up_after = 2000,
                                                      .max_emitted_per_photon = 3,
                                                      .threads = threads,
                                                      .streams = photon::stream_mode::keyed,
                                                      .batch = batch,
                                                      .sharing = sharing});
    pass out;
    const auto take = [&](std::size_t, std::vector<photon::photon_t>& r, std::uint64_t emitted) {
        out.records.insert(out.records.end(), r.begin(), r.end());
        out.emitted.push_back(emitted);
    };
    switch (w) {
    case which::every_hit:
        out.stats = tracer.template trace_pass<photon::photon_t>(
            photon::photon_kind::global, 4001, record_every_hit<decltype(tracer.global_policy())>{tracer.global_policy()},
            take);
        break;
    case which::rare:
        out.stats = tracer.template trace_pass<photon::photon_t>(photon::photon_kind::global, 1000,
                                                                 rare_records<decltype(tracer.global_policy())>{tracer.global_policy()}, take);
        break;
    case which::never:
        out.stats = tracer.template trace_pass<photon::photon_t>(photon::photon_kind::global, 1000, never_records{}, take);
        break;
    }
    return out;
}

} // namespace

TEMPLATE_TEST_CASE("a pass shared by 1, 2, 3 processes is the one-process pass, bit for bit", "[emission][sharing]",
                   photon::spec_bundle, photon::physical_bundle) {
    for (const bool two_lights : {false, true}) {
        const scene_t s = two_lights ? airball_two_lights() : airball();
        for (const which w : {which::every_hit, which::rare, which::never}) {
            for (const std::size_t batch : {std::size_t(0), std::size_t(7), std::size_t(1000)}) {
                const pass alone = run<TestType>(s, w, 1, batch, nullptr);
                // The regimes under test.
                if (w == which::every_hit) {
                    REQUIRE(alone.stats.stored == 4001);
                    REQUIRE_FALSE(alone.stats.gave_up);
                } else {
                    REQUIRE(alone.stats.gave_up);
                }
                for (const unsigned ranks : {1u, 2u, 3u}) {
                    // Records to every process, and to process 0 only (photon-shoot's sharing: the
                    // others take the same counts from the outcomes alone and hand over no records);
                    // chunks by the speed split, and claimed from a shared counter.
                    for (const auto& [at_root, mode] : {std::pair{false, tickets::none}, std::pair{true, tickets::none},
                                                       std::pair{false, tickets::shared}, std::pair{true, tickets::shared}}) {
                        for (const unsigned threads : {1u, 2u}) {
                            INFO("lights " << s.lights().size() << ", policy " << int(w) << ", batch " << batch << ", "
                                           << ranks << " ranks x " << threads << " threads, records "
                                           << (at_root ? "at rank 0" : "everywhere") << ", chunks "
                                           << (mode == tickets::shared ? "claimed" : "split") << ", seed 5");
                            photon::test::memory_group group(ranks, threads, mode);
                            for (unsigned r = 0; r < ranks; ++r) group.at(r).keep_records_at_root(at_root);
                            std::vector<pass> got(ranks);
                            const auto errors = group.run([&](unsigned r) {
                                got[r] = run<TestType>(s, w, threads, batch, &group.at(r));
                            });
                            for (unsigned r = 0; r < ranks; ++r) {
                                INFO("rank " << r);
                                REQUIRE_FALSE(errors[r]);
                                if (at_root && r > 0) CHECK(got[r].records.empty());
                                else CHECK(same_records(got[r].records, alone.records));
                                CHECK(got[r].emitted == alone.emitted);
                                check_same_stats(got[r].stats, alone.stats);
                            }
                            // What was sent covers at least every emitted photon's outcome (4 bytes)
                            // and every taken record once (rank 0 sends none when they stay there).
                            std::size_t sent = 0;
                            for (unsigned r = 0; r < ranks; ++r) sent += group.sent(r);
                            if (!at_root)
                                CHECK(sent >= 4 * alone.stats.emitted +
                                                   sizeof(photon::photon_t) * alone.records.size());
                            else
                                CHECK(sent >= 4 * alone.stats.emitted);
                        }
                    }
                }
            }
        }
    }
}

TEST_CASE("Jensen's maps shared by 2 and 3 processes are one process's deposits", "[emission][sharing]") {
    const scene_t& s = airball();
    const photon::jensen_tracer alone_tracer(s, {.seed = 9, .threads = 1});
    const auto caustic = alone_tracer.shoot_caustic(3000);
    const auto global = alone_tracer.shoot_global(5000);
    REQUIRE(global.deposits.size() == 5000);
    for (const tickets mode : {tickets::none, tickets::shared})
    for (const unsigned ranks : {2u, 3u}) {
        INFO(ranks << " ranks, seed 9, chunks " << (mode == tickets::shared ? "claimed" : "split"));
        photon::test::memory_group group(ranks, 1, mode);
        std::vector<photon::jensen_result> c(ranks), g(ranks);
        const auto errors = group.run([&](unsigned r) {
            const photon::jensen_tracer tracer(s, {.seed = 9, .threads = 1, .sharing = &group.at(r)});
            c[r] = tracer.shoot_caustic(3000);
            g[r] = tracer.shoot_global(5000);
        });
        for (unsigned r = 0; r < ranks; ++r) {
            REQUIRE_FALSE(errors[r]);
            CHECK(same_records(c[r].deposits, caustic.deposits));
            CHECK(same_records(g[r].deposits, global.deposits));
            check_same_stats(c[r].stats, caustic.stats);
            check_same_stats(g[r].stats, global.stats);
        }
    }
}

TEST_CASE("a process that throws makes every process throw its message", "[emission][sharing]") {
    const scene_t& s = airball();
    for (const tickets mode : {tickets::none, tickets::shared})
    for (const unsigned ranks : {2u, 3u}) {
        for (unsigned bad = 0; bad < ranks; ++bad) {
            INFO(ranks << " ranks, rank " << bad << " throws, chunks " << (mode == tickets::shared ? "claimed" : "split"));
            photon::test::memory_group group(ranks, 1, mode);
            std::atomic<bool> failed_once{false};
            const auto errors = group.run([&](unsigned r) {
                photon::photon_tracer<scene_t> tracer(
                    s, {.threads = 1, .streams = photon::stream_mode::keyed, .sharing = &group.at(r)});
                (void)tracer.template trace_pass<photon::photon_t>(
                    photon::photon_kind::global, 1000, throws_when{r == bad, &failed_once},
                    [](std::size_t, std::vector<photon::photon_t>&, std::uint64_t) {});
            });
            for (unsigned r = 0; r < ranks; ++r) {
                INFO("rank " << r);
                REQUIRE(errors[r]);
                // Every rank, the failed one too, leaves by the same sharing_failure (the failed
                // one has told the others: it must not report again in a collective of its own).
                try {
                    std::rethrow_exception(errors[r]);
                } catch (const photon::sharing_failure& e) {
                    CHECK(e.rank == bad);
                    CHECK_THAT(e.what(), Catch::Contains("injected failure on this rank"));
                } catch (...) {
                    FAIL("rank " << r << " did not throw photon::sharing_failure");
                }
            }
        }
    }
}

namespace {

/// The rule `Rule`, slowed down by a sleep at every event when `slow` (a process on a busy core).
template <class Rule>
struct slow_when {
    Rule rule;
    bool slow;
    template <class Hit, class Rng, class Sink>
    photon::event_step at_event(const photon::path_event<Hit>& e, Rng& rng, Sink& out) const {
        if (slow) std::this_thread::sleep_for(std::chrono::microseconds(100));
        return rule.at_event(e, rng, out);
    }
};

} // namespace

// Chunks claimed as the processes come free: a process that is slow (rank 1 sleeps 100 us at every
// event, so a chunk of 512 paths takes it ~0.1 s, against ~0.1 ms for rank 0 here and ~1 ms under
// the sanitizers) claims fewer chunks, and the pass is still the one-process pass bit for bit.
// Rejects a hand-out that ignores speed (a fixed split would give rank 1 half of the 32 chunks:
// draws equal within one) and a merge that depends on who traced what; it would take rank 0
// slowed down ~25 times more than rank 1's sleeps for rank 1 to reach 6 chunks and the check to
// fail.
TEST_CASE("chunks handed out as processes come free: a slow process traces fewer, the same bits", "[emission][sharing]") {
    const scene_t& s = airball();
    using tracer_t = photon::photon_tracer<scene_t, photon::spec_bundle>;
    const auto shoot = [&](photon::batch_sharing* sharing, bool slow) {
        tracer_t tracer(s, {.seed = 3, .threads = 1, .streams = photon::stream_mode::keyed, .batch = 16384, .sharing = sharing});
        pass out;
        out.stats = tracer.template trace_pass<photon::photon_t>(
            photon::photon_kind::global, 3000, slow_when<decltype(tracer.global_policy())>{tracer.global_policy(), slow},
            [&](std::size_t, std::vector<photon::photon_t>& r, std::uint64_t emitted) {
                out.records.insert(out.records.end(), r.begin(), r.end());
                out.emitted.push_back(emitted);
            });
        return out;
    };
    const pass alone = shoot(nullptr, false);
    REQUIRE(alone.stats.stored == 3000);
    REQUIRE(alone.stats.emitted <= 16384); // one batch of 32 chunks
    photon::test::memory_group group(2, 1, tickets::shared);
    std::vector<pass> got(2);
    const auto errors = group.run([&](unsigned r) { got[r] = shoot(&group.at(r), r == 1); });
    for (unsigned r = 0; r < 2; ++r) {
        INFO("rank " << r << ", seed 3");
        REQUIRE_FALSE(errors[r]);
        CHECK(same_records(got[r].records, alone.records));
        CHECK(got[r].emitted == alone.emitted);
        check_same_stats(got[r].stats, alone.stats);
    }
    // Each chunk's ticket went to one process, and each process drew one closing ticket.
    CHECK(group.counter() == 32 + 2);
    CHECK(group.draws(0) > 4 * group.draws(1));
}

// The merge refuses a hand-out that breaks the rule: with every process drawing from a counter
// of its own, every process claims every chunk (a chunk traced twice); with a counter that skips
// a ticket, one chunk is traced by nobody. Every process throws the same message.
TEST_CASE("a chunk traced by two processes, or by none, is refused on every process", "[emission][sharing]") {
    const scene_t& s = airball();
    for (const auto& [mode, message] : {std::pair{tickets::each_own, "traced by processes 0 and 1"},
                                        std::pair{tickets::skip_one, "chunk 2 of a batch was traced by no process"}}) {
        for (const unsigned ranks : {2u, 3u}) {
            INFO(ranks << " ranks, expecting '" << message << "'");
            photon::test::memory_group group(ranks, 1, mode);
            const auto errors = group.run([&](unsigned r) {
                photon::photon_tracer<scene_t> tracer(
                    s, {.threads = 1, .streams = photon::stream_mode::keyed, .batch = 4096, .sharing = &group.at(r)});
                (void)tracer.shoot_global(1000);
            });
            for (unsigned r = 0; r < ranks; ++r) {
                INFO("rank " << r);
                REQUIRE(errors[r]);
                try {
                    std::rethrow_exception(errors[r]);
                } catch (const std::exception& e) {
                    CHECK_THAT(e.what(), Catch::Contains(message));
                }
            }
        }
    }
}

// speed_split (trace/batch_sharing.hpp): the ranges follow the processes' speeds, tile the items in
// rank order whatever the numbers, and fall back to the even split when no speed is known.
TEST_CASE("speed_split: ranges in proportion to speed, always tiling the items", "[emission][sharing][split]") {
    using photon::speed_split;
    using v = std::vector<std::size_t>;
    using d = std::vector<double>;
    // No speed known: share_begin's even split.
    CHECK(speed_split(10, 3, v{}, d{}) == v{0, 3, 6, 10});
    CHECK(speed_split(10, 2, v{0, 0}, d{1, 1}) == v{0, 5, 10});
    CHECK(speed_split(10, 2, v{5, 5}, d{0, std::nan("")}) == v{0, 5, 10});
    CHECK(speed_split(10, 2, v{5}, d{1}) == v{0, 5, 10}); // numbers for another process count
    // Proportional: 100 and 300 items a second share 40 items 10 and 30.
    CHECK(speed_split(40, 2, v{100, 300}, d{1, 1}) == v{0, 10, 40});
    CHECK(speed_split(40, 2, v{100, 100}, d{1, 3}) == v{0, 30, 40});
    // Rounded to nearest, not truncated: speeds 2 and 1 share 10 items 6.67 and 3.33.
    CHECK(speed_split(10, 2, v{2, 1}, d{1, 1}) == v{0, 7, 10});
    // A process of unknown speed gets the mean of the others'.
    CHECK(speed_split(30, 3, v{10, 0, 10}, d{1, 1, 1}) == v{0, 10, 20, 30});
    // Clamped within [mean / 4, 4 mean]: speeds 1 and 1000 (mean 500.5) count as 125.125 and 1000.
    CHECK(speed_split(1125, 2, v{1, 1000}, d{1, 1}) == v{0, 125, 1125});
    // And from above: speeds 1, 1, 1, 1, 100 (mean 20.8) count as 5.2 four times and 83.2 (without
    // the upper clamp, the bounds would be 0, 4, 9, 13, 18, 104).
    CHECK(speed_split(104, 5, v{1, 1, 1, 1, 100}, d{1, 1, 1, 1, 1}) == v{0, 5, 10, 16, 21, 104});
    // A subnormal time (an infinite speed) counts as unknown, not as a NaN in the bounds.
    CHECK(speed_split(10, 2, v{5, 5}, d{1, 1e-320}) == v{0, 5, 10});
    // Whatever the numbers: from 0 to items, never decreasing.
    for (std::size_t items : {0u, 1u, 7u, 1000u})
        for (unsigned ranks : {1u, 2u, 3u, 5u}) {
            v done(ranks);
            d secs(ranks);
            for (unsigned r = 0; r < ranks; ++r) {
                done[r] = (r * 37) % 5;
                secs[r] = r % 2 ? 1e-9 : 1e9;
            }
            const v b = speed_split(items, ranks, done, secs);
            REQUIRE(b.size() == ranks + 1);
            CHECK(b.front() == 0);
            CHECK(b.back() == items);
            for (unsigned r = 0; r < ranks; ++r) CHECK(b[r] <= b[r + 1]);
        }
}
