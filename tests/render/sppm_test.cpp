// SPPM (render/sppm.hpp) against closed forms and its determinism contract:
// - the closed diffuse sphere (R = 1, albedo rho, a light of power Phi at its centre): every pixel
//   sees L = rho Phi / (4 pi^2 R^2 (1 - rho)); with alpha = 1 (the radius kept) the estimate's
//   exact law is known (below), and every pixel must lie in its interval;
// - the same image bits for 1, 2, 3 threads and batch sizes 7, 1000, 4096 (cornell-glass: glass,
//   caustics, specular camera paths), and a different seed gives a different image;
// - the caustic seen in the mirror (scenes/mirror-caustic-zoom.txt): the spread of a pixel region
//   across seeds falls with iterations and its mean meets a long run's from another seed.
#include <photon/render/sppm.hpp>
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
#include <utility>
#include <vector>

using namespace photon;
using photon_test::closed_sphere;
using photon_test::normal_quantile;
using scene_t = photon_test::scene_t;

// The law with alpha = 1 (r fixed, N' = N + M, tau = the sum of the Phi's). On the pure Lambert
// sphere every BSDF sample has weight rho / P_d = 1, so every photon hit carries Phi and each splat
// is f Phi = rho Phi / pi exactly. A photon hits the sphere at bounce 0, then at bounce k >= 1 with
// probability rho^k (Russian roulette): K hits at bounce >= 1, P(K >= k) = rho^k, E K = rho / (1 -
// rho), Var K = rho / (1 - rho)^2; each hit is uniform on the sphere independently of the others
// (a cosine-weighted chord from a sphere point ends uniformly on it). The cap within distance r of
// a visible point has area pi r^2 exactly (2 pi R h with r^2 = 2 R h), a fraction a = r^2 / 4 of
// the sphere, so a photon's splats into one pixel are X ~ Bin(K, a): E X = a E K, Var X = a (1 -
// a) E K + a^2 Var K. Over I iterations of P photons, M_tot is a sum of I P independent X's and
//   L_pixel = rho Phi / (4 pi^2) (exact: shadow rays) + (rho Phi / pi) M_tot / (I P pi r^2),
// whose mean is L and whose sd is (rho Phi / pi) sqrt(I P Var X) / (I P pi r^2). Bound: |L_pixel
// - L| < z sd with z for a two-sided family-wise level of 1e-3 over the 192 pixels (Bonferroni,
// normal approximation: E M_tot is about 2250, so skew is small). It rejects any normalisation
// error above 5 z sd / L (checked: the interval is under 6% of L): e.g. the P pi r^2 of a wrong
// area, direct light counted twice by splatting bounce 0 (+L rho / ... = 100% at rho = 0.5).
TEST_CASE("closed sphere: SPPM with a fixed radius within the estimate's exact law about L", "[render][sppm][closed-form]") {
    const double rho = 0.5, phi = 3.0;
    const scene_t s = closed_sphere(rho, phi, 16, 12);
    sppm_options o;
    o.iterations = 4;
    o.photons_per_iteration = 100'000;
    o.initial_radius = 0.15;
    o.alpha = 1.0;
    render_options shared;
    shared.seed = 11;
    INFO("seed 11, rho 0.5, Phi 3, r 0.15, 4 x 100000 photons");
    sppm_renderer r(s, *s.view(), o, shared);
    for (int i = 0; i < o.iterations; ++i) r.iterate();
    const film img = r.image();

    const double l = rho * phi / (4.0 * std::numbers::pi * std::numbers::pi * (1.0 - rho));
    const double a = o.initial_radius * o.initial_radius / 4.0;
    const double ek = rho / (1.0 - rho), vk = rho / ((1.0 - rho) * (1.0 - rho));
    const double var_x = a * (1.0 - a) * ek + a * a * vk;
    const double n = double(o.iterations) * double(o.photons_per_iteration);
    const double sd = rho * phi / std::numbers::pi * std::sqrt(n * var_x) / (n * std::numbers::pi * a * 4.0);
    const double z = normal_quantile(1e-3 / double(img.size()));
    INFO("L " << l << ", sd " << sd << " (" << sd / l * 100 << "%), z " << z);
    REQUIRE(z * sd < 0.06 * l); // the test's power: a 6% error is rejected
    double worst = 0.0;
    for (const dvec3& p : img.pixels()) {
        worst = std::max(worst, std::fabs(p.x - l) / sd);
        CHECK(std::fabs(p.x - l) < z * sd);
        CHECK(p.x == p.y);
    }
    INFO("worst pixel " << worst << " sd");
    CHECK(worst < z);
}

