// photon-shoot: the assignment's main job. Reads a scene, shoots caustic and global photons,
// writes DIR/{caustic,global,photons}.txt (one photon a line, `x y z`; with --format ply or both,
// .ply: binary PLY with power, direction and surface) and the three pictures
// DIR/{caustic,global,photons}.png seen from the scene's camera, and prints what happened.
// Exit status: 0 done, 2 bad scene or argument (found before any tracing; nothing written), 1 any
// other failure (nothing left behind either: no photon file, no folder the run made).
// --policy jensen writes Jensen's photon maps instead: DIR/{caustic,global}-map.txt and .png.
// --threads N traces on N threads (default: all cores) with keyed random streams; the spec policy
// on one thread draws from the assignment's single srand(seed) sequence instead (see tracer.hpp).
// photon-shoot-mpi is this program with main_mpi.cpp's main (photon-shoot: main_local.cpp's, no
// MPI): under `mpirun -n R` the ranks share every keyed batch (trace/batch_sharing.hpp) and rank 0
// alone writes, after every rank succeeded: the same bytes as one process (examples/cluster.hpp).
#include <photon/core/progress.hpp>
#include <photon/io/deposit_file.hpp>
#include <photon/io/output_folder.hpp>
#include <photon/io/output_plan.hpp>
#include <photon/io/photon_files.hpp>
#include <photon/photon.hpp>
#include <photon/trace/jensen.hpp>

#include "arguments.hpp"
#include "cluster.hpp"
#include "phase_times.hpp"
#include "png.hpp"
#include "warm_heap.hpp"
#ifdef PHOTON_SHOOT_WITH_MESH
#include <photon/mesh/mesh.hpp>
#endif

#include <CLI/CLI.hpp>
#include <stb_image_write.h>

#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <string>
#include <system_error>
#include <type_traits>
#include <unistd.h> // isatty

