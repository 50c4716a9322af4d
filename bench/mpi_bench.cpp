// mpi-bench: the sharded photon pass's scaling, and this machine's MPI latency and bandwidth.
//   mpirun -n 2 mpi-bench [--scene FILE] [--caustic N] [--global N] [--repeats K] [--threads T] [--cold-heap]
// Runs under exactly 2 ranks, in one run, interleaved (baseline, ceiling, then the four shared
// passes in turns, starting one later each repeat; baseline, ...: a change of load on a shared
// machine falls on all alike):
// - baseline: rank 0 alone traces photon-shoot's keyed pass (spec bundle, N caustic + N global)
//   with no sharing (the one-process code path) while rank 1 waits without spinning;
// - the ceiling: both ranks trace the baseline's whole pass at once, sharing nothing (2 x the
//   baseline over its wall is the most 2 cores give this work here: docs/performance.md, "What two
//   cores give");
// - shared: both ranks trace the same pass, each batch shared (photon::mpi::batch_exchange), with
//   the records gathered to rank 0 only, as photon-shoot-mpi shares them (`keep_records_at_root`),
//   or sent to every rank, as photon-render-mpi shares them; and each with the batch's chunks
//   handed out as the ranks come free (photon::mpi's way) or by the speed split (the way before it,
//   for comparison);
// and prints the medians of wall time and of processor time (every rank's, MPI's polling
// included), the ratios, the bytes a rank sent per photon emitted (counted in the exchange), each
// rank's time in the exchanges (communication plus waiting for the other rank: load imbalance, or
// a rank without a core) and tickets drawn, and a ping-pong between ranks 0 and 1: the latency
// (half the round trip of 8 bytes) and the bandwidth (4 MiB messages). Every shared pass's
// photons are checked to be the baseline's (else exit 1). As photon-shoot does, every rank first
// makes its heap ready for the run's buffers (examples/warm_heap.hpp; --cold-heap: not), and the
// passes' photons are kept as the tracer returns them (a copy would be serial work on rank 0 that
// no program does).
#include <photon/io/photon_file.hpp>
#include <photon/mpi/batch_exchange.hpp>
#include <photon/mpi/environment.hpp>
#include <photon/scene/build.hpp>
#include <photon/scene/parser.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>
#include <photon/trace/tracer.hpp>

#include <mpi.h>

#include "../examples/warm_heap.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

namespace {

using scene_t = photon::scene<photon::sphere, photon::plane>;
using clock_type = std::chrono::steady_clock;

using tracer_t = photon::photon_tracer<scene_t, photon::spec_bundle>;

/// Both passes' results as the tracer returns them (kept, not copied: a copy of the records would
/// be serial work on rank 0 that no program does).
struct pass_out {
    tracer_t::storage_type caustic, global;
    std::uint64_t emitted = 0;
};

pass_out shoot(const scene_t& scene, std::size_t caustic, std::size_t global, unsigned threads,
               photon::batch_sharing* sharing) {
    tracer_t tracer(scene, {.seed = 1, .threads = threads, .streams = photon::stream_mode::keyed, .sharing = sharing});
    auto c = tracer.shoot_caustic(caustic);
    auto g = tracer.shoot_global(global);
    return {std::move(c.photons), std::move(g.photons), c.stats.emitted + g.stats.emitted};
}

bool same(const tracer_t::storage_type& a, const tracer_t::storage_type& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i].position() != b[i].position() || a[i].power() != b[i].power() ||
            a[i].direction() != b[i].direction() || a[i].surface() != b[i].surface())
            return false;
    return true;
}

