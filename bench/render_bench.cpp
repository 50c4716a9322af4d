// render-bench: the rendering trade measured (docs/rendering.md, "Error against time").
// 1. A long light-traced reference of the caustic scene (scenes/cornell-glass.txt unless --scene),
//    its own seed, and its coverage mask (the pixels whose camera rays first meet a diffuse surface).
// 2. The photon-map method at several photon counts, k and gather rays, light tracing at several
//    photon counts, and SPPM (one run read at 4, 16, ..., 1024 iterations, its time cumulative:
//    a progressive image after I iterations is there once they are done), each timed (wall and CPU
//    seconds) and compared with the reference on the covered pixels: RMSE, relMSE (rendering-notes)
//    and the RMSE with the reference's own noise taken out (render/image_error.hpp).
// 3. The render stage on 1 and 2 threads (photon map, maps built once; light tracing), interleaved
//    runs, median of 3: the speed-up and the CPU time.
// Writes DIR/study.csv and DIR/threads.csv (for bench/plot_rendering.py) and prints the tables.
// Usage: render-bench [--out DIR] [--scene FILE] [--width W] [--height H] [--reference PHOTONS]
//                     [--threads T] [--quick] [--threads-only (section 3 alone)]
// The numbers in docs/rendering.md came from a machine shared with other jobs: read the ratios.
#include "bench_support.hpp"

#include <photon/render/image_error.hpp>
#include <photon/render/light_tracer.hpp>
#include <photon/render/photon_map_renderer.hpp>
#include <photon/render/sppm.hpp>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

struct run_row {
    std::string method;
    std::uint64_t photons;
    std::size_t k;
    int gather;
    int spp;
    int iterations; // SPPM's; 0 for the others
    double seconds, cpu;
    photon::image_error error;
};

double cpu_now() { return double(std::clock()) / CLOCKS_PER_SEC; }

} // namespace

