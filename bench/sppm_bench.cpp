// sppm-bench: SPPM's convergence and threading, measured (render/sppm.hpp; docs/rendering.md, "SPPM").
//
// Theory used. The SPPM pixel after I iterations is exactly the mean of I density estimates, one an
// iteration with that iteration's radius: tau_{i+1} / r_{i+1}^2 = tau_i / r_i^2 + Phi_i / r_i^2
// (the update of Hachisuka and Jensen 2009, eq. 9-11, as sppm.hpp writes it) telescopes to
//   L_I = Ld / I + (1 / I) sum_i Phi_i / (P pi r_i^2).
// That is the estimator Knaus and Zwicker 2011 analyse (sec. 4): each pixel's r^2 shrinks by
// (N + alpha M) / (N + M), in expectation their r_{i+1}^2 = r_i^2 (i + alpha) / (i + 1), r_i^2 ~
// i^(alpha - 1). A density estimate of radius r has variance ~ 1 / r^2 and, where the radiance is
// smooth, bias ~ r^2, so
//   photon variance  V(I) ~ (1 / I^2) sum_i 1 / r_i^2  -> I^-alpha,
//   bias             b(I) ~ (1 / I)   sum_i r_i^2      -> I^(alpha - 1)  (b^2 -> I^-(2 - 2 alpha)),
//   camera-side noise (the jitter, the shadow rays' Ld): ~ 1 / I,
// MSE -> I^-2/3 at alpha = 2/3 (RMSE slope -1/3) only as I grows: the sums' local slopes approach
// their limits slowly (KZ's radii: the variance's -0.86 at I = 1, -0.72 at 8, -0.68 at 32; the
// bias's -0.13, -0.25, -0.30). The program prints those predicted local slopes from the runs' own
// radii, and picks the asymptotic fit range by them (both within 10% of their limits), not by the
// RMSE slope it fits.
//
// 1. the closed diffuse sphere (analytic L, a uniform density: no bias, no camera-side noise): the
//    RMSE against L over --seeds independent seeds: the variance law alone;
// 2. mirror-caustic, 96 x 72, r0 0.15: two references of --reference iterations (seeds 1000 and 1001,
//    independent of the runs' 1..S); a quarter of their mean squared difference estimates the
//    variance of their mean, vref. At each checkpoint I, over the S runs: E = mean (x - ref)^2 (what the last
//    session fitted), V = the mean across-seed variance (unbiased), D = mean (m - ref)^2 - V / S -
//    vref (the squared bias relative to the reference's, b_I - b_R: the reference shares SPPM's
//    bias), and E - vref = V + D. Slopes of their square roots by least squares on log-log, with a
//    jackknife standard error over the seeds (the checkpoints of one run are correlated: the OLS
//    residual error would understate it). The reference's own randomness is not in that error.
//    Then V split as a / I (camera side) + b var(I) (photons), and the first measurement's
//    region (5 pixels, centre rays) on these runs;
// 3. the caustic seen in the mirror ball (photon_test::mirror_caustic_region) on
//    scenes/mirror-caustic-zoom.txt (the same room framed on the ball), 64 x 48, its own runs and
//    references: the region's mean, across-seed sd and the mean's standard error, against the
//    references; the gap's predicted shape g(I) - g(R), g = the region's mean (1 / I) sum_i r_i^2;
// 4. threads: the same render on 1 and 2 threads, interleaved, and the image bits compared.
// Usage: sppm-bench [--reference N] [--iterations N] [--seeds S] [--photons P]
//        (defaults 2048, 256, 8, 20000). About 14,000 iterations in all: ~4 CPU minutes.
#include "../tests/render/support.hpp"
#include "bench_support.hpp"

#include <photon/render/sppm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

