// The kd-tree against brute force, by distances (ties make indices ambiguous): k-nearest with and
// without a radius cap and radius queries, on uniform, clustered (caustic-like) and degenerate
// inputs (a plane, many copies of one point, one point, none), k larger than the map, every leaf
// size, every storage the tree reads, and two threads querying one tree. 10^5 queries in all.
#include <photon/core/deposit.hpp>
#include <photon/core/parallel.hpp>
#include <photon/map/kd_tree.hpp>
#include <photon/random/pcg32.hpp>
#include <photon/store/storage.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

using photon::dvec3;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

double distance_squared(const dvec3& p, const dvec3& q) { // the tree's own formula, term for term
    const dvec3 d = p - q;
    return d.x * d.x + d.y * d.y + d.z * d.z;
}

/// The squared distances of every point to q, in storage order.
std::vector<double> all_distances(const std::vector<dvec3>& points, const dvec3& q) {
    std::vector<double> d(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) d[i] = distance_squared(points[i], q);
    return d;
}

/// The k smallest of the squared distances d within max_radius, nearest first.
std::vector<double> smallest(const std::vector<double>& all, std::size_t k, double max_radius) {
    std::vector<double> d;
    d.reserve(all.size());
    for (const double x : all)
        if (x <= max_radius * max_radius) d.push_back(x);
    const auto keep = static_cast<std::ptrdiff_t>(std::min(k, d.size()));
    if (keep < std::ssize(d)) std::nth_element(d.begin(), d.begin() + keep, d.end());
    d.resize(static_cast<std::size_t>(keep));
    std::sort(d.begin(), d.end());
    return d;
}

/// The squared distances of the k nearest points within max_radius, nearest first.
std::vector<double> brute_knn(const std::vector<dvec3>& points, const dvec3& q, std::size_t k, double max_radius) {
    return smallest(all_distances(points, q), k, max_radius);
}

dvec3 in_box(photon::pcg32& rng, double lo, double hi) {
    return {lo + (hi - lo) * rng.uniform(), lo + (hi - lo) * rng.uniform(), lo + (hi - lo) * rng.uniform()};
}

/// The inputs: name and points, all seeded.
std::vector<std::pair<std::string, std::vector<dvec3>>> inputs(std::size_t n) {
    photon::pcg32 rng(20261216);
    std::vector<std::pair<std::string, std::vector<dvec3>>> out;
    std::vector<dvec3> uniform, clustered, plane, coincident;
    for (std::size_t i = 0; i < n; ++i) uniform.push_back(in_box(rng, 0, 1));
    // A caustic on the floor z = 0: a thin bright ring (the photons a glass ball focuses) with a
    // dense spot at its centre, over a sparse background; the densities differ by 10^4.
    for (std::size_t i = 0; i < n; ++i) {
        const double u = rng.uniform(), phi = 2 * std::numbers::pi * rng.uniform();
        if (u < 0.5) {
            const double r = 0.2 + 1e-3 * rng.uniform();
            clustered.push_back({0.5 + r * std::cos(phi), 0.5 + r * std::sin(phi), 0});
        } else if (u < 0.8) {
            const double r = 1e-3 * std::sqrt(rng.uniform());
            clustered.push_back({0.5 + r * std::cos(phi), 0.5 + r * std::sin(phi), 0});
        } else {
            clustered.push_back({rng.uniform(), rng.uniform(), 0});
        }
    }
    for (std::size_t i = 0; i < n; ++i) plane.push_back({rng.uniform(), rng.uniform(), 0.25});
    // Half the points at one place, the rest uniform, a few of those repeated too.
    for (std::size_t i = 0; i < n / 2; ++i) coincident.push_back({0.5, 0.5, 0.5});
    for (std::size_t i = n / 2; i < n; ++i)
        coincident.push_back(i % 10 == 0 ? coincident.back() : in_box(rng, 0, 1));
    out.emplace_back("uniform", std::move(uniform));
    out.emplace_back("clustered (caustic ring and spot)", std::move(clustered));
    out.emplace_back("all on a plane", std::move(plane));
    out.emplace_back("half at one point", std::move(coincident));
    out.emplace_back("one point", std::vector<dvec3>{{0.3, 0.6, 0.9}});
    out.emplace_back("none", std::vector<dvec3>{});
    return out;
}

/// A query near the data: a random point of it (exactly, or jittered), or anywhere around it.
dvec3 query_for(photon::pcg32& rng, const std::vector<dvec3>& points) {
    const double u = rng.uniform();
    if (points.empty() || u < 0.3) return in_box(rng, -0.2, 1.2);
    const dvec3& p = points[static_cast<std::size_t>(rng.uniform() * double(points.size()))];
    return u < 0.4 ? p : p + 1e-2 * (in_box(rng, 0, 1) - 0.5);
}

