// CGAL's exact kernel (Epeck) as the oracle for the watertight triangle test: hit or miss, and
// the hit point. The only translation unit of test_mesh that includes CGAL.
#include "support.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

using namespace photon;

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;

template <std::floating_point T>
K::Point_3 exact(const vec3<T>& p) {
    return {double(p.x), double(p.y), double(p.z)};
}

template <std::floating_point T>
K::Triangle_3 exact(const basic_triangle<T>& t) {
    return {exact(t.v0), exact(t.v1), exact(t.v2)};
}

template <std::floating_point T>
K::Ray_3 exact(const basic_ray<T>& r) {
    return {exact(r.origin()), K::Vector_3(double(r.direction().x), double(r.direction().y),
                                           double(r.direction().z))};
}

// The exact intersection point, when the ray meets the triangle in one point.
std::optional<K::Point_3> exact_point(const K::Ray_3& r, const K::Triangle_3& t) {
    const auto x = CGAL::intersection(r, t);
    if (!x) return std::nullopt;
    if (const auto* p = boost::get<K::Point_3>(&*x)) return *p;
    return std::nullopt; // a segment: the ray lies in the triangle's plane
}

// Distance from p to the triangle's boundary, relative to its longest edge (double).
template <std::floating_point T>
double relative_edge_distance(const dvec3& p, const basic_triangle<T>& t) {
    const dvec3 v[3] = {dvec3(t.v0), dvec3(t.v1), dvec3(t.v2)};
    double d = std::numeric_limits<double>::infinity(), longest = 0.0;
    for (int k = 0; k < 3; ++k) {
        const dvec3 a = v[k], b = v[(k + 1) % 3];
        const double s = std::clamp(glm::dot(p - a, b - a) / glm::dot(b - a, b - a), 0.0, 1.0);
        d = std::min(d, glm::length(p - (a + s * (b - a))));
        longest = std::max(longest, glm::length(b - a));
    }
    return d / longest;
}

} // namespace

TEMPLATE_TEST_CASE("on exactly representable inputs the triangle test agrees with Epeck on "
                   "every ray, edges and vertices included",
                   "[mesh][cgal]", float, double) {
    using T = TestType;
    // Integer vertices and origins in [-8, 8], directions whose dominant component is a power of
    // two: the shear, the edge functions and their products are exact in float, so the float
    // test must decide exactly as the exact kernel does. Many rays pass through edges and
    // vertices (integer points on a coarse grid).
    std::mt19937_64 rng(21);
    std::uniform_int_distribution<int> coord(-8, 8), small(-3, 3), axis(0, 2), power(0, 2);
    const T inf = std::numeric_limits<T>::infinity();
    int rays = 0, hits = 0, on_boundary = 0, disagreements = 0;
    for (int i = 0; i < 20000; ++i) {
        const basic_triangle<T> tri{vec3<T>(coord(rng), coord(rng), 0),
                                    vec3<T>(coord(rng), coord(rng), 0),
                                    vec3<T>(coord(rng), coord(rng), 0)};
        if (tri.area_vector() == vec3<T>(0)) continue;
        vec3<T> d(small(rng), small(rng), 0);
        d.z = T(-(1 << (2 + power(rng)))); // |d.z| > |d.x|, |d.y|: z is dominant
        const basic_ray<T> ray(vec3<T>(coord(rng), coord(rng), -d.z), d);
        ++rays;
        const bool ours = bool(intersect_triangle(ray, tri, T(0), inf));
        const bool oracle = CGAL::do_intersect(exact(ray), exact(tri));
        const auto p = exact_point(exact(ray), exact(tri));
        if (oracle) ++hits;
        if (p && relative_edge_distance(dvec3(CGAL::to_double(p->x()), CGAL::to_double(p->y()),
                                              CGAL::to_double(p->z())),
                                        tri) == 0.0)
            ++on_boundary;
        if (ours != oracle) ++disagreements;
    }
    INFO(rays << " rays, " << hits << " exact hits, " << on_boundary
              << " exactly on an edge or vertex, seed 21");
    CHECK(disagreements == 0);
    CHECK(on_boundary > 100); // the sample does reach the boundary cases it is meant to test
}

