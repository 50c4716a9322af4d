// sppm-bench: SPPM's convergence and threading, measured (render/sppm.hpp; docs/rendering.md, "SPPM").
// 1. slope: RMSE of the mirror-caustic image after I = 1, 2, 4, ..., 64 iterations against a long
//    run (another seed, --reference iterations), the MSE averaged over --seeds independent runs;
//    the least-squares fit of log RMSE on log I, with the slope's standard error (OLS, n - 2 dof).
//    Theory: MSE ~ I^(-2/3) at alpha = 2/3 (Knaus and Zwicker 2011), so RMSE ~ I^(-1/3);
// 2. the caustic seen in the mirror ball: the pixels whose centre ray hits the mirror ball and,
//    reflected, the floor within 0.8 of the point under the glass ball (the caustic); their mean
//    for each seed after 4, 16, 64 iterations: the spread across seeds falls, the means agree;
// 3. threads: the same render on 1 and 2 threads, wall and CPU seconds, interleaved, and the
//    image bits compared.
// Usage: sppm-bench [--reference N] [--seeds S] [--photons P] (defaults 512, 3, 20000; 96 x 72).
#include "bench_support.hpp"

#include <photon/render/sppm.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using photon::dvec3;

double mse(const photon::film& a, const photon::film& b) {
    double sum = 0.0;
    for (std::size_t p = 0; p < a.size(); ++p) {
        const dvec3 d = a.pixels()[p] - b.pixels()[p];
        sum += glm::dot(d, d) / 3.0;
    }
    return sum / double(a.size());
}

} // namespace

