// sppm-shard-probe: the sharded SPPM iteration's processor time against one process's, with no MPI
// and no concurrency (docs/performance.md, "Where the rest goes"). Two sharded renderers, ranks 0
// and 1 of 2 (render/sppm_shard.hpp's steps, their parts handed over in memory), and one plain
// renderer (`iterate()`) render mirror-caustic (160 x 120, or --film W H), 10^5 photons an
// iteration, r0 0.1, one thread, stepped in turns an iteration at a time so that a change of the
// machine's speed falls on all three alike. Prints:
// - per stage, the two sharded renderers' processor seconds summed against the plain one's over
//   iterations SKIP..N-1 (the first ones warm the buffers);
// - the sharded renderers' encoding: the processor time of `trace_camera` and `trace_photons`
//   outside their stages (the parts written; a photon part is written batch by batch as it is
//   traced, inside the photon stage, so its figure is only the stage's edges);
// - with --again, each sharded rank 0 photon stage timed twice (right after rank 1's work, then at
//   once again on warm caches; the table then counts the first): how much of an iteration's photon
//   stage is warming its working set.
// The images are compared: the two ranks' pixels must be the plain renderer's, bit for bit.
//   sppm-shard-probe [--iterations N] [--skip K] [--again] [--film W H]   (defaults 40, 8, 160 x 120)
#include <photon/render/sppm.hpp>
#include <photon/render/sppm_shard.hpp>
#include <photon/scene/build.hpp>
#include <photon/scene/parser.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>

#include <cstddef>
#include <cstdio>
#include <ctime>
#include <exception>
#include <span>
#include <string>
#include <vector>

