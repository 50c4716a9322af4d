// Watertightness: a ray that starts inside a closed mesh must leave it, so it must hit. Rays are
// aimed exactly at vertices and at points on edges, where a test that is not watertight lets
// rays slip between neighbouring triangles.
#include "support.hpp"

#include <set>

using namespace photon;

namespace {

template <std::floating_point T>
void check_closed_mesh_catches_every_ray(const indexed_mesh<double>& input, const std::string& name,
                                         const std::vector<dvec3>& inside, std::uint64_t seed) {
    const triangle_mesh<T> m(test::as<T>(input));
    REQUIRE(m.report().closed);
    // The targets: every vertex, every edge's midpoint and two random points on each edge,
    // computed in T (so they are on the edge up to rounding, as a real ray would be).
    std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (const auto& t : input.triangles)
        for (int k = 0; k < 3; ++k)
            edges.insert(std::minmax(t[static_cast<std::size_t>(k)],
                                     t[static_cast<std::size_t>((k + 1) % 3)]));
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<vec3<T>> targets;
    for (const auto& v : input.vertices) targets.push_back(vec3<T>(v));
    for (const auto& [a, b] : edges) {
        const vec3<T> va(input.vertices[a]), vb(input.vertices[b]);
        targets.push_back(T(0.5) * (va + vb));
        for (int k = 0; k < 2; ++k) targets.push_back(va + T(u(rng)) * (vb - va));
    }
    const T inf = std::numeric_limits<T>::infinity();
    std::size_t rays = 0, misses = 0;
    for (const auto& o64 : inside) {
        const vec3<T> o(o64);
        for (const auto& target : targets) {
            ++rays;
            const basic_ray<T> ray(o, target - o); // not normalised: no rounding of the aim
            if (!m.closest_hit(ray, T(0), inf)) ++misses;
        }
    }
    INFO(name << " (" << m.size() << " triangles), " << rays << " rays from " << inside.size()
              << " inside points at vertices and edges, seed " << seed);
    CHECK(misses == 0);
}

std::vector<dvec3> points_near_origin(double radius, int count, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<dvec3> out{dvec3(0.0)};
    while (static_cast<int>(out.size()) < count) {
        const dvec3 p(u(rng), u(rng), u(rng));
        if (glm::dot(p, p) <= 1.0) out.push_back(radius * p);
    }
    return out;
}

} // namespace

TEMPLATE_TEST_CASE("rays from inside a closed mesh at its vertices and edges always hit",
                   "[mesh][watertight]", float, double) {
    using T = TestType;
    // The icosahedron's inscribed radius is 0.79 and the bumpy sphere's radius is at least 0.7:
    // points within 0.5 of the origin are inside.
    const auto inside = points_near_origin(0.5, 4, 7);
    for (int s : {0, 1, 3, 4})
        check_closed_mesh_catches_every_ray<T>(make_icosphere<double>(s),
                                               "icosphere " + std::to_string(s), inside, 8);
    check_closed_mesh_catches_every_ray<T>(test::bumpy_icosphere(3), "bumpy icosphere 3", inside, 9);
    // Far from the origin, where the absolute rounding is larger.
    auto far = make_icosphere<double>(3, dvec3(1000.0, -2000.0, 500.0), 3.0);
    std::vector<dvec3> far_inside;
    for (const auto& p : inside) far_inside.push_back(dvec3(1000.0, -2000.0, 500.0) + 3.0 * p);
    check_closed_mesh_catches_every_ray<T>(far, "icosphere 3 far away", far_inside, 10);
}

TEST_CASE("rays from inside libcgal-demo's sphere.off at its vertices and edges always hit",
          "[mesh][watertight]") {
    const auto m = test::cgal_demo_mesh("sphere.off");
    if (!m) return;
    const mesh shape(*m);
    const aabb<double> box = shape.bounds();
    const dvec3 c = 0.5 * (box.lo + box.hi);
    const double r = 0.2 * glm::length(box.extent());
    std::vector<dvec3> inside;
    for (const auto& p : points_near_origin(1.0, 4, 11)) inside.push_back(c + r * p);
    check_closed_mesh_catches_every_ray<double>(*m, "sphere.off", inside, 12);
}