/// A barrier that does not spin: the waiting rank sleeps between tests (so that it leaves the
/// core to the rank that works).
void idle_barrier() {
    MPI_Request request;
    MPI_Ibarrier(MPI_COMM_WORLD, &request);
    int done = 0;
    for (;;) {
        MPI_Test(&request, &done, MPI_STATUS_IGNORE);
        if (done) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
}

double cpu_seconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

/// Half the round trip of `bytes` between ranks 0 and 1, median of `n` (seconds).
double ping_pong(int rank, std::size_t bytes, int n) {
    std::vector<char> buffer(bytes, 'p');
    std::vector<double> half;
    for (int i = 0; i < n; ++i) {
        MPI_Barrier(MPI_COMM_WORLD);
        const auto start = clock_type::now();
        if (rank == 0) {
            MPI_Send(buffer.data(), int(bytes), MPI_CHAR, 1, 0, MPI_COMM_WORLD);
            MPI_Recv(buffer.data(), int(bytes), MPI_CHAR, 1, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        } else if (rank == 1) {
            MPI_Recv(buffer.data(), int(bytes), MPI_CHAR, 0, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            MPI_Send(buffer.data(), int(bytes), MPI_CHAR, 0, 0, MPI_COMM_WORLD);
        }
        half.push_back(std::chrono::duration<double>(clock_type::now() - start).count() / 2);
    }
    return median(half);
}

bool whole(const char* text, unsigned long long& value) {
    const char* end = text + std::strlen(text);
    const auto [at, error] = std::from_chars(text, end, value);
    return error == std::errc() && at == end && value > 0;
}

} // namespace

int main(int argc, char** argv) {
    const photon::mpi::environment mpi(argc, argv);
    const int rank = int(mpi.rank());
    std::string scene_file = PHOTON_SCENES_DIR "/airball.txt";
    unsigned long long caustic = 100'000, global = 100'000, repeats = 5, threads = 1;
    bool cold_heap = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        unsigned long long* target = a == "--caustic" ? &caustic : a == "--global" ? &global
                                   : a == "--repeats" ? &repeats : a == "--threads" ? &threads : nullptr;
        if (a == "--scene" && i + 1 < argc) {
            scene_file = argv[++i];
        } else if (a == "--cold-heap") {
            cold_heap = true;
        } else if (target != nullptr && i + 1 < argc && whole(argv[i + 1], *target) && *target <= 100'000'000) {
            ++i;
        } else {
            if (rank == 0) std::fprintf(stderr, "mpi-bench: bad argument '%s' (see the file comment)\n", a.c_str());
            return 2;
        }
    }
    if (mpi.ranks() != 2) {
        if (rank == 0) std::fprintf(stderr, "mpi-bench: run it as mpirun -n 2 (got %u ranks)\n", mpi.ranks());
        return 2;
    }
    const scene_t scene = photon::make_scene<scene_t>(photon::read_scene_file(scene_file));
    // The heap made ready as photon-shoot(-mpi) makes it on every rank (examples/warm_heap.hpp,
    // with photon-shoot's bytes a photon for text output), unless --cold-heap.
    if (!cold_heap) photon::examples::warm_heap((caustic + global) * (72 + 64 + photon::max_position_line), unsigned(threads));
    photon::mpi::batch_exchange exchange(MPI_COMM_WORLD, unsigned(threads));
    std::vector<double> base_wall, base_cpu, pair_wall;
    pass_out base;
    // The shared passes: records to rank 0 (photon-shoot-mpi) or to all (photon-render-mpi), the
    // chunks handed out as the ranks come free (photon::mpi's default) or the speed split.
    struct shared_series {
        const char* name = "";
        bool at_root = true, hand_out = true;
        std::vector<double> wall, cpu, in_exchange;
        std::uint64_t bytes = 0, rounds = 0, draws = 0;
        pass_out out;
    };
    std::vector<shared_series> shared(4);
    shared[0].name = "records to rank 0, handed out (photon-shoot-mpi)";
    shared[1].name = "records to rank 0, speed split";
    shared[2].name = "records to all, handed out (photon-render-mpi)";
    shared[3].name = "records to all, speed split";
    for (std::size_t k = 0; k < shared.size(); ++k) {
        shared[k].at_root = k < 2;
        shared[k].hand_out = k % 2 == 0;
    }
    for (unsigned long long r = 0; r < repeats; ++r) {
        MPI_Barrier(MPI_COMM_WORLD);
        base = {}; // the last repeat's photons are freed before the clock starts (also below)
        if (rank == 0) {
            const double c0 = cpu_seconds();
            const auto t0 = clock_type::now();
            base = shoot(scene, caustic, global, unsigned(threads), nullptr);
            base_wall.push_back(std::chrono::duration<double>(clock_type::now() - t0).count());
            base_cpu.push_back(cpu_seconds() - c0);
        }
        idle_barrier();
        // The ceiling: both ranks trace the whole pass alone at once, sharing nothing (one thread
        // a rank: with more, the two passes would contend for the threads' cores).
        if (threads == 1) {
            MPI_Barrier(MPI_COMM_WORLD);
            const auto t0 = clock_type::now();
            (void)shoot(scene, caustic, global, unsigned(threads), nullptr);
            MPI_Barrier(MPI_COMM_WORLD);
            pair_wall.push_back(std::chrono::duration<double>(clock_type::now() - t0).count());
        }
        // The four in turns, starting one later each repeat: none always runs first.
        for (std::size_t k = 0; k < shared.size(); ++k) {
            shared_series& run = shared[(k + r) % shared.size()];
            exchange.keep_records_at_root(run.at_root);
            exchange.hand_out_chunks(run.hand_out);
            const std::uint64_t bytes = exchange.bytes_sent(), rounds = exchange.rounds(), draws = exchange.draws();
            const double waited = exchange.seconds_in_exchange();
            run.out = {};
            MPI_Barrier(MPI_COMM_WORLD);
            const double c0 = cpu_seconds();
            const auto t0 = clock_type::now();
            run.out = shoot(scene, caustic, global, unsigned(threads), &exchange);
            MPI_Barrier(MPI_COMM_WORLD);
            run.wall.push_back(std::chrono::duration<double>(clock_type::now() - t0).count());
            double cpu = cpu_seconds() - c0, sum = 0;
            MPI_Reduce(&cpu, &sum, 1, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
            run.cpu.push_back(sum);
            run.in_exchange.push_back(exchange.seconds_in_exchange() - waited);
            run.bytes = exchange.bytes_sent() - bytes;
            run.rounds = exchange.rounds() - rounds;
            run.draws = exchange.draws() - draws;
        }
    }
    // Each series' last pass: bytes, time in the exchanges (medians) and draws, each rank's.
    struct rank_figures {
        double bytes, in_exchange, draws;
    };
    std::vector<std::array<rank_figures, 2>> figures(shared.size());
    for (std::size_t k = 0; k < shared.size(); ++k) {
        const rank_figures mine{double(shared[k].bytes), median(shared[k].in_exchange), double(shared[k].draws)};
        MPI_Gather(&mine, 3, MPI_DOUBLE, figures[k].data(), 3, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    }
    const double latency = ping_pong(rank, 8, 2000);
    const double big = double(1 << 22);
    const double bandwidth = big / ping_pong(rank, std::size_t(big), 50);
    if (rank != 0) return 0;
    for (const shared_series& run : shared)
        if (!same(base.caustic, run.out.caustic) || !same(base.global, run.out.global)) {
            std::fprintf(stderr, "mpi-bench: the shared pass's photons (%s) differ from one process's\n", run.name);
            return 1;
        }
    const double bw = median(base_wall), ceiling = threads == 1 ? 2.0 * bw / median(pair_wall) : 0.0;
    const double emitted = double(base.emitted);
    std::printf("scene %s, %llu caustic + %llu global stored, %llu photons emitted, %llu thread(s) a rank, "
                "median of %llu\n",
                scene_file.c_str(), caustic, global, static_cast<unsigned long long>(base.emitted), threads, repeats);
    std::printf("1 rank  (no sharing)  wall %.4f s  cpu %.4f s\n", bw, median(base_cpu));
    if (threads == 1)
        std::printf("ceiling: both ranks alone at once, sharing nothing: wall %.4f s; 2 x 1 rank / that = %.3fx\n",
                    median(pair_wall), ceiling);
    else
        std::printf("ceiling: measured with --threads 1 only (with %llu threads a rank, two passes at once would share "
                    "their cores)\n",
                    threads);
    for (std::size_t k = 0; k < shared.size(); ++k) {
        const shared_series& run = shared[k];
        const auto& f = figures[k];
        const double wall = median(run.wall);
        std::printf("2 ranks, %s:\n  wall %.4f s, cpu %.4f s (both ranks): speed-up %.3fx, processor time ratio %.3f",
                    run.name, wall, median(run.cpu), bw / wall, median(run.cpu) / median(base_cpu));
        if (threads == 1) std::printf(", %.0f%% of the ceiling", 100.0 * (bw / wall) / ceiling);
        std::printf("\n  bytes sent per photon emitted: rank 0 %.2f, rank 1 %.2f, all %.2f (%zu-byte records, %llu "
                    "batches)\n",
                    f[0].bytes / (emitted / 2), f[1].bytes / (emitted / 2), (f[0].bytes + f[1].bytes) / emitted,
                    sizeof(photon::photon_t), static_cast<unsigned long long>(run.rounds));
        std::printf("  time in the exchanges (waiting for the other rank included): rank 0 %.4f s, rank 1 %.4f s; "
                    "tickets drawn: %.0f and %.0f\n",
                    f[0].in_exchange, f[1].in_exchange, f[0].draws, f[1].draws);
    }
    std::printf("ping-pong rank 0 <-> 1: latency %.2f us (8 B, half round trip), bandwidth %.2f GB/s (4 MiB)\n",
                latency * 1e6, bandwidth / 1e9);
    return 0;
}
