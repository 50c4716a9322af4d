// Keyed runs give the same photons (same photons, same order, same bits) and the same counts for
// any thread count and any batch size, under both bundles; the spec bundle on one thread keeps the
// single srand(seed) sequence. No test here looks at a clock.
#include "airball.hpp"

#include <photon/trace/tracer.hpp>

#include <catch2/catch.hpp>

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

using photon::dvec3;
using scene_t = photon::scene<photon::sphere, photon::plane>;

namespace {

using photon::test::airball;
using photon::test::airball_two_lights;

bool same_bits(const dvec3& a, const dvec3& b) {
    for (int k = 0; k < 3; ++k)
        if (std::bit_cast<std::uint64_t>(a[k]) != std::bit_cast<std::uint64_t>(b[k])) return false;
    return true;
}

/// Index of the first photon that differs in any bit, or -1 if the two runs stored the same ones.
template <class Storage>
long first_difference(const Storage& a, const Storage& b) {
    if (a.size() != b.size()) return long(std::min(a.size(), b.size()));
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!same_bits(a[i].position(), b[i].position()) || !same_bits(a[i].direction(), b[i].direction()) ||
            !same_bits(a[i].power(), b[i].power()) || a[i].surface() != b[i].surface())
            return long(i);
    return -1;
}

bool same_counts(const photon::pass_stats& a, const photon::pass_stats& b) {
    return a.stored == b.stored && a.emitted == b.emitted && a.escaped == b.escaped &&
           a.bounce_limit == b.bounce_limit && a.opaque_first_hit == b.opaque_first_hit &&
           a.non_finite == b.non_finite && a.gave_up == b.gave_up && a.note == b.note;
}

template <class Bundle>
photon::shoot_result<typename Bundle::storage> run(const scene_t& s, unsigned threads, std::size_t batch,
                                                   photon::stream_mode streams, std::size_t n = 3000) {
    photon::photon_tracer<scene_t, Bundle> tracer(
        s, {.seed = 7, .threads = threads, .streams = streams, .batch = batch});
    return tracer.shoot({n, n});
}

} // namespace

TEMPLATE_TEST_CASE("keyed runs store the same photons for any thread count and batch size", "[parallel]",
                   photon::spec_bundle, photon::physical_bundle) {
    for (const bool two_lights : {false, true}) {
        const scene_t s = two_lights ? airball_two_lights() : airball();
        const auto reference = run<TestType>(s, 1, 0, photon::stream_mode::keyed);
        REQUIRE(reference.caustic.stats.stored == 3000);
        REQUIRE(reference.global.stats.stored == 3000);
        CHECK(reference.caustic.stats.streams == photon::stream_mode::keyed);
        for (const unsigned threads : {1u, 2u, 3u, 8u}) {
            for (const std::size_t batch : {std::size_t(0), std::size_t(1), std::size_t(7), std::size_t(1000),
                                            std::size_t(50000)}) {
                INFO("lights " << (two_lights ? 2 : 1) << ", threads " << threads << ", batch " << batch);
                const auto r = run<TestType>(s, threads, batch, photon::stream_mode::keyed);
                CHECK(r.caustic.stats.threads == threads);
                CHECK(first_difference(r.caustic.photons, reference.caustic.photons) == -1);
                CHECK(first_difference(r.global.photons, reference.global.photons) == -1);
                CHECK(same_counts(r.caustic.stats, reference.caustic.stats));
                CHECK(same_counts(r.global.stats, reference.global.stats));
            }
        }
    }
}

TEST_CASE("the spec bundle: one srand sequence on one thread, the keyed sample on several", "[parallel]") {
    const scene_t& s = airball();
    const auto sequential = run<photon::spec_bundle>(s, 1, 0, photon::stream_mode::sequential);
    const auto automatic_one = run<photon::spec_bundle>(s, 1, 0, photon::stream_mode::automatic);
    CHECK(automatic_one.caustic.stats.streams == photon::stream_mode::sequential);
    CHECK(first_difference(automatic_one.caustic.photons, sequential.caustic.photons) == -1);
    CHECK(first_difference(automatic_one.global.photons, sequential.global.photons) == -1);

    // Sequential means one thread, whatever was asked for.
    const auto sequential_four = run<photon::spec_bundle>(s, 4, 0, photon::stream_mode::sequential);
    CHECK(sequential_four.caustic.stats.threads == 1);
    CHECK(first_difference(sequential_four.global.photons, sequential.global.photons) == -1);

    // Several threads: keyed, identical for 2 and 5 threads and to keyed on one thread...
    const auto keyed_one = run<photon::spec_bundle>(s, 1, 0, photon::stream_mode::keyed);
    for (const unsigned threads : {2u, 5u}) {
        INFO("threads " << threads);
        const auto r = run<photon::spec_bundle>(s, threads, 0, photon::stream_mode::automatic);
        CHECK(r.caustic.stats.streams == photon::stream_mode::keyed);
        CHECK(first_difference(r.caustic.photons, keyed_one.caustic.photons) == -1);
        CHECK(first_difference(r.global.photons, keyed_one.global.photons) == -1);
    }
    // ...and a different sample from the single sequence.
    CHECK(first_difference(keyed_one.caustic.photons, sequential.caustic.photons) == 0);
}

