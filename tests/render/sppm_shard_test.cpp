// SPPM sharded across simulated processes (render/sppm.hpp "Sharded", render/sppm_wire.hpp): R
// renderers in one process, each tracing its rank's rows and photon batches, exchanging the bytes
// as MPI would (every rank receives every rank's part, in rank order; each merges and updates only
// the pixels of its rows), must end, after the state round, with exactly the one-process image,
// radii and counts, on every rank, for R = 1, 2, 3 (and threads inside a rank). Before the state
// round a rank's own pixels already hold the one-process state.
// The batches may be handed out in any split and order (a claim, or tickets from a shared counter
// as photon-render-mpi's ranks draw them): the parts list their batches and every owner merges in
// batch order, so the bits are the same. The comparison can fail: batches relabelled so that the
// owners merge in another order give other bits. Malformed parts (and a batch in two parts or in
// none) are refused with an error, never read past their end. And the driver photon-render-mpi
// uses (iterate_sharded, any_stops) over a blocking exchange between threads, with and without
// tickets, and with the ranks building each iteration's grid together (a grid_team).
#include <photon/random/pcg32.hpp>
#include <photon/render/sppm.hpp>
#include <photon/render/sppm_shard.hpp>
#include <photon/scene/build.hpp>
#include <photon/scene/parser.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>

#include "thread_team.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <barrier>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <exception>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

using namespace photon;
using scene_t = scene<sphere, plane>;

namespace {

using bytes = std::vector<std::byte>;

scene_t cornell() {
    return make_scene<scene_t>(read_scene_file(std::string(PHOTON_SCENES_DIR) + "/cornell-glass.txt"));
}

sppm_options options() {
    sppm_options o;
    o.photons_per_iteration = 10'000;
    o.initial_radius = 0.3;
    o.batch_size = 1000; // 10 batches: 3 ranks take 3, 3, 4
    return o;
}

render_options shared(unsigned threads) {
    render_options s;
    s.width = 64;
    s.height = 48;
    s.seed = 21;
    s.threads = threads;
    return s;
}

constexpr int iterations = 3;

/// Where a photon part (sppm_wire.hpp's layout, read here on its own) holds each batch: the
/// byte of its index, its splat count on each of `owners` processes' pixels, and the byte of
/// each owner's first splat.
struct part_batch {
    std::size_t at = 0; ///< the batch index's byte
    std::uint32_t batch = 0;
    std::vector<std::uint64_t> counts;
    std::vector<std::size_t> splats_at;
};

std::vector<part_batch> batches_of(const bytes& part, std::size_t owners) {
    std::vector<part_batch> out;
    for (std::size_t at = 0; at < part.size();) {
        part_batch b;
        b.at = at;
        REQUIRE(part.size() - at >= 4 + 8 * owners);
        std::memcpy(&b.batch, part.data() + at, 4);
        at += 4;
        b.counts.resize(owners);
        std::memcpy(b.counts.data(), part.data() + at, 8 * owners);
        at += 8 * owners;
        for (const std::uint64_t c : b.counts) {
            b.splats_at.push_back(at);
            at += std::size_t(c) * splat_wire_bytes;
        }
        REQUIRE(at <= part.size());
        out.push_back(b);
    }
    return out;
}

/// R simulated ranks (rank r on threads[r % size] threads) through `iterations` sharded
/// iterations; `reorder` permutes the photon parts before every rank takes them (identity: MPI's
/// rank order). Returns the renderers.
template <class Reorder>
std::vector<sppm_renderer<scene_t>> run_ranks(const scene_t& s, unsigned ranks, std::vector<unsigned> threads,
                                              Reorder reorder, std::size_t* sent_camera = nullptr,
                                              std::size_t* sent_photons = nullptr,
                                              std::vector<std::vector<double>>* own = nullptr) {
    std::vector<sppm_renderer<scene_t>> r;
    for (unsigned k = 0; k < ranks; ++k) r.emplace_back(s, *s.view(), options(), shared(threads[k % threads.size()]));
    for (int i = 0; i < iterations; ++i) {
        std::vector<bytes> camera(ranks), photons(ranks);
        for (unsigned k = 0; k < ranks; ++k) camera[k] = r[k].trace_camera({k, ranks});
        for (auto& each : r) each.take_camera(camera);
        for (unsigned k = 0; k < ranks; ++k) photons[k] = r[k].trace_photons({k, ranks});
        reorder(photons);
        for (auto& each : r) each.take_photons(photons);
        if (sent_camera) *sent_camera = std::max(*sent_camera, camera[0].size());
        if (sent_photons) *sent_photons = std::max(*sent_photons, photons[0].size());
    }
    if (own) {
        // Each rank's own rows' pixels (its share of the film), before the state round.
        for (unsigned k = 0; k < ranks; ++k) {
            const std::size_t n = r[k].radii().size(), w = n / 48;
            const std::size_t lo = share_range(48, {k, ranks}).first * w, hi = share_range(48, {k + 1, ranks}).first * w;
            (*own)[k].assign(r[k].radii().begin() + std::ptrdiff_t(lo), r[k].radii().begin() + std::ptrdiff_t(hi));
        }
    }
    std::vector<bytes> state(ranks);
    for (unsigned k = 0; k < ranks; ++k) state[k] = r[k].own_state();
    for (auto& each : r) each.take_state(state);
    return r;
}

} // namespace

