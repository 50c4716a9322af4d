// Emission written once (trace/emission.hpp) with paths that leave 0, 1 or many records: the
// records, their order, their bits and the counts are those of a by-hand replay of each photon's
// own stream (the first N records by index), for any thread count and batch size; the give-up
// bounds and the photon-count rule; stream ids that keep the old keys. No test looks at a clock.
#include "airball.hpp"
#include "record_policies.hpp"

#include <photon/trace/tracer.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

using photon::dvec3;
using scene_t = photon::scene<photon::sphere, photon::plane>;

namespace {

using photon::test::airball;
using photon::test::airball_two_lights;
using photon::test::never_records;
using photon::test::rare_records;
using photon::test::record_every_hit;

bool same_bits(const photon::photon_t& a, const photon::photon_t& b) {
    const dvec3* pa[] = {&a.position(), &a.direction(), &a.power()};
    const dvec3* pb[] = {&b.position(), &b.direction(), &b.power()};
    for (int v = 0; v < 3; ++v)
        for (int k = 0; k < 3; ++k)
            if (std::bit_cast<std::uint64_t>((*pa[v])[k]) != std::bit_cast<std::uint64_t>((*pb[v])[k])) return false;
    return a.surface() == b.surface();
}

/// Index of the first record that differs, or -1.
long first_difference(const std::vector<photon::photon_t>& a, const std::vector<photon::photon_t>& b) {
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        if (!same_bits(a[i], b[i])) return long(i);
    return a.size() == b.size() ? -1 : long(std::min(a.size(), b.size()));
}

struct run_result {
    std::vector<photon::photon_t> records;
    std::vector<std::uint64_t> emitted; // per light
    photon::pass_stats stats;
};

template <class Bundle>
run_result run_multi(const scene_t& s, unsigned threads, std::size_t batch, std::size_t n) {
    photon::photon_tracer<scene_t, Bundle> tracer(
        s, {.seed = 5, .threads = threads, .streams = photon::stream_mode::keyed, .batch = batch});
    const record_every_hit<decltype(tracer.global_policy())> policy{tracer.global_policy()};
    run_result out;
    out.stats = tracer.template trace_pass<photon::photon_t>(
        photon::photon_kind::global, n, policy,
        [&](std::size_t, std::vector<photon::photon_t>& records, std::uint64_t emitted) {
            out.records.insert(out.records.end(), records.begin(), records.end());
            out.emitted.push_back(emitted);
        });
    return out;
}

// SPPM's shape: a side effect only (a shared counter, thread-safe), no record; stops where the
// roulette rule would stick.
struct count_hits {
    std::atomic<std::uint64_t>* hits;
    template <class Hit, class Rng, class Sink>
    photon::event_step at_event(const photon::path_event<Hit>& e, Rng& rng, Sink&) const {
        hits->fetch_add(1, std::memory_order_relaxed);
        photon::no_records none;
        const auto step = rule.at_event(e, rng, none); // where the rule would stick, it stops
        return step.stops ? photon::event_step::stop(photon::path_end::absorbed) : step;
    }
    photon::roulette_events<photon::spec_directions, photon::spec_flux> rule;
};

} // namespace

