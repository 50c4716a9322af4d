// The photon-map renderer against closed forms:
// - the closed diffuse sphere (rendering-notes, "References"): every pixel of a camera inside sees
//   L = rho Phi / (4 pi^2 R^2 (1 - rho)); the direct term alone rho Phi / (4 pi^2 R^2) exactly;
// - a directly lit plane (nothing else in the scene, so no indirect light): I cos / d^2 rho / pi;
// - the same image bits on 1, 2 and 3 threads (cornell-glass: caustic, gathering, glass).
#include <photon/render/photon_map_renderer.hpp>
#include <photon/scene/build.hpp>
#include <photon/scene/parser.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>
#include <photon/stats/distributions.hpp>

#include "knn_bounds.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

using namespace photon;
using photon_test::closed_sphere;
using photon_test::diffuse_material;
using scene_t = photon_test::scene_t;

TEST_CASE("closed sphere: the direct term alone is rho Phi / (4 pi^2 R^2) at every pixel", "[render][closed-form]") {
    for (const double rho : {0.25, 0.5, 0.8}) {
        const scene_t s = closed_sphere(rho, 3.0, 32, 24);
        photon_map_options o;
        o.caustics = o.indirect = false;
        const render_options shared;
        const render_maps maps = build_render_maps(s, o, shared);
        const film f = photon_map_renderer(s, maps, o).render(*s.view(), shared);
        const double expected = rho * 3.0 / (4.0 * std::numbers::pi * std::numbers::pi);
        for (const dvec3& p : f.pixels())
            for (int c = 0; c < 3; ++c) REQUIRE(p[c] == Approx(expected).epsilon(1e-12));
    }
}

// The full estimate. The deposits of the closed diffuse sphere are independent and uniform on it:
// the first from the centre, every next one by a cosine-weighted ray from a point of the sphere,
// whose end is uniform over the sphere whatever the start (cos cos / (pi d^2) = 1 / (4 pi R^2)).
// Every deposit has power P = Phi / M (M photons emitted, the pass reports it; gray albedo: each
// bounce's weight rho / P_d is 1). The box estimate from the k nearest of the N deposits a map
// holds is (rho / pi) k P / (A U), U the area fraction of the k-th nearest's cap (a cap of chord
// radius r has area exactly pi r^2, Archimedes: no curvature bias), and U ~ Beta(k, N - k + 1)
// (knn_bounds.hpp). So its mean is L k / (k - 1) (E[1/U] = N / (k - 1)), its relative variance
// ~ 1 / (k - 2), and it lies in knn_estimate_interval with probability 1 - 2 alpha'.
// A pixel's indirect term is rho times the mean of its gather rays' estimates of L (rho = the
// gathered albedo), or the preview's one estimate at the hit over the ~rho N deposits of bounce
// >= 1, whose mean is the indirect radiance rho L itself; a mean lies between its
// terms' extremes, so by the union bound each pixel lies in rho x the interval with probability
// >= 1 - 2 alpha' terms. alpha' = 1e-3 / (2 pixels terms): the family-wise level is 1e-3 for each of
// the 12 configurations. k grows as sqrt(N) (Jensen's consistency rule): the interval shrinks
// with photons (printed). A preview that double-counts the direct light (the whole global map on
// top of the shadow rays: + rho L_d, 7 sigma at N = 1e4) is rejected by the next test.
namespace {

/// The interval every pixel of the closed sphere's image lies in (see above).
photon_test::interval pixel_interval(double rho, double phi, std::size_t n, std::size_t k, std::uint64_t emitted,
                                     std::size_t pixels, std::size_t terms, bool gathered) {
    const double area = 4.0 * std::numbers::pi; // R = 1
    const double l_direct = rho * phi / (4.0 * std::numbers::pi * std::numbers::pi);
    const double scale = rho / std::numbers::pi * double(k) * (phi / double(emitted)) / area;
    const double alpha = 1e-3 / (2.0 * double(pixels) * double(terms));
    const photon_test::interval e = photon_test::knn_estimate_interval(n, k, scale, alpha);
    const double albedo = gathered ? rho : 1.0; // the gathered estimates' f cos / pdf
    return {l_direct + albedo * e.lo, l_direct + albedo * e.hi};
}

} // namespace