namespace {

using photon::dvec3;

/// Checkpoints 1, 2, 3, 4, 6, 8, 11, 16, ... (powers of sqrt 2, rounded) up to `last`.
std::vector<int> checkpoints(int last) {
    std::vector<int> c;
    for (int k = 0;; ++k) {
        const int i = int(std::lround(std::pow(2.0, 0.5 * k)));
        if (i > last) break;
        if (c.empty() || i != c.back()) c.push_back(i);
    }
    if (c.back() != last) c.push_back(last);
    return c;
}

/// Least-squares slope of log y on log x over the points with x in [lo, hi] (y > 0 only).
double slope(const std::vector<int>& x, const std::vector<double>& y, int lo, int hi) {
    double n = 0, mx = 0, my = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
        if (x[i] >= lo && x[i] <= hi && y[i] > 0) n += 1, mx += std::log(x[i]), my += std::log(y[i]);
    mx /= n, my /= n;
    double sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
        if (x[i] >= lo && x[i] <= hi && y[i] > 0) {
            sxx += std::pow(std::log(x[i]) - mx, 2);
            sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
        }
    return sxy / sxx;
}

/// Per checkpoint: E, V, D (see the file comment) over the seeds `use`.
struct parts {
    std::vector<double> e, v, d;
};

/// The first checkpoint from which every local slope of `y` (log-log, between neighbours) is
/// within 10% of `limit`.
int asymptotic_from(const std::vector<int>& x, const std::vector<double>& y, double limit) {
    int from = x.back();
    for (std::size_t i = x.size() - 1; i > 0; --i) {
        const double s = std::log(y[i] / y[i - 1]) / std::log(double(x[i]) / x[i - 1]);
        if (std::fabs(s - limit) > 0.1 * std::fabs(limit)) break;
        from = x[i - 1];
    }
    return from;
}

double sq(const dvec3& d) { return glm::dot(d, d) / 3.0; }

/// Per-pixel sums of r_i^2 and r0^2 / r_i^2 over the iterations so far (the radius each used).
struct radius_sums {
    std::vector<double> r2, inv;
    void add(const std::vector<double>& radii, double r0) {
        if (r2.empty()) r2.assign(radii.size(), 0.0), inv.assign(radii.size(), 0.0);
        for (std::size_t p = 0; p < radii.size(); ++p) r2[p] += radii[p] * radii[p], inv[p] += r0 * r0 / (radii[p] * radii[p]);
    }
};

/// The jackknife standard error of f over S seeds: f(all but s) for each s.
template <class F>
double jackknife(int seeds, F&& f) {
    std::vector<double> t;
    for (int s = 0; s < seeds; ++s) t.push_back(f(s));
    double m = 0, v = 0;
    for (const double x : t) m += x / seeds;
    for (const double x : t) v += (x - m) * (x - m);
    return std::sqrt(v * (seeds - 1.0) / seeds);
}

} // namespace