int main(int argc, char** argv) {
    int reference_iterations = 512, seeds = 3;
    std::size_t photons = 20'000;
    bench::arguments args(argc, argv, "sppm-bench", "sppm-bench [--reference N] [--seeds S] [--photons P]");
    while (args.next()) {
        if (args.is("--reference")) reference_iterations = int(args.whole(2, 1'000'000));
        else if (args.is("--seeds")) seeds = int(args.whole(1, 1000));
        else if (args.is("--photons")) photons = std::size_t(args.whole(1, 100'000'000));
        else args.unknown();
    }
    const auto scene = photon::make_scene<bench::scene_t>(photon::read_scene_file(PHOTON_SCENES_DIR "/mirror-caustic.txt"));
    photon::sppm_options o;
    o.photons_per_iteration = photons;
    o.initial_radius = 0.15;
    photon::render_options shared;
    shared.width = 96;
    shared.height = 72;
    shared.threads = 2;
    std::printf("sppm-bench: mirror-caustic %d x %d, %zu photons an iteration, r0 %g, alpha %.4g, 2 threads "
                "(the machine is shared: times are indicative)\n",
                shared.width, shared.height, photons, o.initial_radius, o.alpha);

    // ---- the reference ----
    shared.seed = 1000;
    photon::sppm_renderer ref(scene, *scene.view(), o, shared);
    const double t_ref = bench::seconds([&] {
        for (int i = 0; i < reference_iterations; ++i) ref.iterate();
    });
    const photon::film reference = ref.image();
    std::printf("reference: %d iterations, seed 1000, %.1f s\n", reference_iterations, t_ref);

    // ---- the caustic region seen in the mirror ball ----
    const photon::camera view = photon::film_camera(*scene.view(), shared);
    const dvec3 caustic(3.0, 0.0, -3.0); // under the glass ball (scenes/mirror-caustic.txt)
    std::vector<std::size_t> region;
    for (int row = 0; row < view.height; ++row)
        for (int column = 0; column < view.width; ++column) {
            const photon::ray_t r = view.pixel_ray(column, view.height - 1 - row, 0.5, 0.5);
            const auto h = scene.closest_hit(r);
            if (!h || scene.material_at(*h).name != "mirror") continue;
            const dvec3 w = photon::reflect(dvec3(r.direction()), dvec3(h->normal));
            const auto g = scene.closest_hit(photon::ray_t(photon::spawn_origin(*h, w), w));
            if (!g || scene.material_at(*g).name != "white" || std::fabs(double(g->point.y)) > 1e-6) continue;
            if (glm::length(dvec3(g->point) - caustic) < 0.8) region.push_back(std::size_t(row) * view.width + column);
        }
    const auto region_mean = [&](const photon::film& f) {
        double s = 0.0;
        for (const std::size_t p : region) s += photon::mean(f.pixels()[p]);
        return region.empty() ? 0.0 : s / double(region.size());
    };
    std::printf("mirror region: %zu pixels (reflected caustic); reference mean %.5g\n", region.size(),
                region_mean(reference));

    // ---- runs: RMSE against the reference, region means ----
    std::vector<int> checkpoints;
    for (int i = 1; i <= 64; i *= 2) checkpoints.push_back(i);
    std::vector<double> mse_sum(checkpoints.size(), 0.0);
    std::vector<std::vector<double>> region_at(checkpoints.size());
    std::vector<double> seconds_at(checkpoints.size(), 0.0);
    for (int s = 0; s < seeds; ++s) {
        shared.seed = std::uint64_t(1 + s);
        photon::sppm_renderer run(scene, *scene.view(), o, shared);
        const auto start = bench::clock::now();
        for (std::size_t c = 0; c < checkpoints.size(); ++c) {
            while (run.iterations_done() < checkpoints[c]) run.iterate();
            seconds_at[c] += std::chrono::duration<double>(bench::clock::now() - start).count() / seeds;
            const photon::film f = run.image();
            mse_sum[c] += mse(f, reference);
            region_at[c].push_back(region_mean(f));
        }
    }
    std::printf("\n%10s %10s %12s %14s %22s\n", "iterations", "seconds", "RMSE", "rel. to I=1", "mirror region mean+-sd");
    std::vector<double> x, y;
    for (std::size_t c = 0; c < checkpoints.size(); ++c) {
        const double rmse = std::sqrt(mse_sum[c] / seeds);
        x.push_back(std::log(double(checkpoints[c])));
        y.push_back(std::log(rmse));
        double m = 0.0, v = 0.0;
        for (const double r : region_at[c]) m += r / double(region_at[c].size());
        for (const double r : region_at[c]) v += (r - m) * (r - m) / std::max<double>(1.0, double(region_at[c].size()) - 1.0);
        std::printf("%10d %10.3f %12.5g %14.4f %14.5g +- %.3g\n", checkpoints[c], seconds_at[c], rmse,
                    std::exp(y.back() - y.front()), m, std::sqrt(v));
    }
    // OLS fit y = a + b x and the standard error of b.
    const double n = double(x.size());
    double mx = 0.0, my = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) mx += x[i] / n, my += y[i] / n;
    double sxx = 0.0, sxy = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
    const double b = sxy / sxx, a = my - b * mx;
    double rss = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) rss += std::pow(y[i] - a - b * x[i], 2);
    const double se = std::sqrt(rss / (n - 2.0) / sxx);
    std::printf("\nlog-log fit of RMSE on iterations (%zu points, %d seeds): slope %.3f +- %.3f (theory -1/3)\n",
                x.size(), seeds, b, se);

    // ---- threads ----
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
    std::printf("\nthreads: 4 iterations of %zu photons, median of 3 interleaved runs\n", o.photons_per_iteration);
    std::printf("  1 thread : %.3f s wall, %.3f s CPU\n", t[0].median(), t[0].cpu);
    std::printf("  2 threads: %.3f s wall, %.3f s CPU; speed-up %.2fx, CPU ratio %.2f; same bits: %s\n", t[1].median(),
                t[1].cpu, t[0].median() / t[1].median(), t[1].cpu / t[0].cpu, f1 == f2 ? "yes" : "NO");
    return f1 == f2 ? 0 : 1;
}