TEST_CASE("closed sphere: every pixel within the estimate's exact law about the closed form", "[render][closed-form]") {
    const double phi = 2.0;
    for (const double rho : {0.25, 0.5, 0.8})
        for (const std::size_t n : {std::size_t(10'000), std::size_t(40'000)})
            for (const int gather : {0, 8}) {
                const std::size_t k = n == 10'000 ? 100 : 200;
                const scene_t s = closed_sphere(rho, phi, 32, 24);
                photon_map_options o;
                o.global_photons = n;
                o.caustic_photons = 0;
                o.k = k;
                o.max_radius = std::numeric_limits<double>::infinity();
                o.filter = filter_kind::box;
                o.gather_rays = gather;
                render_options shared;
                shared.samples_per_pixel = 1;
                shared.seed = 11;
                shared.threads = 2;
                INFO("rho " << rho << ", N " << n << ", k " << k << ", gather rays " << gather << ", seed 11");
                const render_maps maps = build_render_maps(s, o, shared);
                const film f = photon_map_renderer(s, maps, o).render(*s.view(), shared);
                const std::size_t used = gather == 0 ? maps.indirect.size() : maps.global.size();
                const photon_test::interval in = pixel_interval(rho, phi, used, k, maps.global_stats.emitted, f.size(),
                                                                gather == 0 ? 1 : std::size_t(gather), gather > 0);
                const double l_total = rho * phi / (4.0 * std::numbers::pi * std::numbers::pi * (1.0 - rho));
                double lo = 1e300, hi = -1e300;
                for (const dvec3& p : f.pixels()) {
                    lo = std::min(lo, p.x);
                    hi = std::max(hi, p.x);
                }
                INFO("closed form L " << l_total << "; interval [" << in.lo / l_total << ", " << in.hi / l_total
                                      << "] L; pixels in [" << lo / l_total << ", " << hi / l_total << "] L; mean "
                                      << f.mean().x / l_total << " L");
                CHECK(lo >= in.lo);
                CHECK(hi <= in.hi);
                CHECK((f.mean().x >= in.lo && f.mean().x <= in.hi));
            }
}

TEST_CASE("closed sphere: the bound rejects a preview that reads the direct photons twice", "[render][closed-form]") {
    const double rho = 0.25, phi = 2.0;
    const std::size_t n = 10'000, k = 100;
    const scene_t s = closed_sphere(rho, phi, 32, 24);
    photon_map_options o;
    o.global_photons = n;
    o.caustic_photons = 0;
    o.k = k;
    o.max_radius = std::numeric_limits<double>::infinity();
    o.filter = filter_kind::box;
    o.gather_rays = 0;
    render_options shared;
    shared.samples_per_pixel = 1;
    shared.seed = 11;
    INFO("rho 0.25, N 1e4, k 100, preview, seed 11");
    render_maps maps = build_render_maps(s, o, shared);
    maps.indirect = photon_map(maps.global.deposits()); // the mistake: direct photons kept
    const film f = photon_map_renderer(s, maps, o).render(*s.view(), shared);
    // The interval for the right map's size (the mistaken map holds more deposits: a narrower
    // estimate would only reject more).
    const std::size_t right = [&] {
        std::size_t c = 0;
        for (const deposit& d : maps.global.deposits()) c += !d.direct();
        return c;
    }();
    const photon_test::interval in = pixel_interval(rho, phi, right, k, maps.global_stats.emitted, f.size(), 1, false);
    std::size_t rejected = 0;
    for (const dvec3& p : f.pixels()) rejected += p.x < in.lo || p.x > in.hi;
    INFO(rejected << " of " << f.size() << " pixels outside the interval");
    CHECK(rejected > f.size() / 2);
}