namespace {

struct settings {
    std::string scene;
    std::size_t caustic = 250'000;
    std::size_t global = 250'000;
    std::string policy = "spec";
    std::uint64_t seed = 1;
    int max_bounce = 5;
    std::string out = "out";
    bool lenient = false;
    unsigned threads = photon::hardware_threads();
    std::string streams = "auto";
    std::string format = "txt";
    bool progress = true;
    bool timings = false;
};

#ifdef PHOTON_SHOOT_WITH_MESH
using scene_type = photon::scene<photon::sphere, photon::plane, photon::mesh>;
using scene_grammar = photon::mesh_scene_grammar; // the reader knows `mesh` blocks
#else
using scene_type = photon::scene<photon::sphere, photon::plane>;
using scene_grammar = photon::core_scene_grammar;
#endif

void print_stats(const photon::pass_stats& s, double seconds) {
    const char* kind = s.kind == photon::photon_kind::caustic ? "caustic" : "global";
    if (s.skipped) {
        std::printf("%-8s skipped: %s\n", kind, s.note.c_str());
        return;
    }
    std::printf("%-8s %zu stored of %zu requested, %llu emitted, in %.2f s\n", kind, s.stored,
                s.requested, static_cast<unsigned long long>(s.emitted), seconds);
    std::printf("%-8s discarded %llu: %llu escaped, %llu bounce limit, %llu opaque first hit",
                "", static_cast<unsigned long long>(s.discarded()),
                static_cast<unsigned long long>(s.escaped), static_cast<unsigned long long>(s.bounce_limit),
                static_cast<unsigned long long>(s.opaque_first_hit));
    if (s.non_finite > 0) std::printf(", %llu non-finite", static_cast<unsigned long long>(s.non_finite));
    std::printf("\n");
    if (s.gave_up) std::printf("%-8s warning: %s\n", "", s.note.c_str());
}

template <class Bundle>
int run(const scene_type& scene, const settings& how, photon::examples::cluster& processes,
        photon::examples::phase_log& phases) {
    using clock = std::chrono::steady_clock;
    const photon::stream_mode streams = how.streams == "keyed"        ? photon::stream_mode::keyed
                                        : how.streams == "sequential" ? photon::stream_mode::sequential
                                                                      : photon::stream_mode::automatic;
    // The bar goes to stderr only when it is a terminal, and shows only after a second.
    photon::progress_bar bar(stderr, how.progress && isatty(fileno(stderr)) == 1);
    photon::photon_tracer<scene_type, Bundle> tracer(
        scene, {.seed = how.seed,
                .max_bounce = how.max_bounce,
                .threads = how.threads,
                .streams = streams,
                .progress = [&bar](const photon::progress_report& r) {
                    bar.update(r.kind == photon::photon_kind::caustic ? "caustic" : "global",
                               r.requested > 0 ? double(r.stored) / double(r.requested) : 1.0);
                },
                .sharing = processes.sharing(how.threads == 0 ? photon::hardware_threads() : how.threads)});
    if (processes.ranks() > 1)
        std::printf("processes: %u ranks%s\n", processes.ranks(),
                    tracer.streams() == photon::stream_mode::keyed
                        ? " share every batch of photons"
                        : " each trace every photon (sequential streams cannot be shared: --streams keyed shares them)");
    if (tracer.streams() == photon::stream_mode::sequential) {
        std::printf("random streams: sequential, one srand(%llu) sequence as in the assignment, on 1 thread%s\n",
                    static_cast<unsigned long long>(how.seed),
                    tracer.thread_count() > 1 ? " (sequential streams cannot be split; --threads ignored)" : "");
    } else {
        std::printf("random streams: keyed by (seed %llu, light, photon index), on %u thread%s: the same "
                    "photons for any --threads%s\n",
                    static_cast<unsigned long long>(how.seed), tracer.thread_count(),
                    tracer.thread_count() == 1 ? "" : "s",
                    std::is_same_v<typename Bundle::rng, photon::spec_rand>
                        ? " (not the assignment's single srand sequence: --threads 1 gives that)"
                        : "");
    }
    // Rank 0 alone writes the photons: the other ranks need only the outcomes to stop alike, so
    // their records go to rank 0 and no rank receives or copies records it will not use.
    if (photon::batch_sharing* sharing = tracer.options().sharing) sharing->keep_records_at_root(true);
    phases.mark("tracer set-up");

    auto start = clock::now();
    const auto caustic = tracer.shoot_caustic(how.caustic);
    const double caustic_seconds = std::chrono::duration<double>(clock::now() - start).count();
    bar.finish();
    phases.mark("caustic pass");
    print_stats(caustic.stats, caustic_seconds);
    start = clock::now();
    const auto global = tracer.shoot_global(how.global);
    const double global_seconds = std::chrono::duration<double>(clock::now() - start).count();
    bar.finish();
    phases.mark("global pass");
    print_stats(global.stats, global_seconds);

    // Photon files and pictures, made in parallel (output_plan: each job into its own buffer,
    // the bytes independent of the threads) and put in place all or nothing. The pictures are the
    // longest jobs: added first, so the photon files' chunks fill in around them.
    processes.root_writes([&] { // every rank has succeeded: rank 0 writes
        start = clock::now();
        const std::filesystem::path dir(how.out);
        std::filesystem::create_directories(dir);
        const unsigned output_threads = how.threads == 0 ? photon::hardware_threads() : how.threads;
        if (!scene.view()) std::printf("note: the scene has no camera; the pictures use the default one\n");
        const photon::camera view = scene.view().value_or(photon::camera{});
        std::vector<photon::dvec3> colours;
        for (const auto& s : scene.surfaces()) colours.push_back(photon::display_colour(scene.materials()[s.material]));
        // Pictures through the scene's camera: each photon in its surface's colour; in the picture of
        // both kinds, caustic photons in gold so the focus stands out.
        const auto by_surface = [&](const photon::photon_t& p) {
            return p.surface() < colours.size() ? colours[p.surface()] : photon::dvec3(1.0);
        };
        const auto gold = [](const photon::photon_t&) { return photon::dvec3(1.0, 0.8, 0.25); };
        photon::output_plan plan;
        const auto picture = [&](const std::string& name, bool with_global, bool with_caustic) {
            const auto id = plan.add_piece([&, with_global, with_caustic](photon::output_piece& piece) {
                photon::photon_picture image(view);
                if (with_global) image.add_all(global.photons, by_surface);
                if (with_caustic && with_global) image.add_all(caustic.photons, gold);
                else if (with_caustic) image.add_all(caustic.photons, by_surface);
                photon::examples::append_png(image.render(), piece);
            });
            plan.add_file(dir / (name + ".png"), {id});
        };
        picture("photons", true, true);
        picture("caustic", false, true);
        picture("global", true, false);
        photon::add_photon_files(plan, dir, caustic.photons, global.photons,
                                 {.text = how.format != "ply",
                                  .ply = how.format != "txt",
                                  .comments = {"photon-shoot " + how.scene + ", seed " + std::to_string(how.seed) +
                                               ", policy " + how.policy + ", " +
                                               (tracer.streams() == photon::stream_mode::keyed ? "keyed" : "sequential") +
                                               " streams, max bounce " + std::to_string(how.max_bounce)}});
        photon::output_files files;
        phases.mark("output: plan");
        plan.make(output_threads);
        phases.mark("output: pieces");
        plan.write(files, output_threads);
        phases.mark("output: file writes");
        files.commit();
        phases.mark("output: commit");
        const double write_seconds = std::chrono::duration<double>(clock::now() - start).count();
        const char* written = how.format == "txt" ? ".txt" : how.format == "ply" ? ".ply" : ".txt, .ply";
        std::printf("wrote %s/{caustic,global,photons}%s and .png in %.2f s on %u thread%s\n", how.out.c_str(), written,
                    write_seconds, output_threads, output_threads == 1 ? "" : "s");
    });
    return 0;
}

/// --policy jensen: the physical pass by the BSDF, Jensen's two photon maps (trace/jensen.hpp)
/// written as deposit files DIR/{caustic,global}-map.txt, and their deposits drawn through the
/// camera as DIR/{caustic,global}-map.png. --caustic and --global count deposits.
int run_jensen(const scene_type& scene, const settings& how, photon::examples::cluster& processes) {
    using clock = std::chrono::steady_clock;
    for (const auto& w : photon::energy_warnings(scene.materials())) std::fprintf(stderr, "warning: %s\n", w.c_str());
    const photon::jensen_tracer tracer(
        scene, {.seed = how.seed,
                .max_bounce = how.max_bounce,
                .threads = how.threads,
                .sharing = processes.sharing(how.threads == 0 ? photon::hardware_threads() : how.threads)});
    std::printf("random streams: keyed by (seed %llu, light, photon index), on %u thread%s: the same maps for any "
                "--threads\n",
                static_cast<unsigned long long>(how.seed), how.threads == 0 ? photon::hardware_threads() : how.threads,
                how.threads == 1 ? "" : "s");
    std::vector<photon::jensen_result> maps;
    for (const photon::photon_kind which : {photon::photon_kind::caustic, photon::photon_kind::global}) {
        const auto start = clock::now();
        maps.push_back(which == photon::photon_kind::caustic ? tracer.shoot_caustic(how.caustic)
                                                            : tracer.shoot_global(how.global));
        const double seconds = std::chrono::duration<double>(clock::now() - start).count();
        const photon::pass_stats& s = maps.back().stats;
        const char* kind = which == photon::photon_kind::caustic ? "caustic" : "global";
        if (s.skipped) {
            std::printf("%-8s skipped: %s\n", kind, s.note.c_str());
            continue;
        }
        photon::dvec3 total(0.0);
        for (const auto& d : maps.back().deposits) total += photon::dvec3(d.power);
        std::printf("%-8s map: %zu deposits of %zu requested from %llu photons emitted, in %.2f s; total power "
                    "%.6g %.6g %.6g W\n",
                    kind, s.stored, s.requested, static_cast<unsigned long long>(s.emitted), seconds, total.x,
                    total.y, total.z);
        std::printf("%-8s paths ended: %llu absorbed, %llu escaped, %llu bounce limit", "",
                    static_cast<unsigned long long>(s.absorbed), static_cast<unsigned long long>(s.escaped),
                    static_cast<unsigned long long>(s.bounce_limit));
        if (s.non_finite > 0) std::printf(", %llu non-finite", static_cast<unsigned long long>(s.non_finite));
        std::printf("\n");
        if (s.gave_up) std::printf("%-8s warning: %s\n", "", s.note.c_str());
    }
    processes.root_writes([&] { // every rank has succeeded: rank 0 writes
        const std::filesystem::path dir(how.out);
        std::filesystem::create_directories(dir);
        photon::output_files files;
        const photon::camera view = scene.view().value_or(photon::camera{});
        std::vector<photon::dvec3> colours;
        for (const auto& s : scene.surfaces()) colours.push_back(photon::display_colour(scene.materials()[s.material]));
        const char* names[] = {"caustic-map", "global-map"};
        for (std::size_t k = 0; k < 2; ++k) {
            files.write(dir / (std::string(names[k]) + ".txt"), photon::deposit_text(maps[k].deposits));
            photon::photon_picture picture(view);
            for (const auto& d : maps[k].deposits)
                picture.add(d.position, d.surface < colours.size() ? colours[d.surface] : photon::dvec3(1.0));
            files.write(dir / (std::string(names[k]) + ".png"), photon::examples::png_bytes(picture.render()));
        }
        files.commit();
        std::printf("wrote %s/{caustic,global}-map.txt and .png\n", how.out.c_str());
    });
    return 0;
}

} // namespace


