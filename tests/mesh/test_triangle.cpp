// The watertight ray-triangle test on cases whose answers are known by hand.
#include "support.hpp"

using namespace photon;

TEMPLATE_TEST_CASE("a ray through a triangle's centroid hits it there", "[mesh][triangle]", float,
                   double) {
    using T = TestType;
    const basic_triangle<T> tri{{0, 0, 0}, {3, 0, 0}, {0, 3, 0}};
    const basic_ray<T> ray({1, 1, 5}, {0, 0, -1});
    const auto h = intersect_triangle(ray, tri, T(0), std::numeric_limits<T>::infinity());
    REQUIRE(h);
    CHECK(h->t == T(5));
    for (const T b : h->barycentric) CHECK(b == Approx(1.0 / 3.0).epsilon(1e-6));
    const vec3<T> p = h->point_on(tri);
    CHECK(p.x == Approx(1.0));
    CHECK(p.y == Approx(1.0));
    CHECK(p.z == T(0));
}

TEMPLATE_TEST_CASE("the triangle test is two-sided and respects (t_min, t_max)",
                   "[mesh][triangle]", float, double) {
    using T = TestType;
    const basic_triangle<T> tri{{0, 0, 0}, {3, 0, 0}, {0, 3, 0}};
    const T inf = std::numeric_limits<T>::infinity();
    // From below, through the back face.
    const auto below = intersect_triangle(basic_ray<T>({1, 1, -2}, {0, 0, 1}), tri, T(0), inf);
    REQUIRE(below);
    CHECK(below->t == T(2));
    // Behind the origin, or beyond t_max: no hit.
    CHECK_FALSE(intersect_triangle(basic_ray<T>({1, 1, 2}, {0, 0, 1}), tri, T(0), inf));
    CHECK_FALSE(intersect_triangle(basic_ray<T>({1, 1, 5}, {0, 0, -1}), tri, T(0), T(4.5)));
    CHECK_FALSE(intersect_triangle(basic_ray<T>({1, 1, 5}, {0, 0, -1}), tri, T(5), inf));
    // Outside the triangle (x + y > 3), and in its plane.
    CHECK_FALSE(intersect_triangle(basic_ray<T>({2, 2, 5}, {0, 0, -1}), tri, T(0), inf));
    CHECK_FALSE(intersect_triangle(basic_ray<T>({-1, 1, 0}, {1, 0, 0}), tri, T(0), inf));
}