TEST_CASE("sppm sharded: R = 1, 2, 3 simulated ranks give the one-process bits on every rank", "[render][sppm][shard]") {
    const scene_t s = cornell();
    INFO("cornell-glass 64 x 48, seed 21, 3 iterations of 10000 photons, batches of 1000");
    sppm_renderer<scene_t> one(s, *s.view(), options(), shared(1));
    for (int i = 0; i < iterations; ++i) one.iterate();
    const film expected = one.image();
    REQUIRE(expected.mean().x > 0.0);
    for (const unsigned ranks : {1u, 2u, 3u})
        for (const std::vector<unsigned>& threads : {std::vector<unsigned>{1}, std::vector<unsigned>{2, 1, 3}}) {
            INFO(ranks << " ranks, rank 0 on " << threads[0] << " thread(s)");
            std::size_t camera_bytes = 0, photon_bytes = 0;
            std::vector<std::vector<double>> own(ranks);
            const auto r = run_ranks(s, ranks, threads, [](std::vector<bytes>&) {}, &camera_bytes, &photon_bytes, &own);
            INFO("rank 0 sent " << camera_bytes << " camera bytes, " << photon_bytes << " photon bytes an iteration (most)");
            for (unsigned k = 0; k < ranks; ++k) {
                INFO("rank " << k);
                CHECK(r[k].iterations_done() == iterations);
                CHECK(r[k].image() == expected);
                CHECK(r[k].radii() == one.radii());
                CHECK(r[k].counts() == one.counts());
                const std::size_t w = 64, lo = share_range(48, {k, ranks}).first * w;
                CHECK(own[k] == std::vector<double>(one.radii().begin() + std::ptrdiff_t(lo),
                                                    one.radii().begin() + std::ptrdiff_t(lo + own[k].size())));
            }
        }
}

TEST_CASE("sppm sharded: the merge is in batch order, whatever the parts' order", "[render][sppm][shard]") {
    const scene_t s = cornell();
    sppm_renderer<scene_t> one(s, *s.view(), options(), shared(1));
    for (int i = 0; i < iterations; ++i) one.iterate();
    // The parts handed over in reverse rank order: each lists its batches, so the same bits.
    const auto reversed = run_ranks(s, 3, {1}, [](std::vector<bytes>& parts) { std::reverse(parts.begin(), parts.end()); });
    CHECK(reversed[0].image() == one.image());
    // The comparison can fail: rank 0's batches (0-2) relabelled as rank 2's first three (6-8) and
    // those as 0-2, so every owner adds rank 2's splats first: other sums, other bits.
    const auto relabelled = run_ranks(s, 3, {1}, [](std::vector<bytes>& parts) {
        const auto first = batches_of(parts[0], 3), last = batches_of(parts[2], 3);
        REQUIRE(first.size() == 3);
        REQUIRE(last.size() == 4);
        for (std::size_t j = 0; j < 3; ++j)
            std::swap_ranges(parts[0].begin() + std::ptrdiff_t(first[j].at), parts[0].begin() + std::ptrdiff_t(first[j].at + 4),
                             parts[2].begin() + std::ptrdiff_t(last[j].at));
    });
    CHECK_FALSE(relabelled[0].image() == one.image());
}