int main(int argc, char** argv) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    int reference_iterations = 2048, last = 256, seeds = 8;
    std::size_t photons = 20'000;
    bench::arguments args(argc, argv, "sppm-bench", "sppm-bench [--reference N] [--iterations N] [--seeds S] [--photons P]");
    while (args.next()) {
        if (args.is("--reference")) reference_iterations = int(args.whole(2, 1'000'000));
        else if (args.is("--iterations")) last = int(args.whole(2, 1'000'000));
        else if (args.is("--seeds")) seeds = int(args.whole(3, 1000));
        else if (args.is("--photons")) photons = std::size_t(args.whole(1, 100'000'000));
        else args.unknown();
    }
    const double alpha = photon::sppm_options{}.alpha;
    const std::vector<int> at = checkpoints(last);
    const std::size_t nc = at.size();
    // A run of `seeds` seeds: images[c][s] at checkpoint c, and seed 1's radius sums.
    const auto runs = [&](const auto& scene, const photon::camera& cam, photon::sppm_options o, photon::render_options sh,
                          std::vector<std::vector<photon::film>>& images, std::vector<radius_sums>& sums) {
        images.assign(nc, {});
        sums.assign(nc, {});
        for (int s = 0; s < seeds; ++s) {
            sh.seed = std::uint64_t(1 + s);
            photon::sppm_renderer run(scene, cam, o, sh);
            radius_sums acc;
            for (std::size_t c = 0; c < nc; ++c) {
                while (run.iterations_done() < at[c]) {
                    if (s == 0) acc.add(run.radii(), o.initial_radius); // the radius this iteration uses
                    run.iterate();
                }
                images[c].push_back(run.image());
                if (s == 0) sums[c] = acc;
            }
        }
    };
    // The predicted shapes from seed 1's radii, averaged over `pixels` (all when empty).
    const auto predicted = [&](const std::vector<radius_sums>& sums, const std::vector<std::size_t>& pixels,
                               std::vector<double>& var, std::vector<double>& bias) {
        var.assign(nc, 0.0), bias.assign(nc, 0.0);
        for (std::size_t c = 0; c < nc; ++c) {
            const std::size_t n = pixels.empty() ? sums[c].r2.size() : pixels.size();
            for (std::size_t k = 0; k < n; ++k) {
                const std::size_t p = pixels.empty() ? k : pixels[k];
                var[c] += sums[c].inv[p] / (double(at[c]) * at[c]) / double(n);
                bias[c] += sums[c].r2[p] / at[c] / double(n);
            }
        }
    };
    const auto print_predicted = [&](const std::vector<double>& var, const std::vector<double>& bias) {
        std::printf("predicted local slopes (KZ sums over the run's radii; limits %.3f and %.3f):\n  I    ", -alpha, alpha - 1);
        for (std::size_t c = 1; c < nc; ++c) std::printf(" %6d", at[c]);
        std::printf("\n  var  ");
        for (std::size_t c = 1; c < nc; ++c) std::printf(" %6.3f", std::log(var[c] / var[c - 1]) / std::log(double(at[c]) / at[c - 1]));
        std::printf("\n  bias ");
        for (std::size_t c = 1; c < nc; ++c) std::printf(" %6.3f", std::log(bias[c] / bias[c - 1]) / std::log(double(at[c]) / at[c - 1]));
        std::printf("\n");
    };
    std::printf("sppm-bench: %zu photons an iteration, alpha %.4g, %d seeds (1..%d), checkpoints 1..%d, 2 threads "
                "(the machine is shared: times are indicative)\n",
                photons, alpha, seeds, seeds, last);

    // ---- 1. the closed sphere: the variance law alone ----
    {
        const double rho = 0.5, phi = 3.0, l = rho * phi / (4.0 * std::numbers::pi * std::numbers::pi * (1.0 - rho));
        const auto sphere = photon_test::closed_sphere(rho, phi, 16, 12);
        photon::sppm_options o;
        o.photons_per_iteration = photons / 4;
        o.initial_radius = 0.3;
        photon::render_options sh;
        sh.threads = 2;
        std::vector<std::vector<photon::film>> images;
        std::vector<radius_sums> sums;
        const double t = bench::seconds([&] { runs(sphere, *sphere.view(), o, sh, images, sums); });
        std::vector<double> var, bias;
        predicted(sums, {}, var, bias);
        const int from = asymptotic_from(at, var, -alpha);
        const auto rmse = [&](int leave) {
            std::vector<double> y(nc, 0.0);
            for (std::size_t c = 0; c < nc; ++c) {
                for (int s = 0; s < seeds; ++s)
                    if (s != leave)
                        for (const dvec3& x : images[c][std::size_t(s)].pixels()) y[c] += sq(x - dvec3(l));
                y[c] = std::sqrt(y[c] / double((seeds - (leave >= 0)) * images[c][0].size()));
            }
            return y;
        };
        const std::vector<double> y = rmse(-1);
        std::printf("\n1. closed sphere 16 x 12, rho 0.5, L = %.5f, r0 0.3, %zu photons an iteration, %.1f s\n", l,
                    o.photons_per_iteration, t);
        print_predicted(var, bias);
        std::printf("  I     RMSE vs L\n");
        for (std::size_t c = 0; c < nc; ++c) std::printf("  %-5d %.4g\n", at[c], y[c]);
        for (const auto& [lo, why] : {std::pair{1, "all"}, {from, "asymptotic (predicted variance slope within 10%)"}})
            std::printf("  slope of RMSE, I = %d..%d (%s): %.3f +- %.3f (jackknife); predicted %.3f; limit %.3f\n", lo, last,
                        why, slope(at, y, lo, last),
                        jackknife(seeds, [&](int s) { return slope(at, rmse(s), lo, last); }),
                        0.5 * slope(at, var, lo, last), -alpha / 2);
    }

    // ---- 2. mirror-caustic: RMSE against independent references ----
    const auto scene = photon::make_scene<bench::scene_t>(photon::read_scene_file(PHOTON_SCENES_DIR "/mirror-caustic.txt"));
    photon::sppm_options o;
    o.photons_per_iteration = photons;
    o.initial_radius = 0.15;
    photon::render_options shared;
    shared.width = 96;
    shared.height = 72;
    shared.threads = 2;
    std::vector<photon::film> refs;
    const photon::camera view = photon::film_camera(*scene.view(), shared);
    for (const std::uint64_t seed : {1000u, 1001u}) {
        photon::render_options sh = shared;
        sh.seed = seed;
        photon::sppm_renderer ref(scene, *scene.view(), o, sh);
        const double t = bench::seconds([&] {
            for (int i = 0; i < reference_iterations; ++i) ref.iterate();
        });
        refs.push_back(ref.image());
        std::printf("\nreference: %d iterations, seed %llu, %.1f s", reference_iterations,
                    static_cast<unsigned long long>(seed), t);
    }
    photon::film ref(refs[0].width(), refs[0].height());
    double vref = 0.0;
    for (std::size_t p = 0; p < ref.size(); ++p) {
        ref.pixels()[p] = 0.5 * (refs[0].pixels()[p] + refs[1].pixels()[p]);
        vref += sq(refs[0].pixels()[p] - refs[1].pixels()[p]) / 4.0 / double(ref.size());
    }
    std::vector<std::vector<photon::film>> images;
    std::vector<radius_sums> sums;
    const double t_runs = bench::seconds([&] { runs(scene, *scene.view(), o, shared, images, sums); });
    const auto split = [&](int leave) {
        parts out;
        const double n = seeds - (leave >= 0);
        for (std::size_t c = 0; c < nc; ++c) {
            double e = 0, v = 0, m2 = 0;
            for (std::size_t p = 0; p < ref.size(); ++p) {
                dvec3 m(0.0);
                for (int s = 0; s < seeds; ++s)
                    if (s != leave) m += images[c][std::size_t(s)].pixels()[p] / n;
                for (int s = 0; s < seeds; ++s)
                    if (s != leave) {
                        e += sq(images[c][std::size_t(s)].pixels()[p] - ref.pixels()[p]) / n;
                        v += sq(images[c][std::size_t(s)].pixels()[p] - m) / (n - 1);
                    }
                m2 += sq(m - ref.pixels()[p]);
            }
            const double np = double(ref.size());
            out.e.push_back(e / np), out.v.push_back(v / np), out.d.push_back(m2 / np - v / np / n - vref);
        }
        return out;
    };
    const parts all = split(-1);
    std::vector<double> var, bias;
    predicted(sums, {}, var, bias);
    std::vector<double> shared_bias(nc); // the predicted (b_I - b_R)^2 shape, b_R extrapolated as g(R) = g(I) (I / R)^(1 - alpha)
    for (std::size_t c = 0; c < nc; ++c)
        shared_bias[c] = std::pow(bias[c] - bias[nc - 1] * std::pow(double(last) / reference_iterations, 1.0 - alpha), 2);
    std::printf("\n\n2. mirror-caustic %d x %d, r0 %g, runs %.1f s; vref (variance of the references' mean) %.4g\n",
                shared.width, shared.height, o.initial_radius, t_runs, vref);
    print_predicted(var, bias);
    std::printf("\n%6s %11s %11s %11s %11s %11s\n", "I", "sqrt E", "sqrt(E-vr)", "sqrt V", "sqrt D", "D / (E-vr)");
    const auto root = [](const std::vector<double>& x) {
        std::vector<double> r;
        for (const double v : x) r.push_back(v > 0 ? std::sqrt(v) : 0.0);
        return r;
    };
    const auto less_vref = [&](const std::vector<double>& e) {
        std::vector<double> r;
        for (const double v : e) r.push_back(v - vref);
        return r;
    };
    for (std::size_t c = 0; c < nc; ++c)
        std::printf("%6d %11.4g %11.4g %11.4g %11.4g %11.3f\n", at[c], std::sqrt(all.e[c]), std::sqrt(all.e[c] - vref),
                    std::sqrt(all.v[c]), all.d[c] > 0 ? std::sqrt(all.d[c]) : 0.0, all.d[c] / (all.e[c] - vref));
    {
        // V = a / I (camera side: jitter, Ld) + b var(I) (photons, the predicted shape), least squares
        // in relative terms (weights 1 / V^2): what share of the noise each part is, where they cross.
        double s11 = 0, s12 = 0, s22 = 0, t1 = 0, t2 = 0;
        for (std::size_t c = 0; c < nc; ++c) {
            const double w = 1.0 / (all.v[c] * all.v[c]), f1 = 1.0 / at[c], f2 = var[c];
            s11 += w * f1 * f1, s12 += w * f1 * f2, s22 += w * f2 * f2, t1 += w * f1 * all.v[c], t2 += w * f2 * all.v[c];
        }
        const double det = s11 * s22 - s12 * s12, a = (t1 * s22 - t2 * s12) / det, b = (s11 * t2 - s12 * t1) / det;
        std::printf("\nV = a / I + b var(I) (relative least squares): camera-side share of V at I =");
        for (std::size_t c = 0; c < nc; c += 2) std::printf(" %d: %.2f", at[c], (a / at[c]) / (a / at[c] + b * var[c]));
        double worst = 0.0;
        for (std::size_t c = 0; c < nc; ++c) worst = std::max(worst, std::fabs((a / at[c] + b * var[c]) / all.v[c] - 1.0));
        std::printf("\n  (largest relative misfit %.3f); the parts are equal near I = %.0f (var(I) ~ I^-alpha past the fit)\n", worst,
                    std::pow(a / (b * var[nc - 1] * std::pow(double(last), alpha)), 1.0 / (1.0 - alpha)));
    }
    const int from = std::max(asymptotic_from(at, var, -alpha), asymptotic_from(at, bias, alpha - 1));
    std::printf("\nslopes (log-log least squares, +- jackknife over the %d seeds):\n", seeds);
    for (const auto& [lo, why] : {std::pair{1, "all checkpoints"}, {8, "I >= 8"},
                                  {from, "asymptotic: both predicted slopes within 10%"}}) {
        const auto fit = [&](auto pick) {
            return std::pair{slope(at, pick(all), lo, last), jackknife(seeds, [&](int s) { return slope(at, pick(split(s)), lo, last); })};
        };
        const auto e = fit([&](const parts& p) { return root(p.e); });
        const auto ec = fit([&](const parts& p) { return root(less_vref(p.e)); });
        const auto v = fit([&](const parts& p) { return root(p.v); });
        const auto d = fit([&](const parts& p) { return root(p.d); });
        std::printf("  I = %d..%d (%s):\n    RMSE vs reference %.3f +- %.3f; with vref out %.3f +- %.3f\n"
                    "    sqrt V %.3f +- %.3f (predicted photon part %.3f, camera part -0.5)\n"
                    "    sqrt D %.3f +- %.3f (predicted with the reference's shared bias %.3f; b alone %.3f)\n",
                    lo, last, why, e.first, e.second, ec.first, ec.second, v.first, v.second, 0.5 * slope(at, var, lo, last),
                    d.first, d.second, 0.5 * slope(at, shared_bias, lo, last), slope(at, bias, lo, last));
    }

    {
        // The first measurement's region (96 x 72, centre rays within 0.8: docs/rendering.md, "the
        // caustic seen in the mirror"), on these runs and references.
        const std::vector<std::size_t> old =
            photon_test::mirror_caustic_region(scene, photon::film_camera(*scene.view(), shared), {3.0, 0.0, -3.0}, 0.8, false);
        const auto mean_of = [&](const photon::film& f) {
            double s = 0.0;
            for (const std::size_t p : old) s += photon::mean(f.pixels()[p]);
            return s / double(old.size());
        };
        std::printf("\nthe first measurement's region (%zu pixels, centre rays): references %.5g and %.5g\n%6s %10s %10s %10s\n",
                    old.size(), mean_of(refs[0]), mean_of(refs[1]), "I", "mean", "sd", "SE");
        for (std::size_t c = 0; c < nc; ++c) {
            double m = 0, v = 0;
            for (const photon::film& f : images[c]) m += mean_of(f) / seeds;
            for (const photon::film& f : images[c]) v += std::pow(mean_of(f) - m, 2) / (seeds - 1);
            std::printf("%6d %10.5g %10.3g %10.3g\n", at[c], m, std::sqrt(v), std::sqrt(v / seeds));
        }
    }

    // ---- 3. the caustic seen in the mirror ball (scenes/mirror-caustic-zoom.txt: the same room, framed on the ball) ----
    {
        const auto zoom = photon::make_scene<bench::scene_t>(photon::read_scene_file(PHOTON_SCENES_DIR "/mirror-caustic-zoom.txt"));
        photon::render_options sh = shared;
        sh.width = 64;
        sh.height = 48;
        const photon::camera zview = photon::film_camera(*zoom.view(), sh);
        // Reach: the caustic's bright oval is ~1.3 across on the floor (docs/images/mirror-caustic-sppm.png),
        // 0.65 from its centre, plus r0 = 0.15 so that the initial blur keeps its light in the region.
        const std::vector<std::size_t> region = photon_test::mirror_caustic_region(zoom, zview, {-0.6, -1.4, -3.0}, 0.8);
        const auto region_mean = [&](const photon::film& f) {
            double s = 0.0;
            for (const std::size_t p : region) s += photon::mean(f.pixels()[p]);
            return s / double(region.size());
        };
        std::vector<double> ref_region;
        for (const std::uint64_t seed : {1000u, 1001u}) {
            photon::render_options rs = sh;
            rs.seed = seed;
            photon::sppm_renderer r(zoom, *zoom.view(), o, rs);
            for (int i = 0; i < reference_iterations; ++i) r.iterate();
            ref_region.push_back(region_mean(r.image()));
        }
        std::vector<std::vector<photon::film>> zimages;
        std::vector<radius_sums> zsums;
        runs(zoom, *zoom.view(), o, sh, zimages, zsums);
        std::vector<double> rvar, rbias;
        predicted(zsums, region, rvar, rbias);
        const double ref_mean = 0.5 * (ref_region[0] + ref_region[1]);
        std::printf("\n3. the caustic in the mirror (mirror-caustic-zoom 64 x 48): %zu pixels (all five rays reflect onto the "
                    "floor within 0.8 of the point under the glass ball)\nreferences (%d iterations, seeds 1000, 1001) %.5g and "
                    "%.5g (mean %.5g)\n",
                    region.size(), reference_iterations, ref_region[0], ref_region[1], ref_mean);
        std::printf("%6s %10s %10s %10s %10s %11s %12s %10s\n", "I", "mean", "sd", "SE", "gap", "gap / SE", "g(I) - g(R)", "rms r_i");
        const double g_ref = rbias[nc - 1] * std::pow(double(last) / reference_iterations, 1.0 - alpha);
        for (std::size_t c = 0; c < nc; ++c) {
            double m = 0, v = 0;
            for (const photon::film& f : zimages[c]) m += region_mean(f) / seeds;
            for (const photon::film& f : zimages[c]) v += std::pow(region_mean(f) - m, 2) / (seeds - 1);
            const double se = std::sqrt(v / seeds);
            std::printf("%6d %10.5g %10.3g %10.3g %10.3g %11.2f %12.4g %10.4g\n", at[c], m, std::sqrt(v), se, m - ref_mean,
                        (m - ref_mean) / se, rbias[c] - g_ref, std::sqrt(rbias[c]));
        }
    }

    // ---- 4. threads ----
    o.photons_per_iteration = photons * 5;
    const auto render = [&](unsigned threads) {
        photon::render_options sh = shared;
        sh.threads = threads;
        sh.seed = 7;
        photon::sppm_renderer r(scene, *scene.view(), o, sh);
        for (int i = 0; i < 4; ++i) r.iterate();
        return r.image();
    };
    photon::film f1, f2;
    const auto t = bench::time_interleaved(3, {[&] { f1 = render(1); }, [&] { f2 = render(2); }});
    std::printf("\n4. threads: 4 iterations of %zu photons, median of 3 interleaved runs\n", o.photons_per_iteration);
    std::printf("  1 thread : %.3f s wall, %.3f s CPU\n", t[0].median(), t[0].cpu);
    std::printf("  2 threads: %.3f s wall, %.3f s CPU; speed-up %.2fx, CPU ratio %.2f; same bits: %s\n", t[1].median(),
                t[1].cpu, t[0].median() / t[1].median(), t[1].cpu / t[0].cpu, f1 == f2 ? "yes" : "NO");
    return f1 == f2 ? 0 : 1;
}
