// mpi-bench: the sharded photon pass's scaling, and this machine's MPI latency and bandwidth.
//   mpirun -n 2 mpi-bench [--scene FILE] [--caustic N] [--global N] [--repeats K] [--threads T]
// Runs under exactly 2 ranks, in one run, interleaved (baseline, ceiling, shared to all, shared, baseline, ...: a
// change of load on a shared machine falls on both alike):
// - baseline: rank 0 alone traces photon-shoot's keyed pass (spec bundle, N caustic + N global)
//   with no sharing (the one-process code path) while rank 1 waits without spinning;
// - shared: both ranks trace the same pass, each batch shared (photon::mpi::batch_exchange), the
//   records gathered to rank 0 only, as photon-shoot-mpi shares it (`keep_records_at_root`);
// - shared to all: the same, every rank receiving every record, as photon-render-mpi shares it;
// - the ceiling: both ranks trace the baseline's whole pass at once, sharing nothing (2 x the
//   baseline over its wall is the most 2 cores give this work here: docs/performance.md, "What two
//   cores give");
// and prints the medians of wall time and of processor time (every rank's, MPI's polling
// included), the ratio, the bytes a rank sent per photon emitted (counted in the exchange), and
// a ping-pong between ranks 0 and 1: the latency (half the round trip of 8 bytes) and the
// bandwidth (4 MiB messages); and each rank's time in the exchanges (communication plus waiting
// for the other rank: load imbalance, or a rank without a core). Both passes' photons are checked to be the same (else exit 1).
#include <photon/mpi/batch_exchange.hpp>
#include <photon/mpi/environment.hpp>
#include <photon/scene/build.hpp>
#include <photon/scene/parser.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>
#include <photon/trace/tracer.hpp>

#include <mpi.h>

#include <algorithm>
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

struct pass_out {
    std::vector<photon::photon_t> caustic, global;
    std::uint64_t emitted = 0;
};

pass_out shoot(const scene_t& scene, std::size_t caustic, std::size_t global, unsigned threads,
               photon::batch_sharing* sharing) {
    photon::photon_tracer<scene_t, photon::spec_bundle> tracer(
        scene, {.seed = 1, .threads = threads, .streams = photon::stream_mode::keyed, .sharing = sharing});
    auto c = tracer.shoot_caustic(caustic);
    auto g = tracer.shoot_global(global);
    pass_out out;
    out.caustic.assign(c.photons.begin(), c.photons.end());
    out.global.assign(g.photons.begin(), g.photons.end());
    out.emitted = c.stats.emitted + g.stats.emitted;
    return out;
}

