// mesh-bench: BVH build time and closest-hit rays per second on meshes of ~1k to ~82k
// triangles, side by side with Embree 3 (where photon::embree is built: float, rtcIntersect1,
// interleaved with photon's passes in this process) and with the brute-force loop over every
// triangle on the small ones. One thread, photon in double precision, the same rays for all,
// timed in thread CPU time. Usage: mesh-bench [MESHES_DIR [MESH...]]
// (libcgal-demo's data/meshes; its meshes are skipped, with a note, when absent).
#include "mesh_bench_side.hpp"

#include <photon/mesh/mesh.hpp>

#include <algorithm>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace {

// CPU time of this thread, not wall time: the figures stay meaningful on a shared, loaded
// machine (where wall time also counts the time other processes had the core).
struct clock_type {
    using time_point = double;
    static double now() noexcept {
        timespec ts{};
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
        return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
    }
};

double seconds_since(double start) { return clock_type::now() - start; }

// Half the rays aimed at a random point of a random triangle, half in a uniform direction, all
// from uniform points of the mesh's box grown by half its size on each side (as in the tests).
std::vector<photon::ray_t> make_rays(const photon::mesh& m, std::size_t count, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::uniform_int_distribution<std::size_t> pick(0, m.size() - 1);
    photon::aabb<double> box = m.bounds();
    const photon::dvec3 grow = 0.5 * box.extent();
    box.lo -= grow;
    box.hi += grow;
    std::vector<photon::ray_t> rays;
    rays.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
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

template <class Query>
double rays_per_second(const std::vector<photon::ray_t>& rays, Query&& query, std::size_t& hits) {
    hits = 0;
    const auto start = clock_type::now();
    for (const auto& r : rays) hits += bool(query(r));
    return double(rays.size()) / seconds_since(start);
}

// photon's BVH over a batch, in the form the other side answers (t, or -1 for a miss), through
// the `shape` interface the tracer calls (the surface hit: t, point, normal).
void cast_photon(const photon::mesh& m, const std::vector<photon::ray_t>& rays, std::vector<double>& t) {
    t.resize(rays.size());
    const double inf = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const auto h = m.intersect(rays[i], 0.0, inf);
        t[i] = h ? h->t : -1.0;
    }
}

template <class Cast>
double timed(Cast&& cast) {
    const auto start = clock_type::now();
    cast();
    return seconds_since(start);
}

void run(const std::string& name, const photon::indexed_mesh<double>& input) {
    // Build: the median of 5 (includes the degenerate-face check, closedness and the BVH).
    std::vector<double> builds;
    photon::mesh m;
    for (int k = 0; k < 5; ++k) {
        const auto start = clock_type::now();
        m = photon::mesh(input);
        builds.push_back(seconds_since(start));
    }
    std::sort(builds.begin(), builds.end());
    const auto rays = make_rays(m, 1'000'000, 42);
    const double inf = std::numeric_limits<double>::infinity();

    // photon and the other side (Embree) interleaved, 3 passes each over all rays: the load of
    // the shared machine falls on both alike; the median pass counts.
    const auto other = bench::make_embree_side(m);
    std::vector<double> t_photon, t_other, photon_s, other_s;
    for (int pass = 0; pass < 3; ++pass) {
        photon_s.push_back(timed([&] { cast_photon(m, rays, t_photon); }));
        if (other) other_s.push_back(timed([&] { other->cast(rays, t_other); }));
    }
    std::sort(photon_s.begin(), photon_s.end());
    std::sort(other_s.begin(), other_s.end());
    const double bvh = double(rays.size()) / photon_s[1];
    const std::size_t hits = static_cast<std::size_t>(
        std::count_if(t_photon.begin(), t_photon.end(), [](double t) { return t >= 0.0; }));
    char side[96] = "- | - | - | -";
    if (other) {
        // Agreement: rays both hit or both miss, and the median relative difference of t.
        std::size_t agree = 0;
        std::vector<double> dt;
        for (std::size_t i = 0; i < rays.size(); ++i) {
            agree += (t_photon[i] >= 0.0) == (t_other[i] >= 0.0);
            if (t_photon[i] >= 0.0 && t_other[i] >= 0.0)
                dt.push_back(std::fabs(t_other[i] - t_photon[i]) / t_photon[i]);
        }
        std::sort(dt.begin(), dt.end());
        const double rate = double(rays.size()) / other_s[1];
        std::snprintf(side, sizeof side, "%.3g | %.2f | %.4f%% | %.1e", rate, bvh / rate,
                      100.0 * double(agree) / double(rays.size()), dt.empty() ? 0.0 : dt[dt.size() / 2]);
    }
    char brute[64] = "-";
    if (m.size() <= 6000) {
        // Fewer rays: the loop costs ~10-20 ns per triangle. The hit counts of both over these
        // rays are compared (and printed), which also keeps the compiler from dropping the loop.
        const std::vector<photon::ray_t> few(rays.begin(), rays.begin() + 20'000);
        std::size_t brute_hits = 0, bvh_hits = 0;
        const double rate = rays_per_second(
            few, [&](const photon::ray_t& r) { return m.closest_hit_brute_force(r, 0.0, inf); },
            brute_hits);
        (void)rays_per_second(
            few, [&](const photon::ray_t& r) { return m.closest_hit(r, 0.0, inf); }, bvh_hits);
        std::snprintf(brute, sizeof brute, "%.3g (x%.0f)%s", rate, bvh / rate,
                      brute_hits == bvh_hits ? "" : " HIT COUNTS DIFFER");
    }
    std::printf("| %-14s | %7zu | %5d | %8.2f | %10.3g | %5.1f%% | %s | %-16s |\n", name.c_str(), m.size(),
                m.tree().depth(), builds[2] * 1e3, bvh, 100.0 * double(hits) / double(rays.size()), side,
                brute);
    std::fflush(stdout);
}

} // namespace

int main(int argc, char** argv) {
    const std::filesystem::path dir = argc > 1 ? argv[1] : PHOTON_CGAL_MESHES_DIR;
    // The arguments before the work: a folder that is not there is a bad argument (exit 2), not a
    // run with no meshes.
    if (std::error_code ec; !std::filesystem::is_directory(dir, ec)) {
        std::fprintf(stderr, "mesh-bench: DIR: '%s' is not a folder (usage: mesh-bench [DIR [MESH...]])\n",
                     dir.string().c_str());
        return 2;
    }
    // mesh-bench [DIR [MESH...]]: the named meshes of DIR only (e.g. elephant.off bunny00.off).
    std::vector<std::string> only(argv + std::min(argc, 2), argv + argc);
    std::printf("| mesh | triangles | depth | build ms | BVH rays/s | hits | Embree rays/s | BVH / Embree | "
                "same hit/miss | median t difference | brute force rays/s (BVH speed-up) |\n");
    std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
    const auto generated = [](int s) { return photon::make_icosphere<double>(s); };
    if (only.empty()) run("icosphere 3", generated(3));
    const std::vector<std::string> files = only.empty() ? std::vector<std::string>{"elephant.off", "pig.stl", "bunny00.off"} : only;
    for (const auto& file : files) {
        if (!std::filesystem::exists(dir / file)) {
            std::printf("| %-14s | (absent: install libcgal-demo, or pass its data/meshes) |\n", file.c_str());
            continue;
        }
        run(file, photon::read_mesh_file(dir / file));
    }
    if (!only.empty()) return 0;
    run("icosphere 5", generated(5));
    run("icosphere 6", generated(6));
    return 0;
}