const char* const photon::examples::program_name = "photon-shoot";

/// The program (the former main), on the processes main_local.cpp or main_mpi.cpp gives it.
static int run_program(int argc, char** argv, photon::examples::cluster& processes) {
    photon::examples::phase_log phases;
    settings how;
    CLI::App app{"Shoots caustic and global photons through a scene (the photon pass of the "
                 "photon-mapping assignment) and writes photon files and pictures."};
    app.add_option("scene", how.scene, "scene file (e.g. scenes/airball.txt)")->required();
    constexpr std::size_t most_photons = 1'000'000'000; // 80 GB of photons: surely a typo
    app.add_option("--caustic", how.caustic, "caustic photons to store")
        ->check(photon::examples::whole_number(most_photons))
        ->capture_default_str();
    app.add_option("--global", how.global, "global photons to store")
        ->check(photon::examples::whole_number(most_photons))
        ->capture_default_str();
    app.add_option("--policy", how.policy, "policy bundle: spec (the assignment), physical, or jensen (photon maps by the BSDF)")
        ->check(CLI::IsMember({"spec", "physical", "jensen"}))
        ->capture_default_str();
    app.add_option("--seed", how.seed, "random seed (spec: the srand seed)")
        ->check(photon::examples::whole_number(std::numeric_limits<std::uint64_t>::max()))
        ->capture_default_str();
    app.add_option("--max-bounce", how.max_bounce, "discard paths with more bounces")
        ->check(photon::examples::whole_number(1000))
        ->capture_default_str();
    app.add_option("--out", how.out, "output folder (made if missing; checked before tracing)")
        ->capture_default_str();
    app.add_flag("--lenient", how.lenient, "skip unknown words in the scene with a warning");
    app.add_option("--threads", how.threads, "threads to trace on (0: all cores); keyed photons do not depend on it")
        ->check(photon::examples::whole_number(4096))
        ->capture_default_str();
    app.add_option("--streams", how.streams,
                   "random streams: auto (spec on 1 thread: one srand sequence; otherwise keyed), "
                   "sequential (one sequence, 1 thread) or keyed (per photon, any threads)")
        ->check(CLI::IsMember({"auto", "sequential", "keyed"}))
        ->capture_default_str();
    app.add_option("--format", how.format,
                   "photon files: txt (the spec's 'x y z' lines), ply (binary PLY: position, power, "
                   "direction, surface) or both")
        ->check(CLI::IsMember({"txt", "ply", "both"}))
        ->capture_default_str();
    app.add_flag("--timings", how.timings,
                 "print each phase's wall-clock and processor time at the end (docs/performance.md)");
    app.add_flag("--no-progress", [&how](std::int64_t) { how.progress = false; },
                 "no progress bar (it is shown on a terminal only, after a second)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int status = app.exit(e); // prints help (0) or the error
        return status == 0 ? 0 : 2;
    }
    // The output folder before any work: a bad --out is an argument error, not a failed run.
    // (Every rank asks, so that a rank that is refused meets the others at their next collective.)
    if (const auto problem = photon::output_folder_problem(how.out)) return processes.fail(2, "--out: " + *problem);
    // Removed again if the run fails; only rank 0 makes folders.
    const auto made = processes.root() ? photon::missing_folders(how.out) : std::vector<std::filesystem::path>{};
    phases.mark("start-up, arguments");

    // Jensen's paths end by Russian roulette: the spec's 5-bounce cut would drop power.
    if (how.policy == "jensen" && app.count("--max-bounce") == 0) how.max_bounce = 50;
    try {
        const auto description = photon::read_scene_file<scene_grammar>(how.scene, {.lenient = how.lenient});
        for (const auto& w : description.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
        const auto scene = photon::make_scene<scene_type>(description);
        phases.mark("scene read");
#ifdef PHOTON_SHOOT_WITH_MESH
        for (const auto& w : photon::mesh_warnings(scene)) std::fprintf(stderr, "%s\n", w.c_str());
#endif
        if (scene.lights().empty())
            throw photon::parse_error({how.scene, 0, 0}, "the scene has no light: there is nothing to shoot");
        if (how.policy == "jensen") return run_jensen(scene, how, processes);
        // The run's big buffers, per photon: its storage (~72 bytes), a pass's records and the
        // batch's copy of them (64 over both passes), room for its text line (75); the PLY records
        // are packed as they are written (photon_files.hpp) and need none.
        const std::size_t bytes_each = 72 + 64 + (how.format != "ply" ? photon::max_position_line : 0);
        photon::examples::warm_heap((how.caustic + how.global) * bytes_each,
                                    how.threads == 0 ? photon::hardware_threads() : how.threads);
        phases.mark("warm heap");
        const int status = how.policy == "spec" ? run<photon::spec_bundle>(scene, how, processes, phases)
                                                : run<photon::physical_bundle>(scene, how, processes, phases);
        phases.mark("free photons");
        if (how.timings) phases.print(stdout);
        return status;
    } catch (const photon::sharing_failure& e) { // another rank failed (or this one, told back)
        photon::remove_empty_folders(made);
        return processes.failed(e);
    } catch (const photon::parse_error& e) {
        photon::remove_empty_folders(made);
        return processes.fail(2, e.what());
    } catch (const std::exception& e) {
        photon::remove_empty_folders(made);
        return processes.fail(1, e.what());
    }
}

int photon::examples::program_main(int argc, char** argv, cluster& processes) {
    return run_program(argc, argv, processes);
}