TEMPLATE_TEST_CASE("many records a path: the first N by index, for any thread count and batch size",
                   "[emission]", photon::spec_bundle, photon::physical_bundle) {
    for (const bool two_lights : {false, true}) {
        const scene_t s = two_lights ? airball_two_lights() : airball();
        const std::size_t n = 4001; // odd: with two lights the shares are 2001 and 2000
        // The oracle: replay each light's indices one by one from their own streams, walking with
        // the same policy, and keep the first share records (the last path cut where they end).
        photon::photon_tracer<scene_t, TestType> tracer(s, {.seed = 5});
        const record_every_hit<decltype(tracer.global_policy())> policy{tracer.global_policy()};
        const auto shares = tracer.flux().shares(s.lights(), n);
        std::vector<photon::photon_t> replay;
        std::vector<std::uint64_t> replay_emitted;
        photon::pass_stats replay_ends;
        for (std::uint32_t k = 0; k < s.lights().size(); ++k) {
            std::vector<photon::photon_t> mine;
            std::uint64_t i = 0;
            for (; mine.size() < shares[k]; ++i) {
                auto rng = TestType::rng::keyed(photon::stream_id{.seed = 5, .light = k, .pass = photon::stream_pass::global,
                                                                  .iteration = 0, .index = i});
                photon::photon_t p(s.lights()[k].location, tracer.directions().emit(rng),
                                   tracer.flux().emitted_power(s.lights()[k]));
                replay_ends.count(tracer.walk(p, rng, policy, mine));
            }
            mine.resize(shares[k]);
            replay.insert(replay.end(), mine.begin(), mine.end());
            replay_emitted.push_back(i);
        }
        REQUIRE(replay.size() == n);
        // The regime under test: more records than photons (several a path).
        std::uint64_t replay_total = 0;
        for (const auto e : replay_emitted) replay_total += e;
        REQUIRE(replay_total < n);
        for (const unsigned threads : {1u, 2u, 3u}) {
            for (const std::size_t batch : {std::size_t(0), std::size_t(1), std::size_t(7), std::size_t(1000)}) {
                INFO("lights " << s.lights().size() << ", threads " << threads << ", batch " << batch << ", seed 5");
                const run_result r = run_multi<TestType>(s, threads, batch, n);
                CHECK(first_difference(r.records, replay) == -1);
                CHECK(r.emitted == replay_emitted);
                CHECK(r.stats.stored == n);
                CHECK(r.stats.emitted == replay_emitted[0] + (two_lights ? replay_emitted[1] : 0));
                CHECK(r.stats.escaped == replay_ends.escaped);
                CHECK(r.stats.bounce_limit == replay_ends.bounce_limit);
                CHECK(r.stats.non_finite == replay_ends.non_finite);
                CHECK_FALSE(r.stats.gave_up);
            }
        }
    }
}

TEST_CASE("a photon-count rule with a side-effect policy: no records, no give-up", "[emission]") {
    // SPPM's shape: every path only adds to a shared counter (thread-safe), nothing is recorded,
    // and the light stops at a number of photons emitted, not of records.
    const scene_t& s = airball();
    std::uint64_t reference_hits = 0;
    for (const unsigned threads : {1u, 2u, 3u}) {
        for (const std::size_t batch : {std::size_t(0), std::size_t(333)}) {
            INFO("threads " << threads << ", batch " << batch);
            photon::photon_tracer<scene_t> tracer(
                s, {.seed = 3, .give_up_after = 10, .threads = threads, .streams = photon::stream_mode::keyed,
                    .batch = batch});
            std::atomic<std::uint64_t> hits{0};
            const count_hits policy{&hits, tracer.global_policy()};
            std::size_t recorded = 0;
            const auto stats = tracer.template trace_pass<photon::photon_t>(
                photon::photon_kind::global, {photon::stop_rule{.photons = 5000}}, policy,
                [&](std::size_t, std::vector<photon::photon_t>& r, std::uint64_t) { recorded += r.size(); }, 1, 0);
            CHECK(stats.emitted == 5000); // give_up_after = 10 does not apply: no record target
            CHECK(stats.stored == 0);
            CHECK(recorded == 0);
            CHECK_FALSE(stats.gave_up);
            CHECK(stats.absorbed + stats.escaped + stats.bounce_limit == 5000);
            if (reference_hits == 0) reference_hits = hits.load();
            CHECK(hits.load() == reference_hits); // the same paths on any thread count
            CHECK(hits.load() >= 5000);           // every airball photon hits something at least once
        }
    }
}

