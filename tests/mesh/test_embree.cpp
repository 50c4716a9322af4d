// The Embree backend (photon/mesh/embree_mesh.hpp, built where Embree 3 is): against CGAL's exact
// kernel over a whole mesh, with float's error model, and as a scene's mesh type loaded from the
// mesh scene files and traced.
#include "support.hpp"

#include <photon/mesh/embree_mesh.hpp>
#include <photon/photon.hpp>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

using namespace photon;

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;

K::Point_3 exact(const dvec3& p) { return {p.x, p.y, p.z}; }
K::Triangle_3 exact(const basic_triangle<double>& t) { return {exact(t.v0), exact(t.v1), exact(t.v2)}; }
dvec3 approx(const K::Point_3& p) {
    return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
}

// Distance from p to the triangle's boundary (absolute).
double edge_distance(const dvec3& p, const basic_triangle<double>& t) {
    const dvec3 v[3] = {t.v0, t.v1, t.v2};
    double d = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
        const dvec3 a = v[k], b = v[(k + 1) % 3];
        const double s = std::clamp(glm::dot(p - a, b - a) / glm::dot(b - a, b - a), 0.0, 1.0);
        d = std::min(d, glm::length(p - (a + s * (b - a))));
    }
    return d;
}

double cos_incidence(const dvec3& d, const basic_triangle<double>& t) {
    const dvec3 n = t.area_vector();
    return std::fabs(glm::dot(d, n)) / (glm::length(d) * glm::length(n));
}

} // namespace

TEST_CASE("embree_mesh agrees with Epeck's closest hit except within float rounding of an edge",
          "[mesh][embree]") {
    // Error model (as for photon's float triangle test, test_cgal_oracle.cpp): Embree works in
    // float on coordinates up to s with unit roundoff eps = 2^-24, and errors in a triangle's
    // plane grow like 1 / cos(incidence). e = eps s / cos. Allowed: a hit/miss disagreement with
    // the exact nearest hit only where the point concerned (the exact one when Embree misses,
    // Embree's when the exact answer misses) is within 64 e of its triangle's boundary, and a hit
    // point within 64 e of the exact one (which may be on a neighbouring triangle at an edge).
    const embree_mesh m(test::bumpy_icosphere(2));
    REQUIRE(m.size() == 320);
    std::mt19937_64 rng(31);
    const double eps = 0x1p-24;
    const double inf = std::numeric_limits<double>::infinity();
    int hits = 0, disagreements = 0, excused = 0;
    double worst_point = 0.0;
    for (int i = 0; i < 2000; ++i) {
        const dvec3 o = 2.5 * test::random_direction<double>(rng);
        const dvec3 d = glm::normalize(1.4 * test::random_direction<double>(rng) - o);
        const K::Ray_3 er(exact(o), K::Vector_3(d.x, d.y, d.z));
        std::optional<K::Point_3> nearest;
        std::size_t nearest_tri = 0;
        for (std::size_t k = 0; k < m.triangles().size(); ++k) {
            const auto et = exact(m.triangles()[k]);
            if (!CGAL::do_intersect(er, et)) continue;
            const auto x = CGAL::intersection(er, et);
            const auto* p = x ? boost::get<K::Point_3>(&*x) : nullptr;
            if (p && (!nearest || CGAL::has_smaller_distance_to_point(er.source(), *p, *nearest))) {
                nearest = *p;
                nearest_tri = k;
            }
        }
        const auto ours = m.closest_hit(ray_t(o, d), 0.0, inf);
        const double s = 1.3 * 1.3 + 2.5; // bounds |origin| + the largest vertex coordinate, with room
        if (bool(ours) != bool(nearest)) {
            ++disagreements;
            // The point concerned, and its distance to the boundary of a triangle whose plane
            // holds it (to 64 e), in units of that triangle's e.
            const dvec3 p = ours ? ours->point : approx(*nearest);
            double best = inf;
            for (const auto& t : m.triangles()) {
                const double e = eps * s / cos_incidence(d, t);
                const dvec3 n = glm::normalize(t.area_vector());
                if (std::fabs(glm::dot(p - t.v0, n)) <= 64.0 * e)
                    best = std::min(best, edge_distance(p, t) / e);
            }
            if (best <= 64.0) ++excused;
            continue;
        }
        if (!ours) continue;
        ++hits;
        const double e = eps * s / cos_incidence(d, m.triangles()[nearest_tri]);
        worst_point = std::max(worst_point, glm::length(ours->point - approx(*nearest)) / e);
    }
    INFO(hits << " hits of 2000 rays; " << disagreements << " disagreements, " << excused
              << " of them within 64 e of an edge; worst hit point error " << worst_point
              << " e; seed 31");
    CHECK(disagreements == excused);
    CHECK(worst_point <= 64.0);
    CHECK(hits > 400); // both hits and misses are tested
    CHECK(hits < 1600);
}

TEST_CASE("scene<sphere, plane, embree_mesh> loads the mesh scene files and traces them",
          "[mesh][embree]") {
    using embree_scene = scene<sphere, plane, embree_mesh>;
    for (const char* name : {"glass-mesh-over-floor.txt", "airball-mesh.txt"}) {
        INFO(name);
        const auto d = read_scene_file<mesh_scene_grammar>(std::string(PHOTON_SCENES_DIR) + "/" + name);
        const auto s = make_scene<embree_scene>(d);
        const auto meshes = s.objects<embree_mesh>();
        REQUIRE(meshes.size() == 1);
        CHECK(meshes[0].size() == 1280);
        CHECK(meshes[0].report().closed);
        CHECK(meshes[0].warnings().empty());
        // The same caustic photons as the double mesh would store, up to float rounding: every
        // one is stored (no photon lost to a self-hit on the surface it leaves).
        tracer_options options;
        options.seed = 1;
        photon_tracer<embree_scene, spec_bundle> tracer(s, options);
        const auto r = tracer.shoot_caustic(1000);
        CHECK(r.stats.stored == 1000);
    }
}
