// SPPM sharded across simulated processes (render/sppm.hpp "Sharded", render/sppm_wire.hpp): R
// renderers in one process, each tracing its rank's rows and photon batches, exchanging the bytes
// as MPI would (every rank receives every rank's part, in rank order; each merges and updates only
// the pixels of its rows), must end, after the state round, with exactly the one-process image,
// radii and counts, on every rank, for R = 1, 2, 3 (and threads inside a rank). Before the state
// round a rank's own pixels already hold the one-process state.
// The comparison can fail: the same parts merged in another rank order give other bits. Malformed
// parts are refused with an error, never read past their end. And the driver photon-render-mpi
// uses (iterate_sharded, any_stops) over a blocking exchange between threads.
#include <photon/render/sppm.hpp>
#include <photon/render/sppm_shard.hpp>
#include <photon/scene/build.hpp>
#include <photon/scene/parser.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <barrier>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <thread>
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

TEST_CASE("sppm sharded: the merge order matters (parts taken out of rank order give other bits)", "[render][sppm][shard]") {
    const scene_t s = cornell();
    sppm_renderer<scene_t> one(s, *s.view(), options(), shared(1));
    for (int i = 0; i < iterations; ++i) one.iterate();
    const auto r = run_ranks(s, 3, {1}, [](std::vector<bytes>& parts) { std::reverse(parts.begin(), parts.end()); });
    CHECK_FALSE(r[0].image() == one.image());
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
    REQUIRE(photons[0].size() > 16);
    std::uint64_t first_section = 0; // rank 0's section of rank 0's part: its splats' count, then them
    std::memcpy(&first_section, photons[0].data(), sizeof first_section);
    REQUIRE(first_section > 0);
    std::vector<bytes> longer = photons;
    longer[0].push_back(std::byte{0});
    CHECK_THROWS_WITH(a.take_photons(longer), Catch::Contains("left over"));
    CHECK_THROWS_WITH(b.take_photons(longer), Catch::Contains("left over")); // rank 1 skips section 0, still checks the end
    std::vector<bytes> bad_pixel = photons;
    std::fill(bad_pixel[0].begin() + 8, bad_pixel[0].begin() + 12, std::byte{0xff}); // first splat's pixel
    CHECK_THROWS_WITH(a.take_photons(bad_pixel), Catch::Contains("out of"));
    // A splat of rank 1's pixel in rank 0's section: refused by its reader (the sections are by owner).
    std::vector<bytes> misplaced = photons;
    const std::uint32_t last_pixel = 64 * 48 - 1;
    std::memcpy(misplaced[0].data() + 8, &last_pixel, sizeof last_pixel);
    CHECK_THROWS_WITH(a.take_photons(misplaced), Catch::Contains("out of [0, 1536)"));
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

} // namespace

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