// The same sphere with the shrinking radius (alpha = 2/3). Every pixel's radius falls (N' / (N + M) < 1
// whenever M > 0). The density there is uniform, so the area correction r'^2 / r^2 keeps tau
// unbiased (Hachisuka and Jensen 2009, eq. 9-11, exact for a uniform density) and the film mean
// estimates L. Its spread: a pixel's estimate is that of about N photons of equal power (its kept
// count), relative sd about 1 / sqrt(N) (Poisson); the film mean's sd is at most a pixel's (pixels
// are positively correlated: they share photons). Bound: |mean - L| < 4.5 L / sqrt(N_min) (4.5 sd,
// two-sided 7e-6, a margin for the Poisson heuristic). Rejects a wrong tau update (tau + Phi without
// the r'^2 / r^2 factor overestimates by (r_0 / r)^2, here > 2).
TEST_CASE("closed sphere: the progressive radius (alpha 2/3) shrinks and the film mean stays on L", "[render][sppm][closed-form]") {
    const double rho = 0.5, phi = 3.0;
    const scene_t s = closed_sphere(rho, phi, 16, 12);
    sppm_options o;
    o.photons_per_iteration = 20'000;
    o.initial_radius = 0.3;
    render_options shared;
    shared.seed = 5;
    INFO("seed 5, 16 x 20000 photons, r0 0.3");
    sppm_renderer r(s, *s.view(), o, shared);
    const double l = rho * phi / (4.0 * std::numbers::pi * std::numbers::pi * (1.0 - rho));
    for (int i = 0; i < 16; ++i) r.iterate();
    double n_min = 1e300, r_max = 0.0;
    for (std::size_t p = 0; p < r.radii().size(); ++p) {
        CHECK(r.radii()[p] < o.initial_radius);
        n_min = std::min(n_min, r.counts()[p]);
        r_max = std::max(r_max, r.radii()[p]);
    }
    const double bound = 4.5 * l / std::sqrt(n_min);
    INFO("L " << l << ", film mean " << r.image().mean().x << ", N_min " << n_min << ", bound " << bound
              << ", largest radius " << r_max);
    CHECK(std::pow(o.initial_radius / r_max, 2) > 2.0); // the companion's error would be > 100%
    CHECK(std::fabs(r.image().mean().x - l) < bound);
}

TEST_CASE("cornell-glass: SPPM gives the same bits for 1, 2, 3 threads and any batch size", "[render][sppm][threads]") {
    const auto description = read_scene_file(std::string(PHOTON_SCENES_DIR) + "/cornell-glass.txt");
    const auto s = make_scene<scene_t>(description);
    sppm_options o;
    o.photons_per_iteration = 10'000;
    o.initial_radius = 0.3;
    render_options shared;
    shared.width = 24;
    shared.height = 18;
    shared.seed = 3;
    INFO("seed 3, 3 iterations of 10000 photons");
    const auto run = [&](unsigned threads, std::size_t batch, std::uint64_t seed) {
        render_options sh = shared;
        sh.threads = threads;
        sh.seed = seed;
        sppm_options op = o;
        op.batch_size = batch;
        sppm_renderer r(s, *s.view(), op, sh);
        for (int i = 0; i < 3; ++i) r.iterate();
        return r.image();
    };
    const film one = run(1, 4096, 3);
    CHECK(one.mean().x > 0.0);
    for (const unsigned t : {1u, 2u, 3u})
        for (const std::size_t b : {std::size_t(7), std::size_t(1000), std::size_t(4096)}) {
            INFO(t << " threads, batch " << b);
            CHECK(run(t, b, 3) == one);
        }
    CHECK_FALSE(run(2, 1000, 4) == one); // the comparison can fail: another seed differs
}

