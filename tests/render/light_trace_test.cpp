// Light tracing (render/light_tracer.hpp) against closed forms, with bounds from the run's own
// standard errors (no tuned thresholds):
// - the closed diffuse sphere (rendering-notes, "References"): every pixel of a camera inside sees
//   L = rho Phi / (4 pi^2 R^2 (1 - rho)), for rho = 0.25, 0.5, 0.8, at N and 4N photons;
// - a directly lit plane (nothing else: no indirect light): I cos / d^2 rho / pi, averaged over
//   each pixel's square;
// - the same image bits for 1, 2 and 3 threads; the coverage mask.
// Each pixel's estimate is a mean of N iid units (photon index i of every light), so by the CLT
// (L_hat - L) / SE is standard normal; a pixel is rejected beyond z_pixel, the two-sided Sidak
// level that makes the chance of any false rejection over the film 1e-3. The whole image's mean
// is tested at z = 3.29 (two-sided 1e-3) with the SE of the units' whole-image sums. What they
// reject: a measurement equation off by a constant of 5% (the image-mean test, shown below), a
// missing cos^3 or |x - E|^2 factor (the closed sphere's pixels then vary across the film by far
// more than their SE: the per-pixel test), double counting a vertex.
#include <photon/render/light_tracer.hpp>
#include <photon/scene/build.hpp>
#include <photon/scene/parser.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>
#include <photon/stats/distributions.hpp>

#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>

using namespace photon;
using photon_test::closed_sphere;
using photon_test::diffuse_material;
using photon_test::normal_quantile;
using scene_t = photon_test::scene_t;

namespace {

constexpr double family_alpha = 1e-3;

} // namespace

