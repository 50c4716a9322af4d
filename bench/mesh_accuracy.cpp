// mesh-accuracy: what each mesh backend gives up, measured against CGAL's exact kernel (Epeck):
// photon's BVH in double (photon::mesh) and in float (triangle_mesh<float>), and Embree 3 through
// photon::embree_mesh (float; default and robust scene flags) where photon::embree is built. For
// each: ns per ray, the fraction of rays whose hit/miss differs from the exact answer, and the
// median and 99th percentile relative error of t where both hit. Two ray sets over
// libcgal-demo's elephant.off (or an icosphere when it is absent): the rays of mesh-bench, and
// grazing rays that meet the surface at 1e-6 to 1e-2 radians. Writes mesh.csv (for
// bench/plot_accuracy.py) and prints the table of docs/accuracy.md, "Meshes".
//   mesh-accuracy [--out DIR] [--quick] [MESH_FILE]
#include "mesh_bench_side.hpp"

#include <photon/mesh/mesh.hpp>
#include <photon/random/directions.hpp>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;

double thread_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

K::Point_3 exact(const photon::dvec3& p) { return {p.x, p.y, p.z}; }

/// The exact nearest hit's t (t > 0), or -1: every triangle in a leaf whose box the ray enters is
/// tested by Epeck (photon's traversal is conservative, so no triangle the ray meets is missed).
double exact_t(const photon::mesh& m, const photon::ray_t& ray) {
    const K::Ray_3 er(exact(ray.origin()), K::Vector_3(ray.direction().x, ray.direction().y,
                                                       ray.direction().z));
    std::optional<K::Point_3> nearest;
    const double inf = std::numeric_limits<double>::infinity();
    m.wide_tree().traverse(ray, 0.0, inf, [&](std::uint32_t first, std::uint32_t count, double t) {
        for (std::uint32_t i = first; i < first + count; ++i) {
            const auto& tri = m.triangles()[i];
            const K::Triangle_3 et(exact(tri.v0), exact(tri.v1), exact(tri.v2));
            if (!CGAL::do_intersect(er, et)) continue;
            const auto x = CGAL::intersection(er, et);
            if (!x) continue;
            K::Point_3 p;
            if (const auto* q = boost::get<K::Point_3>(&*x)) p = *q;
            else if (const auto* s = boost::get<K::Segment_3>(&*x)) // in the plane: its near end
                p = CGAL::has_smaller_distance_to_point(er.source(), s->source(), s->target())
                        ? s->source()
                        : s->target();
            else continue;
            if (p == er.source()) continue; // t = 0 is not a hit (t_min < t)
            if (!nearest || CGAL::has_smaller_distance_to_point(er.source(), p, *nearest))
                nearest = p;
        }
        return t; // no pruning: every leaf the ray enters
    });
    if (!nearest) return -1.0;
    const K::Vector_3 d = er.to_vector();
    return CGAL::to_double(((*nearest - er.source()) * d) / (d * d));
}

photon::aabb<double> grown_box(const photon::mesh& m) {
    photon::aabb<double> box = m.bounds();
    const photon::dvec3 grow = 0.5 * box.extent();
    box.lo -= grow;
    box.hi += grow;
    return box;
}

/// mesh-bench's rays: uniform origins in the box grown by half, half aimed at a random point of a
/// random triangle, half in a uniform direction.
std::vector<photon::ray_t> ordinary_rays(const photon::mesh& m, std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::uniform_int_distribution<std::size_t> pick(0, m.size() - 1);
    const auto box = grown_box(m);
    std::vector<photon::ray_t> rays;
    for (std::size_t i = 0; i < n; ++i) {
        const photon::dvec3 o = box.lo + photon::dvec3(u(rng), u(rng), u(rng)) * (box.hi - box.lo);
        photon::dvec3 d;
        if (i % 2 == 0) {
            const double z = 2.0 * u(rng) - 1.0, phi = 2.0 * std::numbers::pi * u(rng);
            const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
            d = {r * std::cos(phi), r * std::sin(phi), z};
        } else {
            const auto& t = m.triangles()[pick(rng)];
            double a = u(rng), b = u(rng);
            if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
            d = glm::normalize(t.v0 + a * (t.v1 - t.v0) + b * (t.v2 - t.v0) - o);
        }
        rays.emplace_back(o, d);
    }
    return rays;
}

/// Rays that meet a random point of a random triangle at a grazing angle (1e-6 .. 1e-2 rad, log
/// uniform), from 0.1 to 1 mesh size away, from either side: small errors across the plane
/// become large ones along it, and neighbours at an edge are close in t.
std::vector<photon::ray_t> grazing_rays(const photon::mesh& m, std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::uniform_int_distribution<std::size_t> pick(0, m.size() - 1);
    const double size = glm::length(m.bounds().extent());
    std::vector<photon::ray_t> rays;
    for (std::size_t i = 0; i < n; ++i) {
        const auto& t = m.triangles()[pick(rng)];
        double a = u(rng), b = u(rng);
        if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
        const photon::dvec3 target = t.v0 + a * (t.v1 - t.v0) + b * (t.v2 - t.v0);
        const photon::dvec3 normal = glm::normalize(t.area_vector());
        const photon::frame f = photon::frame::around(normal);
        const double phi = 2.0 * std::numbers::pi * u(rng);
        const double angle = std::pow(10.0, -6.0 + 4.0 * u(rng));
        const double side = u(rng) < 0.5 ? -1.0 : 1.0;
        const photon::dvec3 away = std::cos(angle) * (std::cos(phi) * f.t + std::sin(phi) * f.b) +
                                   side * std::sin(angle) * normal;
        const photon::dvec3 o = target + (0.1 + 0.9 * u(rng)) * size * away;
        rays.emplace_back(o, glm::normalize(target - o));
    }
    return rays;
}