// The caustic seen in the mirror (scenes/mirror-caustic-zoom.txt: mirror-caustic framed on the
// mirror ball, 64 x 48): the region of photon_test::mirror_caustic_region, the pixels whose five
// rays all reflect onto the floor within 0.8 of the point under the glass ball (the caustic's oval
// is ~0.65 in half-width, plus r0 = 0.15). No unbiased method here sees it (light tracing cannot
// connect through a mirror; the photon map reads its caustic map only at a camera ray's first
// diffuse hit), so the reference is a long SPPM run from a seed of its own. The region's mean over
// S = 20 seeds, taken as normal (a mean over 39 pixels and thousands of splats):
// 1. the spread across seeds falls: seeds 1..20 after 1 iteration against seeds 21..40 after 64
//    (independent of them): s_1^2 / s_64^2 > the F(19, 19) upper 1e-3 quantile (4.47), one-sided
//    level 1e-3. Rejects an estimator whose noise does not fall with iterations (sppm-bench: the
//    region's sd falls ~3x from 1 to 64 iterations, slower than 1 / sqrt(I): its photon noise is
//    that of I^-2/3).
// 2. the mean meets the reference (seed 1000, 256 iterations): |mean_64 - ref| / (s_64 sqrt(1 / S
//    + 1)) < the two-sided 1e-3 quantile of Student's t(19) (3.88). The reference's variance is
//    taken as a 64-iteration run's (an upper bound: it falls with iterations), so the level is at
//    most 1e-3. Family-wise 2e-3 (Bonferroni). It asserts that the region's radius bias at 64
//    iterations is inside that bound (sppm-bench measures it: within 1.1% of the value from
//    23 iterations on, docs/rendering.md); it rejects a region value that depends on the iteration count
//    or on the seed by more than the bound, checked to be under 20% of the reference (a tau update
//    without r'^2 / r^2 would be (r_0 / r_64)^2 ~ 3.6 times too bright).
TEST_CASE("mirror-caustic: the caustic seen in the mirror converges across seeds to a long run", "[render][sppm][convergence]") {
    const auto s = make_scene<scene_t>(read_scene_file(std::string(PHOTON_SCENES_DIR) + "/mirror-caustic-zoom.txt"));
    sppm_options o;
    o.photons_per_iteration = 5'000;
    o.initial_radius = 0.15;
    render_options shared;
    shared.width = 64;
    shared.height = 48;
    shared.threads = 2;
    const std::vector<std::size_t> region =
        photon_test::mirror_caustic_region(s, film_camera(*s.view(), shared), {-0.6, -1.4, -3.0}, 0.8);
    REQUIRE(region.size() >= 20);
    const auto region_mean = [&](std::uint64_t seed, int iterations) {
        render_options sh = shared;
        sh.seed = seed;
        sppm_renderer r(s, *s.view(), o, sh);
        for (int i = 0; i < iterations; ++i) r.iterate();
        const film f = r.image();
        double sum = 0.0;
        for (const std::size_t p : region) sum += mean(f.pixels()[p]);
        return sum / double(region.size());
    };
    constexpr int seeds = 20;
    const auto mean_sd = [&](std::uint64_t first_seed, int iterations) {
        double m = 0.0, v = 0.0;
        std::vector<double> x;
        for (int k = 0; k < seeds; ++k) x.push_back(region_mean(first_seed + std::uint64_t(k), iterations));
        for (const double y : x) m += y / seeds;
        for (const double y : x) v += (y - m) * (y - m) / (seeds - 1);
        return std::pair{m, std::sqrt(v)};
    };
    const double dof = seeds - 1;
    const double f_crit = photon_test::upper_quantile([&](double f) { return photon_test::f_survival(f, dof, dof); }, 1e-3);
    const double t_crit = photon_test::upper_quantile([&](double t) { return photon_test::t_two_sided(t, dof); }, 1e-3);
    const auto [m1, s1] = mean_sd(1, 1);
    const auto [m64, s64] = mean_sd(21, 64);
    const double ref = region_mean(1000, 256);
    const double bound = t_crit * s64 * std::sqrt(1.0 / seeds + 1.0);
    INFO("region " << region.size() << " pixels, 5000 photons an iteration, r0 0.15; seeds 1..20 at 1 iteration: mean " << m1
                   << ", sd " << s1 << "; seeds 21..40 at 64: mean " << m64 << ", sd " << s64 << "; reference (seed 1000, 256) "
                   << ref);
    INFO("F = " << (s1 * s1) / (s64 * s64) << " > " << f_crit << "; |gap| " << std::fabs(m64 - ref) << " < bound " << bound
                << " (t " << t_crit << ", " << 100.0 * bound / ref << "% of the reference)");
    CHECK((s1 * s1) / (s64 * s64) > f_crit);
    CHECK(std::fabs(m64 - ref) < bound);
    CHECK(bound < 0.2 * ref); // the power: a 20% error is rejected
}
