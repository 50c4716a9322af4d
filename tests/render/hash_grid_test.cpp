// The hash grid (render/hash_grid.hpp) against brute force: for every query point x, each item i
// with |x - c_i| < r_i (a valid item) is among x's candidates exactly once, and the candidates are
// in strictly increasing index order (the order SPPM's splats are made in), and `covering` visits
// exactly the covering items, in that order. Cases: uniform and clustered items with mixed radii,
// invalid items (radius 0, negative, NaN; a non-finite centre), few items in a wide box (a small
// table: many cells share a bucket, so the per-item deduplication is exercised), queries on and
// just inside the items' spheres and far outside the items' bounds;
// the same lists on 1, 2, 3 threads; a rebuild into a used grid gives a fresh grid's lists; a grid
// built together by 1, 2, 3 processes (threads as a `grid_team`) lists exactly what one build lists. The
// oracle is exact (the same floating-point distance test SPPM makes), so nothing here is statistical;
// the points come from fixed pcg32 seeds (INFO'd).
#include <photon/random/pcg32.hpp>
#include <photon/render/hash_grid.hpp>

#include "thread_team.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <limits>
#include <string>
#include <thread>
#include <vector>

using namespace photon;

namespace {

struct items {
    std::vector<dvec3> centres;
    std::vector<double> radii;
};

dvec3 uniform_in(pcg32& rng, const dvec3& lo, const dvec3& hi) {
    return lo + (hi - lo) * dvec3(rng.uniform(), rng.uniform(), rng.uniform());
}

// n items: centres uniform in [lo, hi] (or, when clustered, in 8 small balls), radii in
// [r_min, r_max], and every 17th item invalid in one of four ways.
items make_items(std::uint64_t seed, std::size_t n, dvec3 lo, dvec3 hi, double r_min, double r_max, bool clustered) {
    pcg32 rng(seed);
    items it;
    std::vector<dvec3> hubs;
    for (int k = 0; k < 8; ++k) hubs.push_back(uniform_in(rng, lo, hi));
    for (std::size_t i = 0; i < n; ++i) {
        dvec3 c = clustered ? hubs[i % 8] + uniform_in(rng, dvec3(-2 * r_max), dvec3(2 * r_max)) : uniform_in(rng, lo, hi);
        double r = r_min + (r_max - r_min) * rng.uniform();
        if (i % 17 == 5) {
            switch ((i / 17) % 4) {
            case 0: r = 0.0; break;
            case 1: r = -r; break;
            case 2: r = std::numeric_limits<double>::quiet_NaN(); break;
            default: c.y = std::numeric_limits<double>::infinity(); break;
            }
        }
        it.centres.push_back(c);
        it.radii.push_back(r);
    }
    return it;
}

// Queries: uniform over the items' box grown by 3 r_max, points just inside items' spheres (along
// a random axis at 0.999 r), and a few far outside the bounds.
std::vector<dvec3> make_queries(std::uint64_t seed, const items& it, dvec3 lo, dvec3 hi, double r_max, std::size_t n) {
    pcg32 rng(seed);
    std::vector<dvec3> q;
    for (std::size_t k = 0; k < n; ++k) q.push_back(uniform_in(rng, lo - dvec3(3 * r_max), hi + dvec3(3 * r_max)));
    for (std::size_t i = 0; i < it.centres.size(); i += 3) {
        dvec3 d(0.0);
        d[int(rng.next() % 3)] = (rng.uniform() < 0.5 ? -0.999 : 0.999) * it.radii[i];
        q.push_back(it.centres[i] + d);
    }
    for (const double far : {-1e6, 1e6}) q.push_back(dvec3(far, 0.5 * (lo.y + hi.y), far));
    return q;
}

bool covers(const items& it, std::size_t i, const dvec3& x) {
    const double r = it.radii[i];
    if (!is_finite(it.centres[i]) || !std::isfinite(r) || !(r > 0.0)) return false;
    const dvec3 d = it.centres[i] - x;
    return glm::dot(d, d) < r * r; // sppm_events' test
}

// Every covering item once among x's candidates, the candidates strictly increasing and in range;
// and covering(x) visits exactly the covering items, in increasing order.
void check_queries(const hash_grid& grid, const items& it, const std::vector<dvec3>& queries) {
    std::size_t found = 0;
    for (std::size_t k = 0; k < queries.size(); ++k) {
        const auto c = grid.candidates(queries[k]);
        INFO("query " << k);
        for (std::size_t j = 0; j < c.size(); ++j) {
            REQUIRE(c[j] < it.centres.size());
            if (j > 0) REQUIRE(c[j - 1] < c[j]); // increasing, hence no item twice
        }
        std::vector<std::uint32_t> covering, visited; // by brute force; by the grid's own test
        for (std::size_t i = 0; i < it.centres.size(); ++i)
            if (covers(it, i, queries[k])) covering.push_back(std::uint32_t(i));
        std::size_t in = 0;
        for (const std::uint32_t i : c) in += covers(it, i, queries[k]) ? 1 : 0;
        REQUIRE(in == covering.size()); // each covering item is a candidate (once: no repeats above)
        grid.covering(queries[k], [&](std::uint32_t i) { visited.push_back(i); });
        REQUIRE(visited == covering);
        found += covering.size();
    }
    CHECK(found >= queries.size() / 200); // not vacuous: at least the near queries meet their items
}

} // namespace