struct row {
    std::string backend, rays;
    double ns_per_ray, wrong_hit_miss, median_t_error, p99_t_error;
};

template <class Cast>
row measure(const std::string& backend, const std::string& set, const std::vector<photon::ray_t>& rays,
            const std::vector<double>& exact, Cast&& cast) {
    std::vector<double> t;
    std::vector<double> passes;
    for (int k = 0; k < 3; ++k) {
        const double start = thread_seconds();
        cast(rays, t);
        passes.push_back(thread_seconds() - start);
    }
    std::sort(passes.begin(), passes.end());
    std::size_t wrong = 0;
    std::vector<double> errors;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        if ((t[i] >= 0.0) != (exact[i] >= 0.0)) ++wrong;
        else if (t[i] >= 0.0) errors.push_back(std::fabs(t[i] - exact[i]) / exact[i]);
    }
    std::sort(errors.begin(), errors.end());
    const auto at = [&](double q) {
        return errors.empty() ? 0.0 : errors[std::min(errors.size() - 1, std::size_t(q * double(errors.size())))];
    };
    return {backend, set, 1e9 * passes[1] / double(rays.size()), double(wrong) / double(rays.size()),
            at(0.5), at(0.99)};
}

template <class Mesh>
void cast_with(const Mesh& m, const std::vector<photon::ray_t>& rays, std::vector<double>& t) {
    using T = typename Mesh::scalar;
    t.resize(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const photon::basic_ray<T> r(photon::vec3<T>(rays[i].origin()), photon::vec3<T>(rays[i].direction()));
        const auto h = m.closest_hit(r, T(0), std::numeric_limits<T>::infinity());
        t[i] = h ? double(h->t) : -1.0;
    }
}

} // namespace

int main(int argc, char** argv) {
    std::filesystem::path out = "accuracy-results";
    std::filesystem::path file = std::filesystem::path(PHOTON_CGAL_MESHES_DIR) / "elephant.off";
    bool quick = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) out = argv[++i];
        else if (a == "--quick") quick = true;
        else if (!a.empty() && a[0] != '-') file = a;
        else {
            std::fprintf(stderr, "usage: mesh-accuracy [--out DIR] [--quick] [MESH_FILE]\n");
            return a == "--help" ? 0 : 2;
        }
    }
    std::filesystem::create_directories(out);
    photon::indexed_mesh<double> input;
    std::string name;
    if (std::filesystem::exists(file)) {
        input = photon::read_mesh_file(file);
        name = file.filename().string();
    } else {
        std::printf("(%s is absent: install libcgal-demo; using an icosphere of 5 subdivisions)\n",
                    file.string().c_str());
        input = photon::make_icosphere<double>(5);
        name = "icosphere 5";
    }
    const photon::mesh m(input);
    photon::indexed_mesh<float> input_f;
    for (const auto& v : input.vertices) input_f.vertices.push_back(photon::vec3<float>(v));
    input_f.triangles = input.triangles;
    const photon::triangle_mesh<float> m_f(input_f);
    const auto embree = bench::make_embree_side(m, false, false);
    const auto embree_robust = bench::make_embree_side(m, true, false);

    const std::size_t n = quick ? 20'000 : 200'000;
    std::vector<row> rows;
    for (const auto& [set, rays] : {std::pair{std::string("ordinary"), ordinary_rays(m, n, 42)},
                                    std::pair{std::string("grazing"), grazing_rays(m, n, 43)}}) {
        std::vector<double> exact;
        exact.reserve(rays.size());
        for (const auto& r : rays) exact.push_back(exact_t(m, r));
        rows.push_back(measure("photon BVH double (photon::mesh)", set, rays, exact,
                               [&](const auto& r, auto& t) { cast_with(m, r, t); }));
        rows.push_back(measure("photon BVH float (triangle_mesh<float>)", set, rays, exact,
                               [&](const auto& r, auto& t) { cast_with(m_f, r, t); }));
        for (const auto* side : {embree.get(), embree_robust.get()})
            if (side)
                rows.push_back(measure(side->name() + " (embree_mesh)", set, rays, exact,
                                       [&](const auto& r, auto& t) { side->cast(r, t); }));
        const auto hits = std::count_if(exact.begin(), exact.end(), [](double t) { return t >= 0.0; });
        std::printf("%s, %s rays: %zu, %.1f%% hit (exact, CGAL Epeck)\n", name.c_str(), set.c_str(),
                    rays.size(), 100.0 * double(hits) / double(rays.size()));
    }
    if (!embree) std::printf("(photon::embree is not built: no Embree rows)\n");
    std::ofstream csv(out / "mesh.csv");
    csv << "backend,rays,ns_per_ray,wrong_hit_miss,median_relative_t_error,p99_relative_t_error\n";
    std::printf("\n| backend | rays | ns per ray | hit/miss wrong | median relative error of t | "
                "99th percentile |\n|---|---|---:|---:|---:|---:|\n");
    for (const auto& r : rows) {
        csv << r.backend << ',' << r.rays << ',' << r.ns_per_ray << ',' << r.wrong_hit_miss << ','
            << r.median_t_error << ',' << r.p99_t_error << '\n';
        std::printf("| %s | %s | %.0f | %.2e | %.1e | %.1e |\n", r.backend.c_str(), r.rays.c_str(),
                    r.ns_per_ray, r.wrong_hit_miss, r.median_t_error, r.p99_t_error);
    }
    return 0;
}