TEST_CASE("sppm sharded: malformed or misordered parts are refused", "[render][sppm][shard]") {
    const scene_t s = cornell();
    sppm_renderer<scene_t> a(s, *s.view(), options(), shared(1)), b(s, *s.view(), options(), shared(1));
    CHECK_THROWS_AS(a.trace_photons({0, 2}), std::logic_error); // before take_camera
    CHECK_THROWS_AS(b.take_camera(std::vector<bytes>(2)), std::logic_error); // before its trace_camera
    std::vector<bytes> camera{a.trace_camera({0, 2}), b.trace_camera({1, 2})};
    std::vector<bytes> swapped{camera[1], camera[0]};
    CHECK_THROWS_WITH(b.take_camera(swapped), Catch::Contains("out of order"));
    std::vector<bytes> missing{camera[0]};
    CHECK_THROWS_WITH(b.take_camera(missing), Catch::Contains("do not cover"));
    std::vector<bytes> cut = camera;
    cut[1].resize(cut[1].size() - 1);
    CHECK_THROWS_WITH(a.take_camera(cut), Catch::Contains("ends early")); // a (rank 0) reads part 1
    a.take_camera(camera);
    b.take_camera(camera);
    std::vector<bytes> photons{a.trace_photons({0, 2}), b.trace_photons({1, 2})};
    // A part: batch by batch, its index (u32), its splat count on each owner's pixels (2 x u64),
    // then owner 0's splats, then owner 1's (u32 pixel, 3 doubles each).
    const std::vector<part_batch> in0 = batches_of(photons[0], 2);
    REQUIRE(in0.size() == 5); // rank 0 of 2 traces batches 0-4 of 10
    for (std::size_t j = 0; j < 5; ++j) CHECK(in0[j].batch == j);
    REQUIRE(in0[0].counts[0] > 0); // rank 0's splats of batch 0
    const std::size_t splats_at = in0[0].splats_at[0];
    std::vector<bytes> longer = photons;
    longer[0].push_back(std::byte{0});
    CHECK_THROWS_WITH(a.take_photons(longer), Catch::Contains("ends early"));
    CHECK_THROWS_WITH(b.take_photons(longer), Catch::Contains("ends early")); // rank 1 skips rank 0's splats, still checks the end
    std::vector<bytes> shorter = photons;
    shorter[0].pop_back();
    CHECK_THROWS_WITH(b.take_photons(shorter), Catch::Contains("ends early"));
    std::vector<bytes> bad_count = photons;
    const std::uint64_t huge = std::uint64_t(1) << 40;
    std::memcpy(bad_count[0].data() + in0[0].at + 4, &huge, sizeof huge);
    CHECK_THROWS_WITH(b.take_photons(bad_count), Catch::Contains("claims 1099511627776 splats"));
    std::vector<bytes> bad_pixel = photons;
    std::fill(bad_pixel[0].begin() + std::ptrdiff_t(splats_at), bad_pixel[0].begin() + std::ptrdiff_t(splats_at + 4),
              std::byte{0xff}); // first splat's pixel
    CHECK_THROWS_WITH(a.take_photons(bad_pixel), Catch::Contains("out of"));
    // A splat of rank 1's pixel among rank 0's: refused by its reader (the splats are by owner).
    std::vector<bytes> misplaced = photons;
    const std::uint32_t last_pixel = 64 * 48 - 1;
    std::memcpy(misplaced[0].data() + splats_at, &last_pixel, sizeof last_pixel);
    CHECK_THROWS_WITH(a.take_photons(misplaced), Catch::Contains("out of [0, 1536)"));
    // Batch indices: twice in a part, past the iteration's batches, in two parts, in none.
    const auto with_batch = [&](std::size_t j, std::uint32_t batch) {
        std::vector<bytes> p = photons;
        std::memcpy(p[0].data() + in0[j].at, &batch, sizeof batch);
        return p;
    };
    CHECK_THROWS_WITH(a.take_photons(with_batch(1, 0)), Catch::Contains("photon part 0 holds batch 0 twice"));
    CHECK_THROWS_WITH(a.take_photons(with_batch(4, 10)), Catch::Contains("batch 10 out of range"));
    CHECK_THROWS_WITH(a.take_photons(with_batch(4, 5)), Catch::Contains("photon parts 0 and 1 both hold batch 5")); // rank 1's first
    CHECK_THROWS_WITH(b.take_photons(std::vector<bytes>{photons[0], photons[0]}), Catch::Contains("photon parts 0 and 1 both hold batch 0"));
    std::vector<bytes> one_part{photons[0], bytes{}}; // rank 1's part saying it traced nothing: no bytes
    CHECK_THROWS_WITH(a.take_photons(one_part), Catch::Contains("do not hold batch 5"));
    a.take_photons(photons); // and the parts as they were are taken
}