TEST_CASE("hash_grid: every item within its radius of a query is a candidate exactly once", "[render][hash_grid][brute-force]") {
    struct setup {
        std::string name;
        std::size_t n;
        dvec3 lo, hi;
        double r_min, r_max;
        bool clustered;
    };
    const std::vector<setup> setups = {
        {"uniform, mixed radii", 20'000, dvec3(-1.0), dvec3(1.0, 0.5, 2.0), 0.005, 0.05, false},
        {"clustered, equal radii", 9'000, dvec3(0.0), dvec3(4.0), 0.1, 0.1, true},
        {"few items in a wide box (a 64-bucket table)", 50, dvec3(-50.0), dvec3(50.0), 0.5, 3.0, false},
        {"thin slab (points on a wall)", 12'000, dvec3(0.0, 0.0, 0.0), dvec3(8.0, 6.0, 0.0), 0.02, 0.1, false},
    };
    std::uint64_t seed = 11;
    for (const setup& s : setups) {
        INFO(s.name << ", seed " << seed);
        const items it = make_items(seed, s.n, s.lo, s.hi, s.r_min, s.r_max, s.clustered);
        const auto queries = make_queries(seed + 1000, it, s.lo, s.hi, s.r_max, 3'000);
        const hash_grid one(it.centres, it.radii, 1);
        double largest = 0.0; // the cell is twice the largest valid radius (the 2 x 2 x 2 cells claim)
        for (std::size_t i = 0; i < it.radii.size(); ++i)
            if (is_finite(it.centres[i]) && std::isfinite(it.radii[i]) && it.radii[i] > 0.0) largest = std::max(largest, it.radii[i]);
        CHECK(one.cell_size() == 2.0 * largest);
        check_queries(one, it, queries);
        for (const unsigned threads : {2u, 3u}) {
            INFO(threads << " threads");
            const hash_grid many(it.centres, it.radii, threads);
            for (const dvec3& x : queries) {
                const auto a = one.candidates(x), b = many.candidates(x);
                REQUIRE(std::vector<std::uint32_t>(a.begin(), a.end()) == std::vector<std::uint32_t>(b.begin(), b.end()));
            }
        }
        ++seed;
    }
}

TEST_CASE("hash_grid: a rebuild into a used grid lists what a fresh grid lists", "[render][hash_grid][brute-force]") {
    INFO("seeds 21, 22");
    const items big = make_items(21, 30'000, dvec3(0.0), dvec3(3.0), 0.01, 0.08, false);
    const items small = make_items(22, 5'000, dvec3(-1.0), dvec3(1.0), 0.02, 0.2, true);
    hash_grid reused(big.centres, big.radii, 2);
    reused.build(small.centres, small.radii, 2); // fewer items, a smaller table, larger radii
    const auto queries = make_queries(23, small, dvec3(-1.0), dvec3(1.0), 0.2, 2'000);
    check_queries(reused, small, queries);
    const hash_grid fresh(small.centres, small.radii, 1);
    for (const dvec3& x : queries) {
        const auto a = reused.candidates(x), b = fresh.candidates(x);
        REQUIRE(std::vector<std::uint32_t>(a.begin(), a.end()) == std::vector<std::uint32_t>(b.begin(), b.end()));
    }
    reused.build(big.centres, big.radii, 1); // and back up
    check_queries(reused, big, make_queries(24, big, dvec3(0.0), dvec3(3.0), 0.08, 1'000));
}

TEST_CASE("hash_grid: no valid item, or a non-finite query, has no candidates", "[render][hash_grid]") {
    const std::vector<dvec3> centres = {dvec3(0.0), dvec3(1.0), dvec3(std::numeric_limits<double>::infinity())};
    const std::vector<double> radii = {0.0, -1.0, 1.0};
    hash_grid g(centres, radii, 2);
    CHECK(g.candidates(dvec3(0.0)).empty());
    CHECK(g.cell_size() == 0.0);
    g.build(std::vector<dvec3>{dvec3(0.0)}, std::vector<double>{1.0});
    CHECK(g.candidates(dvec3(0.5)).size() == 1);
    CHECK(g.candidates(dvec3(std::numeric_limits<double>::quiet_NaN())).empty());
    g.build({}, {});
    CHECK(g.candidates(dvec3(0.0)).empty());
}

TEST_CASE("hash_grid: items 1e300 apart with radii of 1e-300 are each found, and only there", "[render][hash_grid]") {
    // (q - lo) / cell is 1e600 here: infinite in double; the cell index is clamped, not converted.
    // The unclamped conversion is undefined: -fsanitize=float-cast-overflow (not in GCC's
    // 'undefined' set) stops this test on it ("inf is outside the range of ... 'long int'").
    const std::vector<dvec3> centres{dvec3(0.0), dvec3(1e300, 0.0, -1e300), dvec3(-1e300, 1e300, 0.0)};
    const std::vector<double> radii(centres.size(), 1e-300);
    const hash_grid grid(centres, radii);
    for (std::uint32_t i = 0; i < centres.size(); ++i) {
        INFO("item " << i);
        const auto found = grid.candidates(centres[i]);
        REQUIRE(std::count(found.begin(), found.end(), i) == 1);
        const std::size_t within =
            std::size_t(std::count_if(found.begin(), found.end(), [&](std::uint32_t j) {
                return glm::length(centres[j] - centres[i]) < radii[j];
            }));
        REQUIRE(within == 1);
    }
}

TEST_CASE("hash_grid: items with denormal radii are candidates at their centres", "[render][hash_grid]") {
    // The cell is 2 x 4.9e-324, whose inverse overflows to infinity. cell_of multiplies by that
    // inverse (hash_grid.hpp): uncapped, an item's box corner -4.9e-324 from the lowest centre
    // maps to -infinity, clamped to 2^53 cells below, and the build lists the item in 2^54 cells
    // (it hung); 0 x infinity would be NaN. Capped at the largest double, the corners map to
    // cells -1 and 0. (No point is covered: r^2 underflows to 0, so |x - c|^2 < r^2 holds
    // nowhere; the candidates are tested.)
    const double tiny = std::numeric_limits<double>::denorm_min();
    const std::vector<dvec3> centres{dvec3(0.0), dvec3(1.0, 0.0, 0.0), dvec3(0.0, 2.0, -3.0)};
    const std::vector<double> radii(centres.size(), tiny);
    const hash_grid grid(centres, radii);
    REQUIRE(grid.cell_size() == 2 * tiny);
    for (std::uint32_t i = 0; i < centres.size(); ++i) {
        INFO("item " << i);
        const auto found = grid.candidates(centres[i]);
        CHECK(std::count(found.begin(), found.end(), i) == 1);
    }
}

namespace {

// Each of R threads builds its `grids[r]` with build_shared over `it`, split by `bounds`; returns
// each thread's exception message ("" when none).
std::vector<std::string> build_together(std::vector<hash_grid>& grids, test::team_hall& hall, const items& it,
                                        const std::vector<std::size_t>& bounds) {
    const unsigned ranks = unsigned(grids.size());
    std::vector<std::string> failed(ranks);
    std::vector<std::thread> threads;
    for (unsigned r = 0; r < ranks; ++r)
        threads.emplace_back([&, r] {
            test::thread_team team(hall, r, ranks);
            try {
                grids[r].build_shared(it.centres, it.radii, bounds, team);
            } catch (const std::exception& e) {
                failed[r] = e.what();
            }
        });
    for (auto& t : threads) t.join();
    return failed;
}

// Every grid's candidates at every query are `one`'s.
void check_same(const std::vector<hash_grid>& grids, const hash_grid& one, const std::vector<dvec3>& queries) {
    for (std::size_t r = 0; r < grids.size(); ++r)
        for (std::size_t k = 0; k < queries.size(); ++k) {
            const auto a = grids[r].candidates(queries[k]), b = one.candidates(queries[k]);
            INFO("process " << r << ", query " << k);
            REQUIRE(std::vector<std::uint32_t>(a.begin(), a.end()) == std::vector<std::uint32_t>(b.begin(), b.end()));
        }
}

} // namespace

TEST_CASE("hash_grid: a grid built together by 1, 2, 3 processes lists what one build lists", "[render][hash_grid][shared]") {
    // Threads as the processes (tests/render/thread_team.hpp). Uniform and clustered items with
    // invalid ones among them, parts of unequal sizes and an empty one; rebuilt smaller (the rooms
    // kept) and larger (every region grown: new memory), on the same grids. The candidates must
    // be one process's (whose build the tests above hold to brute force), and on the small set
    // check_queries holds the shared grid to brute force too.
    INFO("seeds 41-46");
    const items big = make_items(41, 24'000, dvec3(0.0), dvec3(3.0), 0.01, 0.08, false);
    const items small = make_items(42, 3'000, dvec3(-1.0), dvec3(1.0), 0.02, 0.2, true);
    const items bigger = make_items(43, 40'000, dvec3(-2.0), dvec3(2.0), 0.02, 0.1, true);
    for (unsigned ranks = 1; ranks <= 3; ++ranks) {
        INFO(ranks << " processes");
        // Unequal parts: the first process takes a fifth; with 3, the middle one none.
        const auto split = [&](std::size_t n) {
            std::vector<std::size_t> b(ranks + 1, n);
            b[0] = 0;
            if (ranks == 2) b[1] = n / 5;
            if (ranks == 3) b[1] = b[2] = n / 5;
            return b;
        };
        test::team_hall hall(ranks);
        std::vector<hash_grid> grids(ranks);
        std::uint64_t seed = 44;
        for (const items* it : {&big, &small, &bigger}) {
            const std::vector<std::string> failed = build_together(grids, hall, *it, split(it->centres.size()));
            for (const std::string& f : failed) REQUIRE(f.empty());
            const hash_grid one(it->centres, it->radii, 1);
            dvec3 lo = it->centres[0], hi = it->centres[0];
            for (const dvec3& c : it->centres)
                if (is_finite(c)) lo = glm::min(lo, c), hi = glm::max(hi, c);
            const auto queries = make_queries(seed++, *it, lo, hi, 0.2, 1'500);
            check_same(grids, one, queries);
            if (it == &small) check_queries(grids.back(), *it, queries); // brute force: the small set only
            for (const hash_grid& g : grids) CHECK(g.cell_size() == one.cell_size());
        }
        CHECK(hall.grown() >= 3); // region 0, the entries' room and the items, at least once each
    }
}

TEST_CASE("hash_grid: a shared build of no valid item lists none, and wrong bounds throw on every process", "[render][hash_grid][shared]") {
    const items none{{dvec3(0.0), dvec3(1.0)}, {0.0, -1.0}};
    test::team_hall hall(2);
    std::vector<hash_grid> grids(2);
    for (const std::string& f : build_together(grids, hall, none, {0, 1, 2})) CHECK(f.empty());
    for (const hash_grid& g : grids) CHECK(g.candidates(dvec3(0.0)).empty());
    CHECK(hall.grown() == 0); // nothing shared was needed
    // Bounds that do not end at the item count: every process refuses, before any collective.
    for (const std::string& f : build_together(grids, hall, none, {0, 1, 1})) CHECK_THAT(f, Catch::Contains("bounds"));
}

TEST_CASE("thread_team: a failure passed to sync makes every process throw the lowest rank's message", "[render][hash_grid][shared]") {
    // The semantics build_shared relies on (its pass 1 catches, then syncs with the message).
    test::team_hall hall(3);
    std::vector<std::string> caught(3);
    std::vector<std::thread> threads;
    for (unsigned r = 0; r < 3; ++r)
        threads.emplace_back([&, r] {
            test::thread_team team(hall, r, 3);
            try {
                team.sync(r == 0 ? "" : "rank " + std::to_string(r) + " failed");
            } catch (const std::exception& e) {
                caught[r] = e.what();
            }
            team.sync({}); // and the team goes on: the next meeting is clean
        });
    for (auto& t : threads) t.join();
    for (const std::string& c : caught) CHECK(c == "rank 1 failed");
}