TEST_CASE("the give-up bounds hold for a multi-record policy, at any thread count and batch size", "[emission]") {
    const scene_t& s = airball();
    std::uint64_t reference_stored = 0;
    for (const unsigned threads : {1u, 2u, 3u}) {
        for (const std::size_t batch : {std::size_t(0), std::size_t(1), std::size_t(999)}) {
            INFO("threads " << threads << ", batch " << batch);
            photon::photon_tracer<scene_t> tracer(
                s, {.give_up_after = 2000, .max_emitted_per_photon = 3, .threads = threads,
                    .streams = photon::stream_mode::keyed, .batch = batch});
            const auto none = [](std::size_t, std::vector<photon::photon_t>&, std::uint64_t) {};
            // No record ever: stops at give_up_after exactly (before the cap of 3000), with a note.
            const auto a = tracer.template trace_pass<photon::photon_t>(photon::photon_kind::global, 1000,
                                                                        never_records{}, none);
            CHECK(a.gave_up);
            CHECK(a.emitted == 2000);
            CHECK(a.absorbed + a.escaped == 2000); // stopped at its first hit, or hit nothing
            CHECK(a.absorbed > 0);
            CHECK(a.stored == 0);
            CHECK_THAT(a.note, Catch::Contains("stored 0 of 1000 photons in 2000 emitted"));
            // Rare records: the cap, 3 times the target of 1000.
            const auto b = tracer.template trace_pass<photon::photon_t>(
                photon::photon_kind::global, 1000, rare_records{tracer.global_policy()}, none);
            CHECK(b.gave_up);
            CHECK(b.emitted == 3000);
            REQUIRE(b.stored > 0); // the regime the test is about: some records, fewer than the target
            REQUIRE(b.stored < 1000);
            if (reference_stored == 0) reference_stored = b.stored;
            CHECK(b.stored == reference_stored);
        }
    }
    // Neither a record nor a photon limit: refused, not an endless loop.
    photon::photon_tracer<scene_t> tracer(s, {.streams = photon::stream_mode::keyed});
    CHECK_THROWS_AS(tracer.template trace_pass<photon::photon_t>(
                        photon::photon_kind::global, {photon::stop_rule{}}, never_records{},
                        [](std::size_t, std::vector<photon::photon_t>&, std::uint64_t) {}, 0, 1),
                    std::invalid_argument);
}

TEST_CASE("stream ids keep the old keys, iterations and passes get other streams", "[emission][keys]") {
    // The old scheme: the caustic pass keyed (seed, light, i), the global pass (seed, light, i | 2^63).
    for (const std::uint64_t index : {std::uint64_t(0), std::uint64_t(1), std::uint64_t(123456789)}) {
        INFO("index " << index);
        const photon::stream_id caustic{.seed = 7, .light = 2, .pass = photon::stream_pass::caustic, .index = index};
        photon::stream_id global = caustic;
        global.pass = photon::stream_pass::global;
        CHECK(photon::stream_key(caustic) == photon::stream_key(7, 2, index));
        CHECK(photon::stream_key(global) == photon::stream_key(7, 2, index | (std::uint64_t(1) << 63)));
        // Written out as keys.hpp documents it before stream ids: SplitMix64's output `index` on the
        // base mix64(seed ^ mix64((light << 40) ^ 0x5851f42d4c957f2d)).
        const std::uint64_t base = photon::mix64(7 ^ photon::mix64((std::uint64_t(2) << 40) ^ 0x5851f42d4c957f2dULL));
        CHECK(photon::stream_key(caustic) == photon::mix64(base + (index + 1) * 0x9e3779b97f4a7c15ULL));
        // The RNGs open the same stream through either spelling.
        auto a = photon::spec_rand::keyed(caustic), b = photon::spec_rand::keyed(7, 2, index);
        auto c = photon::pcg32::keyed(caustic), d = photon::pcg32::keyed(7, 2, index);
        for (int k = 0; k < 40; ++k) {
            CHECK(a.rand() == b.rand());
            CHECK(c.next() == d.next());
        }
        // An SPPM iteration > 0 and another light open other streams.
        photon::stream_id later = caustic;
        later.iteration = 1;
        CHECK(photon::stream_key(later) != photon::stream_key(caustic));
        CHECK(photon::stream_key(later) != photon::stream_key(global));
        photon::stream_id other_light = caustic;
        other_light.light = 3;
        CHECK(photon::stream_key(other_light) != photon::stream_key(caustic));
    }
    // Iterations 0..999 of one (seed, light) have distinct bases, so no two share a key family.
    std::vector<std::uint64_t> bases;
    for (std::uint64_t it = 0; it < 1000; ++it) bases.push_back(photon::stream_base(7, 2, it));
    std::sort(bases.begin(), bases.end());
    CHECK(std::adjacent_find(bases.begin(), bases.end()) == bases.end());
}