TEST_CASE("sppm sharded: batches handed out in any split and order give the one-process bits", "[render][sppm][shard]") {
    // Lock-step ranks whose claims hand out the batches by a fixed random assignment (pcg32 seed
    // 41), each rank's in a shuffled order: the parts list their batches and every owner merges
    // them in batch order, so the image, radii and counts are one process's, bit for bit. A batch
    // handed to two ranks, or to none, is refused (the counts would be wrong, not just the bits).
    const scene_t s = cornell();
    sppm_renderer<scene_t> one(s, *s.view(), options(), shared(1));
    for (int i = 0; i < iterations; ++i) one.iterate();
    constexpr std::size_t batches = 10;
    pcg32 rng(41);
    for (const unsigned ranks : {2u, 3u}) {
        INFO(ranks << " ranks");
        std::vector<sppm_renderer<scene_t>> r;
        for (unsigned k = 0; k < ranks; ++k) r.emplace_back(s, *s.view(), options(), shared(1 + k % 2));
        std::vector<std::size_t> handed(ranks, 0);
        for (int i = 0; i < iterations; ++i) {
            std::vector<std::vector<std::size_t>> given(ranks);
            for (std::size_t b = 0; b < batches; ++b) given[rng.next() % ranks].push_back(b);
            for (auto& g : given)
                for (std::size_t j = g.size(); j > 1; --j) std::swap(g[j - 1], g[rng.next() % j]);
            std::vector<bytes> camera(ranks), photons(ranks);
            for (unsigned k = 0; k < ranks; ++k) camera[k] = r[k].trace_camera({k, ranks});
            for (auto& each : r) each.take_camera(camera);
            for (unsigned k = 0; k < ranks; ++k) {
                std::size_t next = 0;
                photons[k] = r[k].trace_photons({k, ranks}, [&](std::size_t n) {
                    REQUIRE(n == batches);
                    return next < given[k].size() ? given[k][next++] : n;
                });
                handed[k] += given[k].size();
            }
            for (auto& each : r) each.take_photons(photons);
        }
        std::vector<bytes> state(ranks);
        for (unsigned k = 0; k < ranks; ++k) state[k] = r[k].own_state();
        for (unsigned k = 0; k < ranks; ++k) {
            INFO("rank " << k << " was handed " << handed[k] << " batches");
            r[k].take_state(state);
            CHECK(r[k].image() == one.image());
            CHECK(r[k].radii() == one.radii());
            CHECK(r[k].counts() == one.counts());
        }
    }
    // Batch 3 handed to both ranks, then to neither.
    for (const bool twice : {true, false}) {
        INFO((twice ? "batch 3 twice" : "batch 3 to no rank"));
        sppm_renderer<scene_t> a(s, *s.view(), options(), shared(1)), b(s, *s.view(), options(), shared(1));
        std::vector<bytes> camera{a.trace_camera({0, 2}), b.trace_camera({1, 2})};
        a.take_camera(camera);
        b.take_camera(camera);
        const auto list = [](std::vector<std::size_t> l) {
            return [l, next = std::size_t(0)](std::size_t n) mutable { return next < l.size() ? l[next++] : n; };
        };
        // twice: a takes 0-4 and b 3, 5-9; to no rank: a takes 0-2 and 4, b 5-9.
        const std::vector<std::size_t> to_a = twice ? std::vector<std::size_t>{0, 1, 2, 3, 4} : std::vector<std::size_t>{0, 1, 2, 4};
        const std::vector<std::size_t> to_b = twice ? std::vector<std::size_t>{3, 5, 6, 7, 8, 9} : std::vector<std::size_t>{5, 6, 7, 8, 9};
        std::vector<bytes> photons{a.trace_photons({0, 2}, list(to_a)), b.trace_photons({1, 2}, list(to_b))};
        CHECK_THROWS_WITH(a.take_photons(photons), Catch::Contains(twice ? "both hold batch 3" : "do not hold batch 3"));
    }
    // A claim that hands a batch to the same rank twice is refused as it is made.
    sppm_renderer<scene_t> a(s, *s.view(), options(), shared(1));
    std::vector<bytes> camera{a.trace_camera({0, 1})};
    a.take_camera(camera);
    CHECK_THROWS_WITH(a.trace_photons({0, 1}, [](std::size_t) { return std::size_t(2); }),
                      Catch::Contains("batch 2 claimed twice"));
}

