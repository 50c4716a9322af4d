// The BVH against the brute-force loop over every triangle: same closest hit for 10^5 random
// rays on each mesh. Both use the same triangle test, so the nearest t must be equal bit for
// bit; the face may differ only on a tie (a ray through an edge or vertex shared by two faces).
#include "support.hpp"

using namespace photon;

namespace {

template <std::floating_point T>
void check_against_brute_force(const indexed_mesh<double>& input, const std::string& name,
                               std::uint64_t seed) {
    const triangle_mesh<T> m(test::as<T>(input));
    REQUIRE(m.size() > 0);
    // Origins in the mesh's box grown by half its size on each side; half the rays are aimed at
    // a random point of a random triangle (so most hit, many near edges), half go anywhere.
    aabb<T> box = m.bounds();
    const vec3<T> grow = T(0.5) * box.extent();
    box.lo -= grow;
    box.hi += grow;
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<std::size_t> pick(0, m.size() - 1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    constexpr int rays = 100000;
    const T inf = std::numeric_limits<T>::infinity();
    int hits = 0, mismatches = 0, ties = 0;
    std::string first_mismatch;
    for (int i = 0; i < rays; ++i) {
        const vec3<T> o = test::random_point(rng, box);
        vec3<T> d;
        if (i % 2 == 0) {
            d = test::random_direction<T>(rng);
        } else {
            const auto& tri = m.triangles()[pick(rng)];
            double a = u(rng), b = u(rng);
            if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
            d = glm::normalize(tri.v0 + T(a) * (tri.v1 - tri.v0) + T(b) * (tri.v2 - tri.v0) - o);
        }
        const basic_ray<T> ray(o, d);
        const auto fast = m.closest_hit(ray, T(0), inf);
        const auto slow = m.closest_hit_brute_force(ray, T(0), inf);
        if (slow) ++hits;
        const bool same = bool(fast) == bool(slow) && (!fast || fast->t == slow->t);
        if (same && fast && fast->face != slow->face) ++ties;
        if (!same && mismatches++ == 0)
            first_mismatch = "ray " + std::to_string(i) + ": bvh " +
                             (fast ? std::to_string(fast->t) : "miss") + ", brute force " +
                             (slow ? std::to_string(slow->t) : "miss");
    }
    INFO(name << " (" << m.size() << " triangles, BVH depth " << m.tree().depth() << "), seed "
              << seed << ": " << hits << " hits of " << rays << " rays, " << ties
              << " ties on shared edges; " << first_mismatch);
    CHECK(mismatches == 0);
    CHECK(hits > rays / 3); // the aimed half hits: the comparison is not over misses only
}

} // namespace

TEMPLATE_TEST_CASE("BVH closest hit equals brute force on generated meshes", "[mesh][bvh]", float,
                   double) {
    // Kept small: the brute-force side costs 10^5 x triangles tests (~10 ns each).
    check_against_brute_force<TestType>(make_icosphere<double>(0), "icosphere 0", 1);
    check_against_brute_force<TestType>(make_icosphere<double>(2), "icosphere 2", 2);
    if constexpr (std::is_same_v<TestType, double>)
        check_against_brute_force<TestType>(make_icosphere<double>(3), "icosphere 3", 3);
    check_against_brute_force<TestType>(test::bumpy_icosphere(2), "bumpy icosphere 2", 4);
    check_against_brute_force<TestType>(test::triangle_soup(300, 5), "triangle soup", 5);
}

TEST_CASE("BVH closest hit equals brute force on libcgal-demo meshes", "[mesh][bvh]") {
    for (const char* name : {"sphere.off", "cactus.off"})
        if (const auto m = test::cgal_demo_mesh(name))
            check_against_brute_force<double>(*m, name, 6);
}

TEST_CASE("the BVH is a valid hierarchy", "[mesh][bvh]") {
    const mesh m(make_icosphere<double>(4));
    const auto& nodes = m.tree().nodes();
    // Every triangle is in exactly one leaf, and inside the boxes of the nodes above it.
    std::vector<int> seen(m.size(), 0);
    std::vector<std::pair<std::uint32_t, aabb<double>>> stack{{0u, nodes[0].box}};
    while (!stack.empty()) {
        const auto [i, parent] = stack.back();
        stack.pop_back();
        const auto& n = nodes[i];
        CHECK(glm::all(glm::greaterThanEqual(n.box.lo, parent.lo)));
        CHECK(glm::all(glm::lessThanEqual(n.box.hi, parent.hi)));
        if (n.count > 0) {
            for (std::uint32_t k = n.right_or_first; k < n.right_or_first + n.count; ++k) {
                ++seen[k];
                for (const auto& v : {m.triangles()[k].v0, m.triangles()[k].v1, m.triangles()[k].v2}) {
                    CHECK(glm::all(glm::greaterThanEqual(v, n.box.lo)));
                    CHECK(glm::all(glm::lessThanEqual(v, n.box.hi)));
                }
            }
        } else {
            stack.emplace_back(i + 1, n.box);
            stack.emplace_back(n.right_or_first, n.box);
        }
    }
    CHECK(std::count(seen.begin(), seen.end(), 1) == static_cast<long>(m.size()));
    CHECK(m.tree().depth() < 40); // 5120 triangles: a balanced tree is ~10 deep
}

TEMPLATE_TEST_CASE("the wide BVH holds every triangle once, inside float boxes that contain it",
                   "[mesh][bvh]", float, double) {
    // Its boxes are the double boxes rounded outward to float: each triangle's vertices, in T,
    // must lie inside (not only up to rounding) the float box of every node above its leaf, and
    // every lane in use must be filled from lane 0 (the traversal stops at the first unused one).
    using T = TestType;
    const triangle_mesh<T> m(test::as<T>(test::bumpy_icosphere(4)));
    const auto& nodes = m.wide_tree().nodes();
    constexpr int width = std::remove_cvref_t<decltype(m.wide_tree())>::width;
    REQUIRE(!nodes.empty());
    std::vector<int> seen(m.size(), 0);
    struct box {
        vec3<T> lo, hi;
    };
    const T inf = std::numeric_limits<T>::infinity();
    std::vector<std::pair<std::uint32_t, box>> stack{{0u, {vec3<T>(-inf), vec3<T>(inf)}}};
    int outside = 0, unordered = 0;
    while (!stack.empty()) {
        const auto [i, parent] = stack.back();
        stack.pop_back();
        const auto& n = nodes[i];
        bool ended = false;
        for (int l = 0; l < width; ++l) {
            const bool used = n.bounds[0][l] <= n.bounds[3][l];
            if (!used) {
                ended = true;
                continue;
            }
            if (ended) ++unordered;
            box b;
            for (int a = 0; a < 3; ++a) {
                b.lo[a] = T(n.bounds[a][l]);
                b.hi[a] = T(n.bounds[a + 3][l]);
            }
            const auto inside = [&](const vec3<T>& p, const box& x) {
                return glm::all(glm::greaterThanEqual(p, x.lo)) && glm::all(glm::lessThanEqual(p, x.hi));
            };
            if (n.count[l] > 0) {
                for (std::uint32_t k = n.child[l]; k < n.child[l] + n.count[l]; ++k) {
                    ++seen[k];
                    for (const auto& v : {m.triangles()[k].v0, m.triangles()[k].v1, m.triangles()[k].v2})
                        outside += !inside(v, b) + !inside(v, parent);
                }
            } else {
                stack.emplace_back(n.child[l], b);
            }
        }
    }
    CHECK(outside == 0);
    CHECK(unordered == 0);
    CHECK(std::count(seen.begin(), seen.end(), 1) == static_cast<long>(m.size()));
}

TEST_CASE("the wide BVH's AVX2 and SSE2 paths visit the same leaves in the same order",
          "[mesh][bvh]") {
    // Where the CPU has AVX2, `traverse` tests a node's 8 lanes in one register; every other
    // x86-64 CPU takes the two 4-lane halves of `traverse_portable`. Both must compute the same
    // entry distances lane by lane, hence the same leaves, in the same order, with the same
    // t_max handed to each (the leaf test is the real nearest-hit one, so pruning is exercised).
    // A path that rounded differently, culled a lane or ordered ties otherwise would differ here.
    const mesh m(test::bumpy_icosphere(4));
    const auto& tree = m.wide_tree();
    INFO("this CPU takes the " << (tree.uses_avx2() ? "AVX2" : "SSE2 (both calls alike)")
                               << " path; seed 11");
    if (!tree.uses_avx2()) WARN("no AVX2 here: both calls take the SSE2 path, so only the leaf check below can fail");
    aabb<double> box = m.bounds();
    const dvec3 grow = 0.5 * box.extent();
    box.lo -= grow;
    box.hi += grow;
    std::mt19937_64 rng(11);
    const double inf = std::numeric_limits<double>::infinity();
    struct visit {
        std::uint32_t first, count;
        double t_max;
        bool operator==(const visit&) const = default;
    };
    std::uniform_int_distribution<std::size_t> pick(0, m.size() - 1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int differing = 0, visits = 0, aimed_without_leaf = 0;
    for (int i = 0; i < 20000; ++i) {
        // Half in a uniform direction, half aimed at a random point of a random triangle (as
        // in the test against brute force): those must reach at least that triangle's leaf.
        const dvec3 o = test::random_point(rng, box);
        dvec3 d = test::random_direction<double>(rng);
        if (i % 2 == 1) {
            const auto& tri = m.triangles()[pick(rng)];
            double a = u(rng), b = u(rng);
            if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
            d = glm::normalize(tri.v0 + a * (tri.v1 - tri.v0) + b * (tri.v2 - tri.v0) - o);
        }
        const ray_t ray(o, d);
        const watertight_ray<double> w(ray);
        const auto record = [&](std::vector<visit>& out) {
            return [&](std::uint32_t first, std::uint32_t count, double t) {
                out.push_back({first, count, t});
                for (std::uint32_t k = first; k < first + count; ++k)
                    if (const auto c = w.find(m.triangles()[k], 0.0, t)) t = c->t;
                return t;
            };
        };
        std::vector<visit> fast, portable;
        const double t_fast = tree.traverse(ray, 0.0, inf, record(fast));
        const double t_portable = tree.traverse_portable(ray, 0.0, inf, record(portable));
        visits += static_cast<int>(fast.size());
        aimed_without_leaf += i % 2 == 1 && fast.empty();
        differing += fast != portable || t_fast != t_portable;
    }
    INFO(visits << " leaf visits over 20000 rays");
    CHECK(differing == 0);
    CHECK(aimed_without_leaf == 0); // so the lists compared are not empty
}
