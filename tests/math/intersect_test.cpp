// Spheres and planes: hits from outside and inside, both sides of a plane, parallel rays,
// hits behind the origin, tangents, and the t_min / t_max window. Both sphere algorithms, both
// scalar types.
#include <photon/scene/plane.hpp>
#include <photon/scene/sphere.hpp>

#include <catch2/catch.hpp>

#include <limits>

using photon::basic_plane;
using photon::basic_ray;
using photon::basic_sphere;
using photon::vec3;

namespace {
template <class T>
constexpr T inf = std::numeric_limits<T>::infinity();
}

#define PHOTON_SPHERE_TYPES                                                                        \
    (basic_sphere<float, photon::naive_quadratic>), (basic_sphere<float, photon::robust_quadratic>), \
        (basic_sphere<double, photon::naive_quadratic>), (basic_sphere<double, photon::robust_quadratic>)

TEMPLATE_TEST_CASE("a ray from outside hits the near side of a sphere", "[sphere]", PHOTON_SPHERE_TYPES) {
    using T = typename TestType::scalar;
    const TestType s{{T(0), T(0), T(-5)}, T(2)};
    const basic_ray<T> r({T(0), T(0), T(0)}, {T(0), T(0), T(-1)});
    const auto h = s.intersect(r, T(0), inf<T>);
    REQUIRE(h);
    CHECK(h->t == Approx(3.0));
    CHECK(h->point.z == Approx(-3.0));
    CHECK(h->normal.z == Approx(1.0)); // outward, toward the ray
}

TEMPLATE_TEST_CASE("a ray from inside a sphere hits its far side with the outward normal", "[sphere]",
                   PHOTON_SPHERE_TYPES) {
    using T = typename TestType::scalar;
    const TestType s{{T(0), T(0), T(0)}, T(2)};
    const basic_ray<T> r({T(0.5), T(0), T(0)}, {T(1), T(0), T(0)});
    const auto h = s.intersect(r, T(0), inf<T>);
    REQUIRE(h);
    CHECK(h->t == Approx(1.5));
    CHECK(h->normal.x == Approx(1.0)); // outward: the photon leaves along it
}

TEMPLATE_TEST_CASE("a sphere behind the ray's origin is not hit", "[sphere]", PHOTON_SPHERE_TYPES) {
    using T = typename TestType::scalar;
    const TestType s{{T(0), T(0), T(5)}, T(1)};
    const basic_ray<T> r({T(0), T(0), T(0)}, {T(0), T(0), T(-1)});
    CHECK_FALSE(s.intersect(r, T(0), inf<T>));
}

TEMPLATE_TEST_CASE("a ray passing beside a sphere misses it", "[sphere]", PHOTON_SPHERE_TYPES) {
    using T = typename TestType::scalar;
    const TestType s{{T(0), T(0), T(-5)}, T(1)};
    const basic_ray<T> r({T(1.01), T(0), T(0)}, {T(0), T(0), T(-1)});
    CHECK_FALSE(s.intersect(r, T(0), inf<T>));
}

TEMPLATE_TEST_CASE("t_min and t_max bound the hits", "[sphere]", PHOTON_SPHERE_TYPES) {
    using T = typename TestType::scalar;
    const TestType s{{T(0), T(0), T(-5)}, T(1)};
    const basic_ray<T> r({T(0), T(0), T(0)}, {T(0), T(0), T(-1)});
    const auto near = s.intersect(r, T(0), inf<T>);
    REQUIRE(near);
    CHECK(near->t == Approx(4.0));
    const auto far = s.intersect(r, T(4.5), inf<T>); // past the near side: the far side
    REQUIRE(far);
    CHECK(far->t == Approx(6.0));
    CHECK_FALSE(s.intersect(r, T(0), T(3.9))); // nothing before t = 3.9
}

TEMPLATE_TEST_CASE("the hit point lies on the sphere and the normal is unit", "[sphere]", PHOTON_SPHERE_TYPES) {
    using T = typename TestType::scalar;
    const TestType s{{T(1), T(2), T(-7)}, T(1.5)};
    const basic_ray<T> r({T(0.3), T(2.2), T(0)}, glm::normalize(vec3<T>(T(0.1), T(-0.05), T(-1))));
    const auto h = s.intersect(r, T(0), inf<T>);
    REQUIRE(h);
    CHECK(glm::length(h->point - s.center) == Approx(1.5).epsilon(1e-5));
    CHECK(glm::length(h->normal) == Approx(1.0).epsilon(1e-6));
}

TEMPLATE_TEST_CASE("planes are hit from both sides with the same normal", "[plane]", float, double) {
    using T = TestType;
    const auto p = basic_plane<T>::through({T(0), T(-0.2), T(0)}, {T(0), T(3), T(0)});
    CHECK(p.normal.y == T(1)); // normalised when built
    const basic_ray<T> down({T(1), T(2), T(-1)}, {T(0), T(-1), T(0)});
    const basic_ray<T> up({T(1), T(-2), T(-1)}, {T(0), T(1), T(0)});
    const auto a = p.intersect(down, T(0), inf<T>);
    const auto b = p.intersect(up, T(0), inf<T>);
    REQUIRE(a);
    REQUIRE(b);
    CHECK(a->t == Approx(2.2));
    CHECK(b->t == Approx(1.8));
    CHECK(a->point.y == Approx(-0.2));
    CHECK(a->normal == b->normal);
}

TEMPLATE_TEST_CASE("a ray parallel to a plane misses it, on it or off it", "[plane]", float, double) {
    using T = TestType;
    const auto p = basic_plane<T>::through({T(0), T(0), T(0)}, {T(0), T(1), T(0)});
    CHECK_FALSE(p.intersect(basic_ray<T>({T(0), T(1), T(0)}, {T(1), T(0), T(0)}), T(0), inf<T>));
    CHECK_FALSE(p.intersect(basic_ray<T>({T(0), T(0), T(0)}, {T(0), T(0), T(1)}), T(0), inf<T>));
}

TEMPLATE_TEST_CASE("a plane behind the ray is not hit", "[plane]", float, double) {
    using T = TestType;
    const auto p = basic_plane<T>::through({T(0), T(0), T(0)}, {T(0), T(1), T(0)});
    CHECK_FALSE(p.intersect(basic_ray<T>({T(0), T(1), T(0)}, {T(0), T(1), T(0)}), T(0), inf<T>));
}

TEMPLATE_TEST_CASE("a slanted plane's hit lies on it", "[plane]", float, double) {
    using T = TestType;
    const auto p = basic_plane<T>::through({T(8), T(0), T(0)}, {T(-3), T(0), T(1)}); // airball's right wall
    const basic_ray<T> r({T(4), T(4.3), T(1)}, glm::normalize(vec3<T>(T(1), T(-0.2), T(-0.3))));
    const auto h = p.intersect(r, T(0), inf<T>);
    REQUIRE(h);
    CHECK(glm::dot(p.normal, h->point) - p.distance == Approx(0.0).margin(1e-5));
}