TEST_CASE("sppm_batch_tickets: each iteration's batches once over the processes, one closing ticket each", "[render][sppm][shard]") {
    // R processes drawing from one counter in a random interleaving (pcg32 seed 43), the counter
    // never reset: in every iteration each batch goes to exactly one process and each process
    // draws exactly one closing ticket (value B), for B = 1, 7, 10 and R = 1, 2, 3.
    pcg32 rng(43);
    for (const unsigned ranks : {1u, 2u, 3u})
        for (const std::size_t batches : {std::size_t(1), std::size_t(7), std::size_t(10)}) {
            INFO(ranks << " processes, " << batches << " batches");
            std::uint64_t counter = 0;
            const auto take = [&counter] { return counter++; };
            std::vector<sppm_batch_tickets<decltype(take)>> t;
            for (unsigned k = 0; k < ranks; ++k) t.emplace_back(ranks, take);
            for (int iteration = 0; iteration < 4; ++iteration) {
                std::vector<int> got(batches, 0);
                std::vector<bool> closed(ranks, false);
                for (unsigned open = ranks; open > 0;) {
                    const unsigned k = unsigned(rng.next() % ranks);
                    if (closed[k]) continue;
                    const std::size_t b = t[k](batches);
                    if (b == batches) {
                        closed[k] = true;
                        --open;
                    } else {
                        REQUIRE(b < batches);
                        ++got[b];
                    }
                }
                CHECK(std::count(got.begin(), got.end(), 1) == std::ptrdiff_t(batches));
            }
            CHECK(counter == 4 * (batches + ranks));
        }
    // A process that skips its closing ticket falls behind the counter: its next draw is refused.
    std::uint64_t counter = 0;
    const auto take = [&counter] { return counter++; };
    sppm_batch_tickets<decltype(take)> a(2, take), b(2, take);
    CHECK(a(2) == 0);
    CHECK(a(2) == 1);
    CHECK(a(2) == 2); // a's closing ticket: its next iteration starts at 2 + 2 = 4
    // b never draws its closing ticket (3), so a's first draw of the next iteration is 3, below 4.
    CHECK_THROWS_WITH(a(2), Catch::Contains("batch ticket 3 outside this iteration's [4, 8)"));
}