TEMPLATE_TEST_CASE("rays through a shared edge or vertex hit both triangles", "[mesh][triangle]",
                   float, double) {
    using T = TestType;
    // A unit square split along its diagonal (0,0)-(1,1); edge values are exactly 0 there.
    const basic_triangle<T> lower{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
    const basic_triangle<T> upper{{0, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const T inf = std::numeric_limits<T>::infinity();
    for (const T s : {T(0), T(0.25), T(0.5), T(1)}) {
        INFO("point on the diagonal at s = " << s);
        const basic_ray<T> ray({s, s, 1}, {0, 0, -1});
        CHECK(intersect_triangle(ray, lower, T(0), inf));
        CHECK(intersect_triangle(ray, upper, T(0), inf));
    }
}

TEMPLATE_TEST_CASE("a mesh's hit reports its face, point and outward normal", "[mesh][triangle]",
                   float, double) {
    using T = TestType;
    const triangle_mesh<T> m(test::as<T>(make_icosphere<double>(2)));
    REQUIRE(m.report().closed);
    REQUIRE_FALSE(m.report().flipped);
    const T inf = std::numeric_limits<T>::infinity();
    const auto h = m.closest_hit(basic_ray<T>({0, 0, 5}, {0, 0, -1}), T(0), inf);
    REQUIRE(h);
    CHECK(h->t == Approx(4.0).margin(0.05)); // the faces lie just inside the unit sphere
    CHECK(h->normal.z > T(0.9));             // outward at the top
    CHECK(glm::length(h->normal) == Approx(1.0));
    // From inside, the first hit is the far side, with the same outward convention.
    const auto inside = m.closest_hit(basic_ray<T>({0, 0, 0}, {0, 0, 1}), T(0), inf);
    REQUIRE(inside);
    CHECK(glm::dot(inside->normal, vec3<T>(0, 0, 1)) > T(0));
    // A zero direction hits nothing.
    CHECK_FALSE(m.closest_hit(basic_ray<T>({0, 0, 0}, {0, 0, 0}), T(0), inf));
    // An empty mesh hits nothing.
    CHECK_FALSE(triangle_mesh<T>().intersect(basic_ray<T>({0, 0, 5}, {0, 0, -1}), T(0), inf));
}

TEST_CASE("an inside-out closed mesh is turned outward, degenerate faces are skipped",
          "[mesh][triangle]") {
    auto m = make_icosphere<double>(1);
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
    // Three degenerate triangles: a repeated index, a repeated position, three collinear points.
    m.vertices.push_back({5, 5, 5});
    m.vertices.push_back({5, 5, 5});
    m.vertices.push_back({6, 6, 6});
    const auto n = static_cast<std::uint32_t>(m.vertices.size());
    m.triangles.push_back({0, 0, 1});
    m.triangles.push_back({n - 3, n - 2, n - 1});
    m.vertices.push_back({7, 7, 7});
    m.triangles.push_back({n - 3, n - 1, n});
    const mesh flipped(m);
    CHECK(flipped.report().input_triangles == 80 + 3);
    CHECK(flipped.report().degenerate_triangles == 3);
    CHECK(flipped.size() == 80);
    CHECK(flipped.report().closed);
    CHECK(flipped.report().flipped);
    const auto h = flipped.intersect(ray_t({0, 0, 5}, {0, 0, -1}), 0.0, 1e30);
    REQUIRE(h);
    CHECK(h->normal.z > 0.9);
}

TEMPLATE_TEST_CASE("find_pair finds what find finds on each triangle, bit for bit",
                   "[mesh][triangle]", float, double) {
    // The BVH's leaves and the brute-force loop test two triangles at a time (SSE2 lanes for
    // double); the lanes must do find's arithmetic exactly. Random triangles and rays, a third of
    // them aimed at an edge (where the edge functions are near 0) and t_max cutting some hits.
    using T = TestType;
    std::mt19937_64 rng(41);
    std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
    int hits = 0, differences = 0;
    const auto same = [](const auto& a, const auto& b) {
        if (bool(a) != bool(b)) return false;
        return !a || (a->t == b->t && a->u == b->u && a->v == b->v && a->w == b->w && a->det == b->det);
    };
    for (int i = 0; i < 20000; ++i) {
        basic_triangle<T> tri[2];
        for (auto& t : tri)
            t = {vec3<T>(dvec3(u(rng), u(rng), u(rng))), vec3<T>(dvec3(u(rng), u(rng), u(rng))),
                 vec3<T>(dvec3(u(rng), u(rng), u(rng)))};
        const auto& aim = tri[i % 2];
        const T b = i % 3 == 0 ? T(0) : T(unit(rng)) * T(0.5);
        const vec3<T> target = aim.v0 + T(unit(rng)) * T(0.5) * (aim.v1 - aim.v0) + b * (aim.v2 - aim.v0);
        const vec3<T> o(dvec3(3.0 * u(rng), 3.0 * u(rng), 3.0 * u(rng)));
        const watertight_ray<T> w(basic_ray<T>(o, target - o));
        const T t_max = i % 5 == 0 ? T(0.7) : std::numeric_limits<T>::infinity();
        std::optional<typename watertight_ray<T>::candidate> c0, c1;
        w.find_pair(tri[0], tri[1], T(0), t_max, c0, c1);
        const auto s0 = w.find(tri[0], T(0), t_max), s1 = w.find(tri[1], T(0), t_max);
        hits += bool(s0) + bool(s1);
        differences += !same(c0, s0) + !same(c1, s1);
    }
    INFO(hits << " hits of 40000 tests, seed 41");
    CHECK(differences == 0);
    CHECK(hits > 10000);
}