TEMPLATE_TEST_CASE("on random inputs the triangle test agrees with Epeck except within rounding "
                   "of an edge, and its hit point is the exact one",
                   "[mesh][cgal]", float, double) {
    using T = TestType;
    // Error model: the test works on coordinates of magnitude up to s (the largest of origin and
    // vertices) with unit roundoff eps, and its errors in the triangle's plane grow like
    // 1 / cos(incidence) = |d| |n| / |d . n| (a grazing ray moves far along the plane for a small
    // change across it). Call e = eps * s / cos(incidence). Allowed: a disagreement with Epeck only
    // where the exact hit is within 64 e of the triangle's boundary, and a hit point within 64 e
    // of the exact one. 64 is a bound with room, not a fit: the analysis gives a small constant
    // (a few roundings in the shear, the edge products and the barycentric sum).
    const double eps = std::numeric_limits<T>::epsilon();
    std::mt19937_64 rng(22);
    std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
    const T inf = std::numeric_limits<T>::infinity();
    int hits = 0, disagreements = 0, excused = 0;
    double worst_point = 0.0, worst_excused = 0.0;
    for (int i = 0; i < 20000; ++i) {
        const basic_triangle<T> tri{vec3<T>(dvec3(u(rng), u(rng), u(rng))),
                                    vec3<T>(dvec3(u(rng), u(rng), u(rng))),
                                    vec3<T>(dvec3(u(rng), u(rng), u(rng)))};
        const vec3<T> o(dvec3(3.0 * u(rng), 3.0 * u(rng), 3.0 * u(rng)));
        // Aim at a point of the triangle's plane: inside, on an edge, or just outside.
        double a = unit(rng), b = unit(rng);
        if (i % 3 == 0) b = 0.0;                     // on edge v0 v1, up to the rounding of the aim
        if (i % 3 == 1) a = 1.0 - b + 1e-7 * u(rng); // near edge v1 v2
        const vec3<T> target = tri.v0 + T(a) * (tri.v1 - tri.v0) + T(b) * (tri.v2 - tri.v0);
        const basic_ray<T> ray(o, target - o);
        const dvec3 d(ray.direction()), n(tri.area_vector());
        const double cos_incidence = std::fabs(glm::dot(d, n)) / (glm::length(d) * glm::length(n));
        if (!(cos_incidence > 0.0)) continue;
        const double s = std::max({max_abs_component(dvec3(o)), max_abs_component(dvec3(tri.v0)),
                                   max_abs_component(dvec3(tri.v1)),
                                   max_abs_component(dvec3(tri.v2))});
        const double e = eps * s / cos_incidence;
        const auto ours = intersect_triangle(ray, tri, T(0), inf);
        const auto er = exact(ray);
        const auto et = exact(tri);
        const bool oracle = CGAL::do_intersect(er, et);
        if (bool(ours) != oracle) {
            ++disagreements;
            // Where the line meets the plane, rounded: how far from the boundary, in units of e?
            const auto x = CGAL::intersection(er.supporting_line(), et.supporting_plane());
            const auto* p = x ? boost::get<K::Point_3>(&*x) : nullptr;
            if (p) {
                const dvec3 q(CGAL::to_double(p->x()), CGAL::to_double(p->y()),
                              CGAL::to_double(p->z()));
                double longest = 0.0;
                for (const auto& [v, w] : {std::pair{tri.v0, tri.v1}, std::pair{tri.v1, tri.v2},
                                           std::pair{tri.v2, tri.v0}})
                    longest = std::max(longest, glm::length(dvec3(w) - dvec3(v)));
                const double r = relative_edge_distance(q, tri) * longest / e;
                worst_excused = std::max(worst_excused, r);
                if (r <= 64.0) ++excused;
            }
            continue;
        }
        if (!ours) continue;
        ++hits;
        if (const auto p = exact_point(er, et)) {
            const dvec3 q(CGAL::to_double(p->x()), CGAL::to_double(p->y()), CGAL::to_double(p->z()));
            const dvec3 mine(ours->point_on(tri));
            worst_point = std::max(worst_point, glm::length(mine - q) / e);
        }
    }
    INFO(hits << " hits; " << disagreements << " disagreements, " << excused
              << " of them within 64 e of an edge (worst " << worst_excused
              << " e); worst hit point error " << worst_point << " e; seed 22");
    CHECK(disagreements == excused);
    CHECK(worst_point <= 64.0);
    CHECK(hits > 5000);
}

TEST_CASE("a mesh's closest hit is Epeck's closest hit over its triangles", "[mesh][cgal]") {
    // For each ray, the exact kernel finds every triangle the ray meets and the nearest exact
    // intersection point; ours must hit when it does, and at that point within 64 eps (rays
    // whose exact nearest hit is within 64 eps of an edge may pick the neighbour: same point).
    const mesh m(test::bumpy_icosphere(2));
    std::mt19937_64 rng(23);
    const double eps = std::numeric_limits<double>::epsilon();
    int hits = 0, wrong = 0;
    double worst = 0.0;
    for (int i = 0; i < 500; ++i) {
        const dvec3 o = 2.5 * test::random_direction<double>(rng);
        const dvec3 d = glm::normalize(1.4 * test::random_direction<double>(rng) - o);
        const ray_t ray(o, d);
        const auto er = exact(ray);
        std::optional<K::Point_3> nearest;
        for (const auto& tri : m.triangles()) {
            const auto et = exact(tri);
            if (!CGAL::do_intersect(er, et)) continue;
            const auto p = exact_point(er, et);
            if (p && (!nearest || CGAL::has_smaller_distance_to_point(er.source(), *p, *nearest)))
                nearest = p;
        }
        const auto ours = m.closest_hit(ray, 0.0, std::numeric_limits<double>::infinity());
        if (bool(ours) != bool(nearest)) {
            ++wrong;
            continue;
        }
        if (!ours) continue;
        ++hits;
        const dvec3 q(CGAL::to_double(nearest->x()), CGAL::to_double(nearest->y()),
                      CGAL::to_double(nearest->z()));
        worst = std::max(worst, max_abs_component(ours->point - q) / eps);
    }
    INFO(hits << " hits of 500 rays, worst point error " << worst << " eps, seed 23");
    CHECK(wrong == 0);
    CHECK(worst <= 64.0);
    CHECK(hits > 100); // aimed at a sphere of radius 1.4 around a mesh of radius 0.7 to 1.3:
    CHECK(hits < 400); // both hits and misses are tested
}