/// Checks one k-nearest answer against brute force: same sorted distances, and each index names a
/// distinct point at the distance reported. Returns the first difference ("" when none), so the
/// caller asserts once per query (Catch2 assertions in the inner loop would dominate the run).
std::string check_knn(const photon::kd_tree& tree, const std::vector<dvec3>& points, const dvec3& q,
                      std::size_t k, double max_radius, photon::knn_result& result,
                      const std::vector<double>& expected) {
    tree.nearest(q, k, max_radius, result);
    result.sort();
    if (result.size() != expected.size())
        return "found " + std::to_string(result.size()) + ", brute force " + std::to_string(expected.size());
    std::vector<std::uint32_t> seen;
    for (std::size_t i = 0; i < expected.size(); ++i) {
        const photon::neighbor& n = result.neighbors()[i];
        if (n.index >= points.size()) return "index out of range at " + std::to_string(i);
        seen.push_back(n.index);
        if (n.distance_squared != distance_squared(points[n.index], q))
            return "distance of index " + std::to_string(n.index) + " misreported";
        if (n.distance_squared != expected[i])
            return "neighbour " + std::to_string(i) + " at " + std::to_string(n.distance_squared) +
                   ", brute force " + std::to_string(expected[i]);
    }
    std::sort(seen.begin(), seen.end());
    if (std::adjacent_find(seen.begin(), seen.end()) != seen.end()) return "an index reported twice";
    return "";
}

} // namespace

TEST_CASE("kd_tree k-nearest and radius queries equal brute force", "[map][kd_tree]") {
    // 5 non-empty inputs of 700 points x 3 leaf sizes x ~6700 queries, and the empty map: 10^5
    // queries (each a k-nearest and a radius query).
    const std::size_t n = 700, queries_per_tree = 6700;
    for (const auto& [name, points] : inputs(n)) {
        for (const std::uint32_t leaf : {1u, 8u, 32u}) {
            INFO(name << ", leaf size " << leaf << ", seed 7");
            const photon::kd_tree tree(points, {.leaf_size = leaf});
            REQUIRE(tree.size() == points.size());
            photon::pcg32 rng(7);
            photon::knn_result result(1);
            std::vector<double> found;
            const std::size_t ks[] = {1, 2, 10, 50, 100};
            for (std::size_t qi = 0; qi < queries_per_tree; ++qi) {
                const dvec3 q = query_for(rng, points);
                const std::size_t k = qi % 16 == 0 ? points.size() + 5 : ks[qi % 5]; // more than the map
                const std::vector<double> distances = all_distances(points, q);
                const double cap = qi % 3 == 0 ? inf : 0.3 * rng.uniform();
                INFO("query " << qi << " at (" << q.x << ", " << q.y << ", " << q.z << "), k " << k << ", cap " << cap);
                REQUIRE(check_knn(tree, points, q, k, cap, result, smallest(distances, k, cap)) == "");

                const double radius = qi % 7 == 0 ? 0.0 : 0.2 * rng.uniform();
                found.clear();
                bool consistent = true;
                tree.for_each_within(q, radius, [&](std::uint32_t i, double d2) {
                    consistent = consistent && i < points.size() && d2 == distance_squared(points[i], q);
                    found.push_back(d2);
                });
                std::sort(found.begin(), found.end());
                REQUIRE(consistent);
                REQUIRE(found == smallest(distances, points.size(), radius));
            }
        }
    }
}

