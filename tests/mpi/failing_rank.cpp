// A rank that fails, for the mpirun tests (tests/mpi/CMakeLists.txt): the programs' cluster
// (examples/mpi_cluster.hpp) around a shared photon pass and a write at rank 0, with a failure
// injected on one rank at one point. Not a user-facing option: this program exists for the test.
//   failing_rank PHASE RANK OUT
// PHASE: none (nobody fails), start (before any collective), pass (inside a photon's path, so
// during a shared batch), after-pass (between the passes and the write), write (in rank 0's write:
// RANK must be 0), leak (nobody fails, but RANK leaks a buffer: under ASan, LeakSanitizer must
// still report our leaks with Open MPI's suppressed). PHASE-root: the same, with the records kept
// at rank 0 alone (`keep_records_at_root`, as photon-shoot-mpi shares its passes: the outcomes to
// every rank, the records gathered to rank 0 in a second collective). OUT: the file rank 0 writes
// when every rank succeeded.
// Every rank must exit non-zero with the failed rank's message, never hang, and OUT must not exist.
#include <photon/io/output_files.hpp>
#include <photon/scene/build.hpp>
#include <photon/scene/parser.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>
#include <photon/trace/tracer.hpp>

#include "mpi_cluster.hpp"

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using scene_t = photon::scene<photon::sphere, photon::plane>;

/// The tracer's global rule, but on the failing rank a photon emitted nearly straight up (+y: one
/// in a few hundred) throws at its first event.
template <class Rule>
struct fails_at {
    Rule rule;
    bool fail;
    template <class Hit, class Rng, class Sink>
    photon::event_step at_event(const photon::path_event<Hit>& e, Rng& rng, Sink& out) const {
        if (fail && e.path.bounce == 0 && e.photon.direction().y > 0.99)
            throw std::runtime_error("injected failure inside a photon path");
        return rule.at_event(e, rng, out);
    }
};

} // namespace

int main(int argc, char** argv) {
    const photon::mpi::environment mpi(argc, argv);
    photon::examples::mpi_cluster processes(mpi, "failing_rank");
    if (argc != 4) return processes.fail(2, "usage: failing_rank PHASE RANK OUT");
    std::string phase = argv[1];
    const bool at_root = phase.ends_with("-root");
    if (at_root) phase.erase(phase.size() - 5);
    const unsigned bad = static_cast<unsigned>(std::stoul(argv[2]));
    const std::string out = argv[3];
    const bool me = processes.rank() == bad;
    try {
        if (phase == "start" && me) throw std::runtime_error("injected failure at the start");
        if (phase == "leak" && me) {
            auto* leaked = new std::vector<int>(1000, 7); // deliberately never freed
            std::printf("leaked %zu ints\n", leaked->size());
        }
        const auto scene = photon::make_scene<scene_t>(photon::read_scene_file(PHOTON_SCENES_DIR "/airball.txt"));
        photon::photon_tracer<scene_t> tracer(
            scene, {.threads = 2, .streams = photon::stream_mode::keyed, .sharing = processes.sharing(2)});
        if (at_root) tracer.options().sharing->keep_records_at_root(true);
        std::vector<photon::photon_t> photons;
        const fails_at<decltype(tracer.global_policy())> policy{tracer.global_policy(), phase == "pass" && me};
        const auto stats = tracer.template trace_pass<photon::photon_t>(
            photon::photon_kind::global, 20000, policy,
            [&](std::size_t, std::vector<photon::photon_t>& r, std::uint64_t) {
                photons.insert(photons.end(), r.begin(), r.end());
            });
        // The records where the sharing puts them: at rank 0 alone in the -root mode, on every rank
        // otherwise (so a -root run that left the mode off fails here, not silently).
        const std::size_t expected = !at_root || processes.root() ? std::size_t(stats.stored) : 0;
        if (photons.size() != expected)
            throw std::runtime_error("rank " + std::to_string(processes.rank()) + " holds " +
                                     std::to_string(photons.size()) + " records, expected " + std::to_string(expected));
        if (phase == "after-pass" && me) throw std::runtime_error("injected failure after the pass");
        processes.root_writes([&] {
            if (phase == "write" && me) throw std::runtime_error("injected failure in the write");
            photon::output_files files;
            files.write(out, std::to_string(stats.stored) + " photons\n");
            files.commit();
        });
        return 0;
    } catch (const photon::sharing_failure& e) {
        return processes.failed(e);
    } catch (const std::exception& e) {
        return processes.fail(1, e.what());
    }
}