namespace {

/// R threads as R processes: `all_gather` is a rendezvous (every thread leaves its bytes in its
/// slot, waits for all, copies every slot in rank order, waits again before the slots are reused).
class thread_exchange {
public:
    struct hall {
        explicit hall(unsigned ranks) : slots(ranks), meet(std::ptrdiff_t(ranks)) {}
        std::vector<bytes> slots;
        std::barrier<> meet;
    };
    thread_exchange(hall& h, unsigned rank) : hall_(&h), rank_(rank) {}
    [[nodiscard]] sppm_share share() const noexcept { return {rank_, unsigned(hall_->slots.size())}; }
    [[nodiscard]] std::vector<bytes> all_gather(std::span<const std::byte> mine) {
        hall_->slots[rank_].assign(mine.begin(), mine.end());
        hall_->meet.arrive_and_wait();
        std::vector<bytes> all = hall_->slots;
        hall_->meet.arrive_and_wait();
        return all;
    }

private:
    hall* hall_;
    unsigned rank_;
};

/// thread_exchange that also hands out the batches, from one atomic counter (an
/// `sppm_claiming_exchange`); every rank but rank 0 comes free only once rank 0 has drawn every
/// batch of the iteration (it waits for the counter before its first draw), as a rank far slower
/// than the others would: so rank 0 traces every batch, whatever the build's speed (sleeps of a few
/// ms a draw were not enough under the sanitizers, where a batch takes ~10 times as long).
class ticketed_thread_exchange : public thread_exchange {
public:
    struct take {
        std::atomic<std::uint64_t>* counter;
        std::uint64_t operator()() const { return counter->fetch_add(1); }
    };
    ticketed_thread_exchange(hall& h, unsigned rank, std::atomic<std::uint64_t>& counter)
        : thread_exchange(h, rank), rank_(rank), counter_(&counter), tickets_(unsigned(h.slots.size()), take{&counter}) {}
    [[nodiscard]] std::size_t claim_batch(std::size_t batches) {
        while (rank_ > 0 && counter_->load() < tickets_.base() + batches)
            std::this_thread::sleep_for(std::chrono::microseconds(100));
        return tickets_(batches);
    }

private:
    unsigned rank_;
    std::atomic<std::uint64_t>* counter_;
    sppm_batch_tickets<take> tickets_;
};

} // namespace

// The batches handed out from a shared counter, as photon-render-mpi hands them out: the ranks
// take different numbers of batches (rank 0, the only one free while batches are left, takes them
// all; a fixed split would give each rank its share), and every rank ends with the one-process
// image.
TEST_CASE("sppm sharded: batches handed out as ranks come free give the one-process bits", "[render][sppm][shard]") {
    static_assert(sppm_claiming_exchange<ticketed_thread_exchange>, "the test's exchange must hand out batches");
    static_assert(!sppm_claiming_exchange<thread_exchange>, "a plain exchange must take the fixed shares");
    const scene_t s = cornell();
    sppm_renderer<scene_t> one(s, *s.view(), options(), shared(1));
    for (int i = 0; i < iterations; ++i) one.iterate();
    for (const unsigned ranks : {2u, 3u}) {
        INFO(ranks << " ranks");
        thread_exchange::hall h(ranks);
        std::atomic<std::uint64_t> counter{0};
        std::vector<film> images(ranks);
        std::vector<std::size_t> traced(ranks, 0);
        {
            std::vector<std::jthread> pool;
            for (unsigned k = 0; k < ranks; ++k)
                pool.emplace_back([&, k] {
                    ticketed_thread_exchange e(h, k, counter);
                    sppm_renderer<scene_t> r(s, *s.view(), options(), shared(1 + k % 2));
                    for (int i = 0; i < iterations; ++i) traced[k] += iterate_sharded(r, e).traced;
                    (void)gather_state(r, e);
                    images[k] = r.image();
                });
        }
        std::size_t all = 0;
        for (unsigned k = 0; k < ranks; ++k) {
            INFO("rank " << k << " traced " << traced[k] << " photons");
            CHECK(images[k] == one.image());
            all += traced[k];
        }
        CHECK(all == iterations * options().photons_per_iteration);
        CHECK(traced[0] == all); // handed out as the ranks came free, not the fixed shares
        CHECK(counter.load() == iterations * (10 + ranks)); // 10 batches and a closing ticket a rank
    }
}