TEST_CASE("kd_tree on a deeper tree: 10^5 uniform points", "[map][kd_tree]") {
    photon::pcg32 rng(11);
    std::vector<dvec3> points;
    for (int i = 0; i < 100'000; ++i) points.push_back(in_box(rng, 0, 1));
    const photon::kd_tree tree(points);
    photon::knn_result result(1);
    INFO("seed 11");
    for (int qi = 0; qi < 100; ++qi) {
        const dvec3 q = query_for(rng, points);
        const std::size_t k = qi % 2 ? 100 : 500;
        REQUIRE(check_knn(tree, points, q, k, inf, result, brute_knn(points, q, k, inf)) == "");
    }
}

TEST_CASE("kd_tree reads deposits, photon storages and points alike", "[map][kd_tree]") {
    photon::pcg32 rng(3);
    std::vector<dvec3> points;
    std::vector<photon::deposit> deposits;
    photon::contiguous_storage contiguous;
    photon::pointer_storage pointers;
    for (int i = 0; i < 500; ++i) {
        points.push_back(in_box(rng, -1, 1));
        deposits.push_back({.position = points.back()});
        contiguous.push_back(photon::photon_t(points.back(), {0, 0, -1}));
        pointers.push_back(contiguous[contiguous.size() - 1]);
    }
    const photon::kd_tree from_points(points), from_deposits(deposits), from_contiguous(contiguous),
        from_pointers(pointers), from_accessor(points.size(), [&](std::size_t i) { return points[i]; });
    photon::knn_result a(20), b(20);
    for (int qi = 0; qi < 200; ++qi) {
        const dvec3 q = in_box(rng, -1, 1);
        from_points.nearest(q, 20, inf, a);
        a.sort();
        for (const photon::kd_tree* t : {&from_deposits, &from_contiguous, &from_pointers, &from_accessor}) {
            t->nearest(q, 20, inf, b);
            b.sort();
            REQUIRE(b.size() == a.size());
            for (std::size_t i = 0; i < a.size(); ++i) { // same points, same order: the same tree
                CHECK(b.neighbors()[i].index == a.neighbors()[i].index);
                CHECK(b.neighbors()[i].distance_squared == a.neighbors()[i].distance_squared);
            }
        }
    }
}

TEST_CASE("kd_tree leaves out non-finite points and reports the others' indices", "[map][kd_tree]") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<dvec3> points{{0, 0, 0}, {nan, 0, 0}, {1, 0, 0}, {0, inf, 0}, {2, 0, 0}};
    const photon::kd_tree tree(points, {.leaf_size = 1});
    CHECK(tree.size() == 3);
    photon::knn_result r(10);
    tree.nearest({1.9, 0, 0}, 10, inf, r);
    r.sort();
    REQUIRE(r.size() == 3);
    CHECK(r.neighbors()[0].index == 4);
    CHECK(r.neighbors()[1].index == 2);
    CHECK(r.neighbors()[2].index == 0);
}

TEST_CASE("a filtered k-nearest search finds the k nearest accepted points", "[map][kd_tree]") {
    photon::pcg32 rng(5);
    std::vector<dvec3> points, odd;
    for (int i = 0; i < 3000; ++i) {
        points.push_back(in_box(rng, 0, 1));
        if (i % 2) odd.push_back(points.back());
    }
    const photon::kd_tree tree(points);
    photon::knn_result result(0);
    INFO("seed 5");
    for (int qi = 0; qi < 500; ++qi) {
        const dvec3 q = in_box(rng, 0, 1);
        result.reset(30, 0.2);
        photon::accepting only_odd(result, [](std::uint32_t i) { return i % 2 == 1; });
        tree.find_neighbors(q, only_odd);
        result.sort();
        const std::vector<double> expected = brute_knn(odd, q, 30, 0.2);
        REQUIRE(result.size() == expected.size());
        bool same = true;
        for (std::size_t i = 0; i < expected.size(); ++i)
            same = same && result.neighbors()[i].index % 2 == 1 && result.neighbors()[i].distance_squared == expected[i];
        REQUIRE(same);
    }
}

TEST_CASE("two threads querying one tree get what one thread gets", "[map][kd_tree]") {
    photon::pcg32 rng(9);
    std::vector<dvec3> points, queries;
    for (int i = 0; i < 20'000; ++i) points.push_back(in_box(rng, 0, 1));
    for (int i = 0; i < 4'000; ++i) queries.push_back(in_box(rng, 0, 1));
    const photon::kd_tree tree(points);
    const auto farthest = [&](unsigned threads) {
        std::vector<double> out(queries.size());
        photon::parallel_for(queries.size(), threads, 64, [&](std::size_t begin, std::size_t end) {
            photon::knn_result r(50); // one result set per chunk: nothing shared
            for (std::size_t i = begin; i < end; ++i) {
                tree.nearest(queries[i], 50, inf, r);
                out[i] = r.max_distance_squared();
            }
        });
        return out;
    };
    CHECK(farthest(2) == farthest(1));
}

TEST_CASE("k = 0, a negative or NaN radius find nothing", "[map][kd_tree]") {
    const std::vector<dvec3> points{{0, 0, 0}, {1, 0, 0}};
    const photon::kd_tree tree(points);
    photon::knn_result r(0);
    tree.nearest({0, 0, 0}, 0, inf, r);
    CHECK(r.size() == 0);
    tree.nearest({0, 0, 0}, 5, -1.0, r);
    CHECK(r.size() == 0);
    tree.nearest({0, 0, 0}, 5, std::numeric_limits<double>::quiet_NaN(), r);
    CHECK(r.size() == 0);
    tree.nearest({0, 0, 0}, 5, 0.0, r); // a zero radius finds the points exactly at the query
    CHECK(r.size() == 1);
    int visited = 0;
    tree.for_each_within({0, 0, 0}, -2.0, [&](std::uint32_t, double) { ++visited; });
    CHECK(visited == 0);
}