bool same(const std::vector<photon::photon_t>& a, const std::vector<photon::photon_t>& b) {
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
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        unsigned long long* target = a == "--caustic" ? &caustic : a == "--global" ? &global
                                   : a == "--repeats" ? &repeats : a == "--threads" ? &threads : nullptr;
        if (a == "--scene" && i + 1 < argc) {
            scene_file = argv[++i];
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
    photon::mpi::batch_exchange exchange(MPI_COMM_WORLD, unsigned(threads));
    std::vector<double> base_wall, base_cpu, pair_wall, shared_wall, shared_cpu, all_wall, all_cpu;
    pass_out base, shared, to_all;
    std::uint64_t bytes_before = 0, rounds = 0;
    std::vector<double> exchange_seconds;
    for (unsigned long long r = 0; r < repeats; ++r) {
        MPI_Barrier(MPI_COMM_WORLD);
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
        // Every record to every rank (photon-render-mpi's sharing).
        {
            exchange.keep_records_at_root(false);
            MPI_Barrier(MPI_COMM_WORLD);
            const double c0 = cpu_seconds();
            const auto t0 = clock_type::now();
            to_all = shoot(scene, caustic, global, unsigned(threads), &exchange);
            MPI_Barrier(MPI_COMM_WORLD);
            all_wall.push_back(std::chrono::duration<double>(clock_type::now() - t0).count());
            double cpu = cpu_seconds() - c0, sum = 0;
            MPI_Reduce(&cpu, &sum, 1, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
            all_cpu.push_back(sum);
        }
        // The records to rank 0 only (photon-shoot-mpi's sharing).
        exchange.keep_records_at_root(true);
        bytes_before = exchange.bytes_sent();
        const double waited_before = exchange.seconds_in_exchange();
        const std::uint64_t rounds_before = exchange.rounds();
        MPI_Barrier(MPI_COMM_WORLD);
        const double c0 = cpu_seconds();
        const auto t0 = clock_type::now();
        shared = shoot(scene, caustic, global, unsigned(threads), &exchange);
        MPI_Barrier(MPI_COMM_WORLD);
        const double wall = std::chrono::duration<double>(clock_type::now() - t0).count();
        double cpu = cpu_seconds() - c0, sum = 0;
        MPI_Reduce(&cpu, &sum, 1, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
        exchange_seconds.push_back(exchange.seconds_in_exchange() - waited_before);
        rounds = exchange.rounds() - rounds_before;
        shared_wall.push_back(wall);
        shared_cpu.push_back(sum);
    }
    // Bytes of one shared pass, each rank's and in all.
    const double mine = double(exchange.bytes_sent() - bytes_before);
    double sent[2] = {0, 0}, in_exchange[2] = {0, 0};
    MPI_Gather(&mine, 1, MPI_DOUBLE, sent, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    const double my_exchange = median(exchange_seconds);
    MPI_Gather(&my_exchange, 1, MPI_DOUBLE, in_exchange, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    const double latency = ping_pong(rank, 8, 2000);
    const double big = double(1 << 22);
    const double bandwidth = big / ping_pong(rank, std::size_t(big), 50);
    if (rank != 0) return 0;
    if (!same(base.caustic, shared.caustic) || !same(base.global, shared.global) ||
        !same(base.caustic, to_all.caustic) || !same(base.global, to_all.global)) {
        std::fprintf(stderr, "mpi-bench: the shared pass's photons differ from one process's\n");
        return 1;
    }
    const double bw = median(base_wall), sw = median(shared_wall);
    std::printf("scene %s, %llu caustic + %llu global stored, %llu photons emitted, %llu thread(s) a rank, "
                "median of %llu\n",
                scene_file.c_str(), caustic, global, static_cast<unsigned long long>(shared.emitted), threads, repeats);
    std::printf("1 rank  (no sharing)  wall %.4f s  cpu %.4f s\n", bw, median(base_cpu));
    std::printf("2 ranks (shared, records to rank 0: photon-shoot-mpi)  wall %.4f s  cpu %.4f s (both ranks)\n", sw,
                median(shared_cpu));
    std::printf("2 ranks (shared, records to all: photon-render-mpi)   wall %.4f s  cpu %.4f s (both ranks)\n",
                median(all_wall), median(all_cpu));
    std::printf("speed-up 2 ranks / 1 rank: %.3fx (wall); processor time ratio %.3f (records to all: %.3fx, %.3f)\n",
                bw / sw, median(shared_cpu) / median(base_cpu), bw / median(all_wall),
                median(all_cpu) / median(base_cpu));
    if (threads == 1) {
        const double ceiling = 2.0 * bw / median(pair_wall);
        std::printf("ceiling: both ranks alone at once, sharing nothing: wall %.4f s; 2 x 1 rank / that = %.3fx; the "
                    "speed-up is %.0f%% of it\n",
                    median(pair_wall), ceiling, 100.0 * (bw / sw) / ceiling);
    } else {
        std::printf("ceiling: measured with --threads 1 only (with %llu threads a rank, two passes at once would share "
                    "their cores)\n",
                    threads);
    }
    std::printf("bytes sent per photon emitted (records to rank 0): rank 0 %.2f, rank 1 %.2f, all %.2f (%zu-byte "
                "records, %llu batches a rank)\n",
                sent[0] / (double(shared.emitted) / 2), sent[1] / (double(shared.emitted) / 2),
                (sent[0] + sent[1]) / double(shared.emitted), sizeof(photon::photon_t),
                static_cast<unsigned long long>(rounds));
    std::printf("time in the exchanges (median, waiting for the other rank included): rank 0 %.4f s, rank 1 "
                "%.4f s, of %.4f s\n",
                in_exchange[0], in_exchange[1], sw);
    std::printf("ping-pong rank 0 <-> 1: latency %.2f us (8 B, half round trip), bandwidth %.2f GB/s (4 MiB)\n",
                latency * 1e6, bandwidth / 1e9);
    return 0;
}
