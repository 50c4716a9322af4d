// sppm-threads-bench: SPPM on 2 threads against 1 (the SPPM issue's "2 threads >= 1.8x one";
// render/sppm.hpp; docs/performance.md, "SPPM"). The same render (mirror-caustic by default) on 1
// and on 2 threads, interleaved 1, 2, 1, 2, ... (a change of load falls on both alike): the median
// wall and processor seconds of --repeats runs each, their ratio, whether the image bits agree, and
// where the time went (sppm_profile: camera pass, hash grid, photon tracing, the ordered merge, the
// per-pixel update; processor seconds, so that other work on a shared machine does not count).
// Interleaved with them, the ceiling: two 1-thread renders at once on two threads, sharing nothing
// (2 x the 1-thread time over theirs is the most 2 cores give this work here; the two vCPUs of this
// machine slow each other down, most on memory-bound stages: docs/performance.md, "What two cores give").
// Usage: sppm-threads-bench [--scene FILE] [--width W] [--height H] [--iterations I] [--photons P]
//        [--repeats N]   (defaults: mirror-caustic, 320 x 240, 8 iterations of 10^5 photons, 5 repeats)
// Exit status: 0, or 1 if the 1- and 2-thread images differ, 2 on a bad argument.
#include "bench_support.hpp"

#include <photon/render/sppm.hpp>

#include <cstdio>
#include <string>
#include <thread>

namespace {

void print_profile(const char* what, const photon::sppm_profile& p, double runs) {
    const auto line = [&](const char* stage, const photon::sppm_profile::stage& s, double total) {
        std::printf("    %-8s %8.4f s wall %8.4f s CPU  (%5.1f%% of CPU)\n", stage, s.wall / runs, s.cpu / runs,
                    100.0 * s.cpu / total);
    };
    const double total = p.camera.cpu + p.grid.cpu + p.photons.cpu + p.merge.cpu + p.update.cpu;
    std::printf("  %s, a run's stages (mean of %g runs):\n", what, runs);
    line("camera", p.camera, total);
    line("grid", p.grid, total);
    line("photons", p.photons, total);
    line("merge", p.merge, total);
    line("update", p.update, total);
}

} // namespace

int main(int argc, char** argv) {
    std::string scene_file = PHOTON_SCENES_DIR "/mirror-caustic.txt";
    int width = 320, height = 240, iterations = 8, repeats = 5;
    std::size_t photons = 100'000;
    bench::arguments args(argc, argv, "sppm-threads-bench",
                          "sppm-threads-bench [--scene FILE] [--width W] [--height H] [--iterations I] [--photons P] "
                          "[--repeats N]");
    while (args.next()) {
        if (args.is("--scene")) scene_file = args.value();
        else if (args.is("--width")) width = int(args.whole(2, 16384));
        else if (args.is("--height")) height = int(args.whole(2, 16384));
        else if (args.is("--iterations")) iterations = int(args.whole(1, 100'000));
        else if (args.is("--photons")) photons = std::size_t(args.whole(1, 1'000'000'000));
        else if (args.is("--repeats")) repeats = int(args.whole(1, 1000));
        else args.unknown();
    }
    const auto scene = bench::load_scene_or_exit("sppm-threads-bench", scene_file);
    if (!scene.view()) {
        std::fprintf(stderr, "sppm-threads-bench: %s has no camera\n", scene_file.c_str());
        return 2;
    }
    photon::sppm_options o;
    o.iterations = iterations;
    o.photons_per_iteration = photons;
    o.initial_radius = 0.1;
    photon::render_options shared;
    shared.width = width;
    shared.height = height;
    shared.seed = 7;
    std::printf("sppm-threads-bench: %s %d x %d, %d iterations of %zu photons, r0 %g, %d interleaved repeats\n",
                scene_file.c_str(), width, height, iterations, photons, o.initial_radius, repeats);

    // Slots: 0 the 1-thread render, 1 the 2-thread one, 2 and 3 the two 1-thread renders run at
    // once (the ceiling: two renders that share nothing, what 2 cores give this work at best).
    photon::film image[4];
    photon::sppm_profile profile[4];
    const auto render = [&](unsigned threads, int slot) {
        photon::render_options sh = shared;
        sh.threads = threads;
        photon::sppm_renderer r(scene, *scene.view(), o, sh);
        for (int i = 0; i < iterations; ++i) r.iterate();
        image[slot] = r.image();
        const photon::sppm_profile& p = r.profile();
        photon::sppm_profile& sum = profile[slot];
        for (auto [s, t] : {std::pair{&sum.camera, &p.camera}, {&sum.grid, &p.grid}, {&sum.photons, &p.photons},
                            {&sum.merge, &p.merge}, {&sum.update, &p.update}}) {
            s->wall += t->wall;
            s->cpu += t->cpu;
        }
    };
    const auto pair = [&] {
        std::jthread other([&] { render(1, 3); });
        render(1, 2);
    };
    const auto t = bench::time_interleaved(repeats, {[&] { render(1, 0); }, [&] { render(2, 1); }, pair});
    const bool same = image[0] == image[1] && image[0] == image[2] && image[0] == image[3];
    const double speed_up = t[0].median() / t[1].median(), ceiling = 2.0 * t[0].median() / t[2].median();
    std::printf("\n  1 thread : %.3f s wall (best %.3f, worst %.3f), %.3f s CPU\n", t[0].median(), t[0].best(),
                t[0].worst(), t[0].cpu);
    std::printf("  2 threads: %.3f s wall (best %.3f, worst %.3f), %.3f s CPU\n", t[1].median(), t[1].best(),
                t[1].worst(), t[1].cpu);
    std::printf("  two 1-thread renders at once: %.3f s wall (best %.3f, worst %.3f), %.3f s CPU\n", t[2].median(),
                t[2].best(), t[2].worst(), t[2].cpu);
    std::printf("  speed-up (median wall, 1 / 2 threads): %.2fx; CPU ratio (2 / 1 threads): %.2f; same bits: %s\n",
                speed_up, t[1].cpu / t[0].cpu, same ? "yes" : "NO");
    std::printf("  ceiling (2 x 1 thread / the two at once): %.2fx, CPU ratio %.2f; the speed-up is %.0f%% of it\n\n",
                ceiling, t[2].cpu / (2.0 * t[0].cpu), 100.0 * speed_up / ceiling);
    print_profile("1 thread", profile[0], repeats);
    print_profile("2 threads", profile[1], repeats);
    std::printf("(processor time counts every thread: a 2-thread stage's CPU over its wall is its parallelism)\n");
    return same ? 0 : 1;
}