namespace {

using scene_t = photon::scene<photon::sphere, photon::plane>;

/// A stage's processor seconds in a renderer's profile.
struct stages {
    double camera = 0, grid = 0, photons = 0, merge = 0, update = 0;
    static stages of(const photon::sppm_profile& p) {
        return {p.camera.cpu, p.grid.cpu, p.photons.cpu, p.merge.cpu, p.update.cpu};
    }
    stages operator-(const stages& o) const {
        return {camera - o.camera, grid - o.grid, photons - o.photons, merge - o.merge, update - o.update};
    }
    stages& operator+=(const stages& o) {
        camera += o.camera, grid += o.grid, photons += o.photons, merge += o.merge, update += o.update;
        return *this;
    }
};

int run(int argc, char** argv) {
    int iterations = 40, skip = 8, width = 160, height = 120;
    bool again = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--again") {
            again = true;
        } else if (a == "--film" && i + 2 < argc) {
            width = std::stoi(argv[++i]);
            height = std::stoi(argv[++i]);
        } else if ((a == "--iterations" || a == "--skip") && i + 1 < argc) {
            const int v = std::stoi(argv[++i]);
            (a == "--iterations" ? iterations : skip) = v;
        } else {
            std::fprintf(stderr, "usage: sppm-shard-probe [--iterations N] [--skip K] [--again] [--film W H]\n");
            return 2;
        }
    }
    if (iterations < 1 || skip < 0 || skip >= iterations) {
        std::fprintf(stderr, "sppm-shard-probe: need 0 <= skip < iterations\n");
        return 2;
    }
    if (width < 1 || height < 2) {
        std::fprintf(stderr, "sppm-shard-probe: --film needs a width >= 1 and a height >= 2 (a row a rank)\n");
        return 2;
    }
    const auto scene = photon::make_scene<scene_t>(photon::read_scene_file(PHOTON_SCENES_DIR "/mirror-caustic.txt"));
    photon::sppm_options o;
    o.photons_per_iteration = 100'000;
    o.initial_radius = 0.1;
    photon::render_options s;
    s.width = width;
    s.height = height;
    s.threads = 1;
    photon::sppm_renderer<scene_t> one(scene, *scene.view(), o, s), a(scene, *scene.view(), o, s), b(scene, *scene.view(), o, s);
    const photon::sppm_share sa{0, 2}, sb{1, 2};
    stages plain, rank0, rank1;
    double first = 0, second = 0; // --again: rank 0's photon stage after rank 1's work, then at once
    double encode_camera[2] = {0, 0}, encode_photons[2] = {0, 0}; // each rank's, outside its stages
    // Processor seconds of trace(), less what its stage `stage` (a profile's seconds) counted.
    const auto outside = [](auto&& trace, auto&& stage) {
        const double s0 = stage();
        const std::clock_t c0 = std::clock();
        trace();
        return double(std::clock() - c0) / CLOCKS_PER_SEC - (stage() - s0);
    };
    for (int i = 0; i < iterations; ++i) {
        const stages p0 = stages::of(one.profile()), a0 = stages::of(a.profile()), b0 = stages::of(b.profile());
        one.iterate();
        // The parts are the renderers' own buffers, valid until their next trace: no copies.
        const std::vector<std::byte>* ca = nullptr;
        const std::vector<std::byte>* cb = nullptr;
        const double ea = outside([&] { ca = &a.trace_camera(sa); }, [&] { return a.profile().camera.cpu; });
        const double eb = outside([&] { cb = &b.trace_camera(sb); }, [&] { return b.profile().camera.cpu; });
        const std::span<const std::byte> camera[2] = {*ca, *cb};
        a.take_camera(camera);
        b.take_camera(camera);
        const std::vector<std::byte>* pb = nullptr;
        const double fb = outside([&] { pb = &b.trace_photons(sb); }, [&] { return b.profile().photons.cpu; });
        double t0 = a.profile().photons.cpu, t1 = t0;
        if (again) {
            (void)a.trace_photons(sa); // its bytes dropped: traced again below, the same
            t1 = a.profile().photons.cpu;
        }
        const std::vector<std::byte>* pa = nullptr;
        const double fa = outside([&] { pa = &a.trace_photons(sa); }, [&] { return a.profile().photons.cpu; });
        const std::span<const std::byte> photons[2] = {*pa, *pb};
        a.take_photons(photons);
        b.take_photons(photons);
        if (i >= skip) {
            plain += stages::of(one.profile()) - p0;
            rank0 += stages::of(a.profile()) - a0;
            if (again) rank0.photons -= a.profile().photons.cpu - t1; // the table counts the first run only
            rank1 += stages::of(b.profile()) - b0;
            encode_camera[0] += ea, encode_camera[1] += eb;
            encode_photons[0] += fa, encode_photons[1] += fb;
            if (again) {
                first += t1 - t0;
                second += a.profile().photons.cpu - t1;
            }
        }
    }
    // The ranks' pixels against the plain renderer's (each rank holds its own after the gather).
    {
        const std::vector<std::byte> sa_state = a.own_state(), sb_state = b.own_state();
        const std::span<const std::byte> state[2] = {sa_state, sb_state};
        a.take_state(state);
    }
    const bool same = a.image().pixels() == one.image().pixels();
    std::printf("iterations %d-%d, processor seconds: plain renderer | sharded rank 0 + rank 1 (ratio)\n", skip, iterations - 1);
    const auto row = [&](const char* name, double p, double r0, double r1) {
        std::printf("  %-8s %7.3f | %7.3f + %7.3f = %7.3f (%.3fx)\n", name, p, r0, r1, r0 + r1, p > 0 ? (r0 + r1) / p : 0.0);
    };
    row("camera", plain.camera, rank0.camera, rank1.camera);
    row("grid", plain.grid, rank0.grid, rank1.grid);
    row("photons", plain.photons, rank0.photons, rank1.photons);
    row("merge", plain.merge, rank0.merge, rank1.merge);
    row("update", plain.update, rank0.update, rank1.update);
    std::printf("  encoding, outside the stages (the plain renderer has none): camera parts %.3f + %.3f s, photon "
                "parts %.3f + %.3f s (written within the photon stage)\n",
                encode_camera[0], encode_camera[1], encode_photons[0], encode_photons[1]);
    if (again) {
        std::printf("rank 0's photon stage: %.3f s first in its iteration (after rank 1's work), %.3f s at once again "
                    "(%.1f %% less; %.2f ms an iteration)\n",
                    first, second, first > 0 ? 100.0 * (first - second) / first : 0.0,
                    1e3 * (first - second) / double(iterations - skip));
    }
    std::printf("the ranks' image %s the plain renderer's, bit for bit\n", same ? "equals" : "DIFFERS FROM");
    return same ? 0 : 1;
}

} // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "sppm-shard-probe: %s\n", e.what());
        return 1;
    }
}