TEST_CASE("light tracing: the closed sphere within the run's own standard error, shrinking with photons",
          "[render][light-trace][closed-form]") {
    for (const double rho : {0.25, 0.5, 0.8}) {
        const double phi = 3.0;
        const scene_t s = closed_sphere(rho, phi, 16, 12);
        const double expected = rho * phi / (4.0 * std::numbers::pi * std::numbers::pi * (1.0 - rho));
        double previous_error = 0.0;
        for (const std::uint64_t photons : {100'000u, 400'000u}) {
            render_options shared;
            shared.seed = 11;
            light_trace_options o;
            o.photons = photons;
            const light_trace_result r = light_trace(s, *s.view(), shared, o);
            const double z_pixel = normal_quantile(stats::sidak_alpha(family_alpha, r.image.size()));
            INFO("seed 11, rho " << rho << ", photons " << photons << ", L " << expected << ", z_pixel " << z_pixel);
            double worst = 0.0, mean_se = 0.0;
            for (std::size_t p = 0; p < r.image.size(); ++p) {
                const double se = r.standard_error.pixels()[p].x;
                REQUIRE(se > 0.0); // every pixel got splats
                const double z = std::fabs(r.image.pixels()[p].x - expected) / se;
                worst = std::max(worst, z);
                mean_se += se / double(r.image.size());
                // Gray: the three channels are the same numbers.
                REQUIRE(r.image.pixels()[p].y == r.image.pixels()[p].x);
            }
            INFO("worst pixel " << worst << " sigma; mean relative SE " << mean_se / expected);
            CHECK(worst <= z_pixel);
            const double z_mean = std::fabs(r.image_mean.x - expected) / r.image_mean_error.x;
            INFO("image mean " << r.image_mean.x << " +- " << r.image_mean_error.x << " (" << z_mean << " sigma)");
            CHECK(z_mean <= normal_quantile(family_alpha));
            // The companion: a 5% error in the measurement equation's constant is rejected by the
            // same image-mean test (at 4N = 4e5 its SE is ~0.3% of L).
            if (photons == 400'000u)
                CHECK(std::fabs(r.image_mean.x - 1.05 * expected) / r.image_mean_error.x > normal_quantile(family_alpha));
            // The bound shrinks as 1/sqrt(N): 4x the photons, half the SE (its own spread is ~1%).
            if (previous_error > 0.0) CHECK(r.image_mean_error.x / previous_error == Approx(0.5).epsilon(0.1));
            previous_error = r.image_mean_error.x;
        }
    }
}

TEST_CASE("light tracing: a directly lit plane gives I cos / d^2 rho / pi over each pixel's square",
          "[render][light-trace][closed-form]") {
    scene_t s;
    const double rho = 0.6;
    const dvec3 light_at(4.0, 2.0, -3.0);
    const double phi = 5.0;
    s.add(plane::through({0, 0, 0}, {0, 1, 0}), s.add_material(diffuse_material("floor", dvec3(rho))), "floor", "plane");
    s.add_light({"lamp", light_at, dvec3(phi)});
    camera c; // the airball camera: eye (4, 3, 6) over 8 x 6
    c.width = 16;
    c.height = 12;
    s.set_camera(c);
    render_options shared;
    shared.seed = 5;
    light_trace_options o;
    o.photons = 100'000;
    const light_trace_result r = light_trace(s, c, shared, o);
    const double z_pixel = normal_quantile(stats::sidak_alpha(family_alpha, r.image.size()));
    INFO("seed 5, photons 1e5, z_pixel " << z_pixel);
    const auto closed_form = [&](const ray_t& ray) {
        if (!(ray.direction().y < 0.0)) return 0.0;
        const double t = -ray.origin().y / ray.direction().y;
        const dvec3 x = ray.origin() + t * ray.direction();
        const dvec3 to = light_at - x;
        const double d2 = glm::dot(to, to);
        return phi / (4.0 * std::numbers::pi) * (to.y / std::sqrt(d2)) / d2 * rho / std::numbers::pi;
    };
    int lit = 0;
    double worst = 0.0;
    for (int j = 0; j < c.height; ++j)
        for (int i = 0; i < c.width; ++i) {
            // The pixel's mean by a 64 x 64 midpoint rule; its error is below half the range of
            // the integrand over one cell, bounded by (hi - lo) / 64 over the pixel.
            double sum = 0, lo = 1e300, hi = -1e300;
            constexpr int g = 64;
            for (int a = 0; a < g; ++a)
                for (int b = 0; b < g; ++b) {
                    const double v = closed_form(c.pixel_ray(i, j, (a + 0.5) / g, (b + 0.5) / g));
                    sum += v;
                    lo = std::min(lo, v);
                    hi = std::max(hi, v);
                }
            const double reference = sum / (g * g);
            const double quadrature = (hi - lo) / g;
            const double got = r.image.at_camera(i, j).x, se = r.standard_error.at_camera(i, j).x;
            lit += reference > 0;
            INFO("pixel (" << i << ", " << j << "): reference " << reference << ", got " << got << " +- " << se);
            if (se > 0.0) worst = std::max(worst, (std::fabs(got - reference) - quadrature) / se);
            // A pixel with no splats must be one that sees no lit floor at all (sky).
            if (se == 0.0) REQUIRE(hi == 0.0);
            CHECK(std::fabs(got - reference) <= z_pixel * se + quadrature);
        }
    INFO("worst pixel " << worst << " sigma");
    CHECK(lit > c.width * c.height / 4);
}

TEST_CASE("light tracing: the same image bits for 1, 2 and 3 threads", "[render][light-trace][threads]") {
    const auto description = read_scene_file(std::string(PHOTON_SCENES_DIR) + "/cornell-glass.txt");
    const auto s = make_scene<scene_t>(description);
    render_options shared;
    shared.width = 32;
    shared.height = 24;
    shared.seed = 3;
    INFO("seed 3");
    light_trace_options o;
    o.photons = 20'000;
    o.block = 1'000; // 20 blocks: several rounds of merging on 2 and 3 threads
    shared.threads = 1;
    const light_trace_result one = light_trace(s, *s.view(), shared, o);
    CHECK(one.image.mean().x > 0.0);
    for (const unsigned t : {2u, 3u}) {
        shared.threads = t;
        const light_trace_result many = light_trace(s, *s.view(), shared, o);
        INFO(t << " threads");
        CHECK(many.image == one.image);
        CHECK(many.standard_error == one.standard_error);
    }
}

TEST_CASE("light tracing: the coverage mask leaves out what the glass ball covers", "[render][light-trace]") {
    const scene_t sphere_room = closed_sphere(0.5, 1.0, 16, 12);
    const auto all = light_trace_coverage(sphere_room, *sphere_room.view(), render_options{});
    CHECK(std::count(all.begin(), all.end(), 1) == std::ptrdiff_t(all.size()));

    const auto description = read_scene_file(std::string(PHOTON_SCENES_DIR) + "/cornell-glass.txt");
    const auto s = make_scene<scene_t>(description);
    render_options shared;
    shared.width = 64;
    shared.height = 48;
    const auto mask = light_trace_coverage(s, *s.view(), shared);
    // The glass ball (centre (3.2, 2.6, -5), radius 1) projects to a disk about the point where
    // its centre projects: that pixel is uncovered, a corner of the film (a wall) is covered.
    const camera view = film_camera(*s.view(), shared);
    const image_point centre = *view.project({3.2, 2.6, -5.0});
    const int column = int(std::floor(centre.column + 0.5)), row = int(std::floor(centre.row + 0.5));
    CHECK(mask[std::size_t(row * view.width + column)] == 0);
    CHECK(mask[0] == 1);
    const auto uncovered = std::count(mask.begin(), mask.end(), 0);
    // The ball's disk: radius ~ f R / depth in pixels; at least a few dozen pixels, well under half.
    CHECK(uncovered > 20);
    CHECK(uncovered < std::ptrdiff_t(mask.size() / 4));
}