TEST_CASE("the physical bundle is keyed on any thread count, one included", "[parallel]") {
    const scene_t& s = airball();
    const auto one = run<photon::physical_bundle>(s, 1, 0, photon::stream_mode::automatic);
    CHECK(one.caustic.stats.streams == photon::stream_mode::keyed);
    const auto four = run<photon::physical_bundle>(s, 4, 0, photon::stream_mode::automatic);
    CHECK(first_difference(one.caustic.photons, four.caustic.photons) == -1);
    CHECK(first_difference(one.global.photons, four.global.photons) == -1);
}

TEST_CASE("a keyed photon draws only from its own stream", "[parallel]") {
    // Replay photon indices by hand: the k-th stored caustic photon is the k-th index whose own
    // stream, traced alone, sticks.
    const scene_t& s = airball();
    photon::photon_tracer<scene_t> tracer(s, {.seed = 7, .threads = 2, .streams = photon::stream_mode::keyed});
    const auto r = tracer.shoot_caustic(50);
    REQUIRE(r.stats.stored == 50);
    std::vector<photon::photon_t> replayed;
    for (std::uint64_t i = 0; i < r.stats.emitted; ++i) {
        auto rng = photon::spec_rand::keyed(7, 0, i);
        photon::photon_t p(s.lights()[0].location, tracer.directions().emit(rng));
        if (tracer.caustic(p, rng) == photon::path_end::stored) replayed.push_back(p);
    }
    REQUIRE(replayed.size() == 50);
    CHECK(std::equal(replayed.begin(), replayed.end(), r.photons.begin()));
}

TEST_CASE("keyed runs keep the give-up bounds, at any thread count and batch size", "[parallel]") {
    // A glass ball above the light and only a floor below: nothing can be stored.
    photon::material glass;
    glass.alpha = 0.5;
    glass.ior = 1.5;
    photon::material floor;
    floor.diffuse = dvec3(0.5);
    scene_t up;
    up.add(photon::sphere{{0, 8, 0}, 1}, up.add_material(glass));
    up.add(photon::plane::through({0, 0, 0}, {0, 1, 0}), up.add_material(floor));
    up.add_light({"lamp", {0, 5, 0}, {1, 1, 1}});
    for (const unsigned threads : {1u, 2u, 3u}) {
        for (const std::size_t batch : {std::size_t(0), std::size_t(999)}) {
            INFO("threads " << threads << ", batch " << batch);
            photon::photon_tracer<scene_t> tracer(up, {.give_up_after = 20000, .threads = threads,
                                                       .streams = photon::stream_mode::keyed, .batch = batch});
            const auto r = tracer.shoot_caustic(100);
            CHECK(r.stats.stored == 0);
            CHECK(r.stats.gave_up);
            CHECK(r.stats.emitted == 20000);
            CHECK(r.stats.escaped + r.stats.opaque_first_hit + r.stats.bounce_limit == 20000);
        }
    }
    // The cap of max_emitted_per_photon times the share, when some photons do stick.
    const scene_t& s = airball();
    for (const unsigned threads : {1u, 2u}) {
        INFO("threads " << threads);
        photon::photon_tracer<scene_t> tracer(s, {.max_emitted_per_photon = 2, .threads = threads,
                                                  .streams = photon::stream_mode::keyed, .batch = 64});
        const auto r = tracer.shoot_caustic(1000);
        CHECK(r.stats.gave_up);
        CHECK(r.stats.emitted == 2000);
        CHECK(r.stats.stored + r.stats.discarded() == 2000);
    }
}

TEST_CASE("progress is reported on the calling thread up to the requested count", "[parallel]") {
    const scene_t& s = airball();
    std::vector<photon::progress_report> reports;
    photon::photon_tracer<scene_t, photon::physical_bundle> tracer(
        s, {.threads = 2, .progress = [&](const photon::progress_report& p) { reports.push_back(p); }});
    const auto r = tracer.shoot_global(5000);
    REQUIRE(!reports.empty());
    CHECK(reports.back().stored == 5000);
    CHECK(reports.back().emitted == r.stats.emitted);
    for (std::size_t i = 1; i < reports.size(); ++i) CHECK(reports[i].stored >= reports[i - 1].stored);
}

TEST_CASE("a keyed spec stream is glibc's recurrence over the key's words, made lazily", "[parallel]") {
    // Eager replay: ring words 3..33 from the key, then x[i] = x[i-3] + x[i-31], output x >> 1.
    for (const std::uint64_t key : {std::uint64_t(0), std::uint64_t(1), photon::stream_key(7, 2, 12345)}) {
        INFO("key " << key);
        std::uint32_t ring[34] = {};
        for (unsigned m = 3; m < 34; ++m)
            ring[m] = static_cast<std::uint32_t>(photon::mix64(key + m * 0x9e3779b97f4a7c15ULL));
        photon::glibc_rand lazy = photon::glibc_rand::from_key(key);
        int first_mismatch = -1;
        for (unsigned j = 0; j < 200 && first_mismatch < 0; ++j) {
            const std::uint32_t x = ring[(j + 3) % 34] + ring[(j + 31) % 34];
            ring[j % 34] = x;
            if (lazy() != static_cast<std::int32_t>(x >> 1)) first_mismatch = int(j);
        }
        CHECK(first_mismatch == -1);
    }
}