int main(int argc, char** argv) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0); // a line at a time, also into a file
    std::string out = "render-results";
    std::string scene_path = std::string(PHOTON_SCENES_DIR) + "/cornell-glass.txt";
    int width = 64, height = 48;
    std::uint64_t reference_photons = 20'000'000;
    unsigned threads = 2;
    bool quick = false, threads_only = false;
    // Every option checked before the work (bench::arguments: whole numbers in range, a writable
    // folder; exit 2 with the option named).
    bench::arguments args(argc, argv, "render-bench",
                          "render-bench [--out DIR] [--scene FILE] [--width W] [--height H] [--reference PHOTONS] "
                          "[--threads T] [--quick] [--threads-only]");
    while (args.next()) {
        if (args.is("--out")) out = args.folder();
        else if (args.is("--scene")) scene_path = args.value();
        else if (args.is("--width")) width = int(args.whole(2, 100'000));
        else if (args.is("--height")) height = int(args.whole(2, 100'000));
        else if (args.is("--reference")) reference_photons = args.whole(2, 100'000'000'000);
        else if (args.is("--threads")) threads = unsigned(args.whole(1, 4096));
        else if (args.is("--quick")) quick = true;
        else if (args.is("--threads-only")) threads_only = true;
        else args.unknown();
    }
    const bench::scene_t scene = bench::load_scene_or_exit("render-bench", scene_path);
    const photon::camera cam = scene.view().value_or(photon::camera{});
    photon::render_options shared;
    shared.width = width;
    shared.height = height;
    shared.threads = threads;

    photon::render_options run_shared = shared;
    run_shared.seed = 7;
    std::filesystem::create_directories(out);
    if (!threads_only) {
        // ---- 1. the reference ----
        photon::render_options ref_shared = shared;
        ref_shared.seed = 1'000'003; // its own photons: independent of every run below
        const double c0 = cpu_now();
        photon::light_trace_result reference;
        const double ref_time = bench::seconds([&] {
            reference = photon::light_trace(scene, cam, ref_shared, {.photons = reference_photons});
        });
        const double ref_cpu = cpu_now() - c0;
        const auto mask = photon::light_trace_coverage(scene, cam, shared);
        std::size_t covered = 0;
        double mean_se = 0.0, mean_value = 0.0;
        for (std::size_t p = 0; p < mask.size(); ++p)
            if (mask[p]) {
                ++covered;
                mean_se += photon::mean(reference.standard_error.pixels()[p]);
                mean_value += photon::mean(reference.image.pixels()[p]);
            }
        std::printf("reference: %s, %d x %d, light tracing %llu photons, %.1f s (%.1f s CPU, %u threads); %zu of %zu pixels "
                    "covered; mean pixel %.4g, mean pixel SE %.3g (%.2f%%)\n",
                    scene_path.c_str(), width, height, static_cast<unsigned long long>(reference_photons), ref_time, ref_cpu,
                    threads, covered, mask.size(), mean_value / double(covered), mean_se / double(covered),
                    100.0 * mean_se / mean_value);

        // ---- 2. the runs ----
        std::vector<run_row> rows;
        const auto compare = [&](const photon::film& f) {
            return photon::compare_images(f, reference.image, mask, reference.standard_error);
        };
        struct pm_config {
            std::size_t photons, k;
            int gather, spp;
        };
        std::vector<pm_config> configs;
        // Photons with k ~ sqrt(N) (the consistent schedule), final gathering and the preview; then k
        // and the gather rays at 1e5 photons a map. 8 camera samples a pixel throughout.
        for (const auto& [n, k] : {std::pair<std::size_t, std::size_t>{10'000, 32}, {40'000, 63}, {160'000, 126}, {640'000, 253}})
            configs.push_back({n, k, 16, 8});
        for (const auto& [n, k] : {std::pair<std::size_t, std::size_t>{10'000, 32}, {40'000, 63}, {160'000, 126}, {640'000, 253}})
            configs.push_back({n, k, 0, 8});
        for (std::size_t k : {25u, 50u, 100u, 400u}) configs.push_back({100'000, k, 16, 8});
        for (int g : {4, 64}) configs.push_back({100'000, 100, g, 8});
        if (quick) configs.resize(2);
        for (const pm_config& c : configs) {
            photon::photon_map_options o;
            o.caustic_photons = o.global_photons = c.photons;
            o.k = c.k;
            o.gather_rays = c.gather;
            run_shared.samples_per_pixel = c.spp;
            photon::film image;
            const double cpu0 = cpu_now();
            const double s = bench::seconds([&] {
                const photon::render_maps maps = photon::build_render_maps(scene, o, run_shared);
                image = photon::photon_map_renderer(scene, maps, o).render(cam, run_shared);
            });
            rows.push_back({"photon-map", c.photons, c.k, c.gather, c.spp, 0, s, cpu_now() - cpu0, compare(image)});
        }
        std::vector<std::uint64_t> lt_counts = {30'000, 100'000, 300'000, 1'000'000, 3'000'000};
        if (quick) lt_counts.resize(2);
        for (const std::uint64_t n : lt_counts) {
            photon::light_trace_result r;
            const double cpu0 = cpu_now();
            const double s = bench::seconds([&] { r = photon::light_trace(scene, cam, run_shared, {.photons = n}); });
            rows.push_back({"light-trace", n, 0, 0, 0, 0, s, cpu_now() - cpu0, compare(r.image)});
        }
        {
            // SPPM: 2e4 photons an iteration, r0 = 0.15 (the scale of sppm-bench's mirror-caustic: the same room).
            photon::sppm_options so;
            so.photons_per_iteration = 20'000;
            so.initial_radius = 0.15;
            photon::sppm_renderer sppm(scene, cam, so, run_shared);
            double s = 0.0, cpu = 0.0;
            std::vector<int> targets = {4, 16, 64, 256, 1024};
            if (quick) targets.resize(2);
            for (const int target : targets) {
                const double cpu0 = cpu_now();
                s += bench::seconds([&] {
                    while (sppm.iterations_done() < target) sppm.iterate();
                });
                cpu += cpu_now() - cpu0;
                rows.push_back({"sppm", so.photons_per_iteration, 0, 0, 0, target, s, cpu, compare(sppm.image())});
            }
        }
        std::ofstream csv(out + "/study.csv");
        csv << "method,photons,k,gather,spp,iterations,seconds,cpu_seconds,rmse,rel_mse,corrected_rmse\n";
        std::printf("\n%-12s %9s %5s %6s %4s %5s %9s %9s %11s %11s %11s\n", "method", "photons", "k", "gather", "spp", "iter", "wall s",
                    "CPU s", "RMSE", "relMSE", "RMSE-noise");
        for (const run_row& r : rows) {
            const double corrected = std::sqrt(std::max(0.0, r.error.noise_corrected_mse));
            std::printf("%-12s %9llu %5zu %6d %4d %5d %9.2f %9.2f %11.4g %11.4g %11.4g\n", r.method.c_str(),
                        static_cast<unsigned long long>(r.photons), r.k, r.gather, r.spp, r.iterations, r.seconds, r.cpu, r.error.rmse,
                        r.error.rel_mse, corrected);
            csv << r.method << ',' << r.photons << ',' << r.k << ',' << r.gather << ',' << r.spp << ',' << r.iterations << ',' << r.seconds << ','
                << r.cpu << ',' << r.error.rmse << ',' << r.error.rel_mse << ',' << corrected << '\n';
        }

    } // !threads_only

    // ---- 3. threads: the render stage ----
    photon::photon_map_options o;
    o.caustic_photons = o.global_photons = 100'000;
    o.gather_rays = 16;
    run_shared.samples_per_pixel = 4;
    const photon::render_maps maps = photon::build_render_maps(scene, o, run_shared);
    const photon::photon_map_renderer renderer(scene, maps, o);
    std::vector<std::function<void()>> jobs;
    for (const unsigned t : {1u, 2u}) {
        jobs.push_back([&, t] {
            photon::render_options r = run_shared;
            r.threads = t;
            bench::keep(renderer.render(cam, r));
        });
    }
    for (const unsigned t : {1u, 2u}) {
        jobs.push_back([&, t] {
            photon::render_options r = run_shared;
            r.threads = t;
            bench::keep(photon::light_trace(scene, cam, r, {.photons = 1'000'000}));
        });
    }
    const std::vector<bench::timing> times = bench::time_interleaved(quick ? 1 : 3, jobs);
    std::ofstream tcsv(out + "/threads.csv");
    tcsv << "stage,threads,seconds,cpu_seconds\n";
    const char* stage[] = {"photon-map render (1e5 photons a map, 16 gather rays, 4 spp)",
                           "light tracing (1e6 photons)"};
    std::printf("\n%-62s %7s %9s %9s %8s\n", "stage", "threads", "wall s", "CPU s", "speed-up");
    for (int s = 0; s < 2; ++s)
        for (int t = 0; t < 2; ++t) {
            const bench::timing& tm = times[std::size_t(2 * s + t)];
            std::printf("%-62s %7d %9.3f %9.3f %8.2f\n", stage[s], t + 1, tm.median(), tm.cpu,
                        times[std::size_t(2 * s)].median() / tm.median());
            tcsv << (s == 0 ? "photon-map" : "light-trace") << ',' << t + 1 << ',' << tm.median() << ',' << tm.cpu << '\n';
        }
    std::printf("\n(the machine was shared with other jobs: wall times vary with their load; CPU time is the sum over "
                "threads)\n");
    return 0;
}