// iterate_sharded and any_stops as photon-render-mpi drives them, over a blocking exchange: R
// ranks on R threads (each rank on 1 or 2 threads of its own), stopping together after iteration
// 2 because rank R - 1 asks to (as a Ctrl-C seen by one rank only).
TEST_CASE("sppm sharded: iterate_sharded over a blocking exchange, ranks stopping together", "[render][sppm][shard]") {
    static_assert(sppm_exchange<thread_exchange>, "the test's exchange must satisfy photon::sppm_exchange");
    const scene_t s = cornell();
    sppm_renderer<scene_t> one(s, *s.view(), options(), shared(1));
    for (int i = 0; i < 2; ++i) one.iterate();
    for (const unsigned ranks : {1u, 2u, 3u}) {
        INFO(ranks << " ranks");
        thread_exchange::hall h(ranks);
        std::vector<film> images(ranks);
        std::vector<int> done(ranks, 0);
        std::vector<sppm_sent> sent(ranks);
        {
            std::vector<std::jthread> pool;
            for (unsigned k = 0; k < ranks; ++k)
                pool.emplace_back([&, k] {
                    thread_exchange e(h, k);
                    sppm_renderer<scene_t> r(s, *s.view(), options(), shared(1 + k % 2));
                    while (!any_stops(e, k + 1 == ranks && r.iterations_done() == 2)) sent[k] = iterate_sharded(r, e);
                    (void)gather_state(r, e);
                    images[k] = r.image();
                    done[k] = r.iterations_done();
                });
        }
        for (unsigned k = 0; k < ranks; ++k) {
            INFO("rank " << k << " sent " << sent[k].camera << " camera bytes, " << sent[k].photons << " photon bytes");
            CHECK(done[k] == 2);
            CHECK(images[k] == one.image());
            CHECK(sent[k].camera > 0);
        }
    }
}

// The ranks build every iteration's hash grid together in memory they share (render/hash_grid.hpp,
// `build_shared`; threads as the team, tests/render/thread_team.hpp) instead of each its own: the
// same grid, so every rank ends with the one-process image; each rank on 1 or 2 threads. A grid
// that left items out of their buckets loses their splats: a scatter that dropped every 50th item
// of the second part failed here (and the bucket order is held to one build's in hash_grid_test).
TEST_CASE("sppm sharded: the ranks' grid built together gives the one-process bits", "[render][sppm][shard]") {
    const scene_t s = cornell();
    sppm_renderer<scene_t> one(s, *s.view(), options(), shared(1));
    for (int i = 0; i < iterations; ++i) one.iterate();
    for (const unsigned ranks : {1u, 2u, 3u}) {
        INFO(ranks << " ranks");
        thread_exchange::hall h(ranks);
        test::team_hall grid_hall(ranks);
        std::vector<film> images(ranks);
        std::vector<std::vector<double>> radii(ranks);
        {
            std::vector<std::jthread> pool;
            for (unsigned k = 0; k < ranks; ++k)
                pool.emplace_back([&, k] {
                    thread_exchange e(h, k);
                    test::thread_team team(grid_hall, k, ranks);
                    sppm_renderer<scene_t> r(s, *s.view(), options(), shared(1 + k % 2));
                    for (int i = 0; i < iterations; ++i) (void)iterate_sharded(r, e, &team);
                    (void)gather_state(r, e);
                    images[k] = r.image();
                    radii[k] = r.radii();
                });
        }
        for (unsigned k = 0; k < ranks; ++k) {
            INFO("rank " << k);
            CHECK(images[k] == one.image());
            CHECK(radii[k] == one.radii());
        }
        CHECK(grid_hall.grown() >= 3); // the grid's three regions were the team's
    }
}