TEST_CASE("a directly lit plane: I cos / d^2 rho / pi at every pixel", "[render][closed-form]") {
    scene_t s;
    const double rho = 0.6;
    const dvec3 light_at(4.0, 2.0, -3.0);
    const double phi = 5.0;
    s.add(plane::through({0, 0, 0}, {0, 1, 0}), s.add_material(diffuse_material("floor", dvec3(rho))), "floor", "plane");
    s.add_light({"lamp", light_at, dvec3(phi)});
    camera c;
    c.width = 32;
    c.height = 24;
    s.set_camera(c);
    photon_map_options o;
    o.global_photons = 10'000;
    o.gather_rays = 4;
    render_options shared;
    shared.samples_per_pixel = 16;
    shared.seed = 5;
    INFO("seed 5");
    const render_maps maps = build_render_maps(s, o, shared);
    const film f = photon_map_renderer(s, maps, o).render(c, shared);
    const auto closed_form = [&](const ray_t& r) {
        if (!(r.direction().y < 0.0)) return 0.0;
        const double t = -r.origin().y / r.direction().y;
        const dvec3 x = r.origin() + t * r.direction();
        const dvec3 to = light_at - x;
        const double d2 = glm::dot(to, to);
        return phi / (4.0 * std::numbers::pi) * (to.y / std::sqrt(d2)) / d2 * rho / std::numbers::pi;
    };
    int lit = 0;
    for (int j = 0; j < c.height; ++j)
        for (int i = 0; i < c.width; ++i) {
            double sum = 0, sum2 = 0, lo = 1e300, hi = -1e300;
            constexpr int g = 32;
            for (int a = 0; a < g; ++a)
                for (int b = 0; b < g; ++b) {
                    const double v = closed_form(c.pixel_ray(i, j, (a + 0.5) / g, (b + 0.5) / g));
                    sum += v;
                    sum2 += v * v;
                    lo = std::min(lo, v);
                    hi = std::max(hi, v);
                }
            const double mean = sum / (g * g);
            const double sd = std::sqrt(std::max(0.0, sum2 / (g * g) - mean * mean));
            const double tolerance = 5.0 * sd / 4.0 + (hi - lo) / (2.0 * g) + 1e-12 * hi;
            lit += mean > 0;
            INFO("pixel (" << i << ", " << j << "): reference " << mean << ", tolerance " << tolerance);
            REQUIRE(std::fabs(f.at_camera(i, j).x - mean) <= tolerance);
        }
    CHECK(lit > c.width * c.height / 4); // the floor fills a good part of the picture
}

TEST_CASE("cornell-glass: the same image bits for 1, 2 and 3 threads", "[render][threads]") {
    const auto description = read_scene_file(std::string(PHOTON_SCENES_DIR) + "/cornell-glass.txt");
    const auto s = make_scene<scene_t>(description);
    photon_map_options o;
    o.caustic_photons = 5'000;
    o.global_photons = 5'000;
    o.k = 30;
    o.gather_rays = 4;
    render_options shared;
    shared.width = 32;
    shared.height = 24;
    shared.samples_per_pixel = 2;
    shared.seed = 3;
    shared.threads = 1;
    INFO("seed 3");
    const render_maps maps1 = build_render_maps(s, o, shared);
    const film one = photon_map_renderer(s, maps1, o).render(*s.view(), shared);
    CHECK(one.mean().x > 0.0);
    for (unsigned t : {2u, 3u}) {
        shared.threads = t;
        const render_maps maps = build_render_maps(s, o, shared);
        CHECK(maps.caustic.deposits() == maps1.caustic.deposits());
        CHECK(maps.global.deposits() == maps1.global.deposits());
        CHECK(photon_map_renderer(s, maps, o).render(*s.view(), shared) == one);
    }
}