TEST_CASE("sppm sharded: a grid team must match the shares, and its steps go together", "[render][sppm][shard]") {
    const scene_t s = cornell();
    sppm_renderer<scene_t> r(s, *s.view(), options(), shared(1));
    test::team_hall hall(2), alone_hall(1);
    test::thread_team wrong(hall, 1, 2); // rank 1 of 2, for the share rank 0 of 1
    CHECK_THROWS_WITH(r.trace_camera({0, 1}, wrong), Catch::Contains("grid team"));
    test::thread_team alone(alone_hall, 0, 1);
    const bytes camera = r.trace_camera({0, 1});
    CHECK_THROWS_WITH(r.take_camera(alone), Catch::Contains("without trace_camera(share, team)")); // its points are in bytes
    CHECK_THROWS_WITH(r.trace_camera({0, 1}, alone), Catch::Contains("twice")); // its Ld would be added twice
    sppm_renderer<scene_t> t(s, *s.view(), options(), shared(1));
    t.trace_camera({0, 1}, alone);
    // The points are in the team's memory: a camera part would be decoded over them.
    CHECK_THROWS_WITH(t.take_camera(std::vector<bytes>{camera}), Catch::Contains("after trace_camera(share, team)"));
    t.take_camera(alone);
    t.take_photons(std::vector<bytes>{t.trace_photons({0, 1})});
    sppm_renderer<scene_t> one(s, *s.view(), options(), shared(1));
    one.iterate();
    CHECK(t.image() == one.image());
}

namespace {

/// Rank 1's team in the test below: before its first sync it names material 999 in its first
/// visible point of the team's memory (as a process with another scene would); and it notes
/// whether the team threw (so that its thread does not pass the failure on again).
class misnaming_team final : public grid_team {
public:
    misnaming_team(grid_team& team, bool misnames) : team_(&team), misnames_(misnames) {}
    [[nodiscard]] unsigned rank() const noexcept override { return team_->rank(); }
    [[nodiscard]] unsigned ranks() const noexcept override { return team_->ranks(); }
    [[nodiscard]] std::byte* region(std::size_t k, std::size_t bytes) override {
        std::byte* at = nullptr;
        try {
            at = team_->region(k, bytes);
        } catch (...) {
            threw = true;
            throw;
        }
        if (k == 4) {
            radii_ = reinterpret_cast<const double*>(at);
            pixels_ = bytes / sizeof(double);
        }
        if (k == 5) points_ = reinterpret_cast<splat_point*>(at);
        return at;
    }
    void sync(std::string_view failure) override {
        if (misnames_ && std::exchange(misnames_, false))
            for (std::size_t p = pixels_; p-- > pixels_ / 2;) // rank 1 of 2 owns the lower half
                if (radii_[p] > 0.0) {
                    points_[p].material_index = 999;
                    break;
                }
        try {
            team_->sync(failure);
        } catch (...) {
            threw = true;
            throw;
        }
    }
    bool threw = false;

private:
    grid_team* team_;
    bool misnames_;
    const double* radii_ = nullptr;
    splat_point* points_ = nullptr;
    std::size_t pixels_ = 0;
};

} // namespace

TEST_CASE("sppm sharded: a visible point in the team's memory naming a material this scene lacks is refused on every rank",
          "[render][sppm][shard]") {
    // Rank 1 names material 999 (cornell-glass has far fewer) in one of its visible points: rank
    // 0 refuses it before the grid is built, and its failure reaches rank 1 in the build's sync
    // (as photon-render-mpi's ranks would report it: the rank that threw passes its message).
    const scene_t s = cornell();
    REQUIRE(s.materials().size() < 999);
    thread_exchange::hall h(2);
    test::team_hall grid_hall(2);
    std::string caught[2];
    {
        std::vector<std::jthread> pool;
        for (unsigned k = 0; k < 2; ++k)
            pool.emplace_back([&, k] {
                thread_exchange e(h, k);
                test::thread_team inner(grid_hall, k, 2);
                misnaming_team team(inner, k == 1);
                sppm_renderer<scene_t> r(s, *s.view(), options(), shared(1));
                try {
                    (void)iterate_sharded(r, e, &team);
                } catch (const std::exception& x) {
                    caught[k] = x.what();
                    if (!team.threw) {
                        try {
                            team.sync(x.what()); // the others wait in the grid's sync: they hear it there
                        } catch (const std::exception&) {
                        }
                    }
                }
            });
    }
    for (unsigned k = 0; k < 2; ++k) {
        INFO("rank " << k);
        CHECK_THAT(caught[k], Catch::Contains("names material 999 of") && Catch::Contains("another scene"));
    }
}
