// photon-render: an image of a scene from Jensen's photon maps (render/photon_map_renderer.hpp).
// Reads a scene, shoots the caustic and global maps, renders the camera's film (direct light by
// shadow rays, caustics from the caustic map, indirect light by final gathering over the global
// map, or --preview: the global map read at the hit; or --method light-trace: a light-traced
// reference, render/light_tracer.hpp, --photons a light), and writes FILE: a linear HDR image, OpenEXR
// (.exr, 32-bit float RGB) when built with OpenEXR, else PFM (.pfm; either name picks the format),
// plus FILE with the extension .png: the image scaled by 2^exposure and sRGB-encoded (--exposure;
// auto maps the mean luminance of the lit pixels to 0.18). Prints the time of each stage; shows a
// progress bar on a terminal.
// Every argument is checked before any work; nothing is written on failure and never half a file
// (io/output_files.hpp). Exit status: 0 done, 2 bad scene or argument, 1 any other failure.
// photon-render-mpi is this program with main_mpi.cpp's main (photon-render: main_local.cpp's,
// no MPI): under `mpirun -n R`, --method
// photon-map shares the photon passes among the ranks (trace/batch_sharing.hpp; every rank builds
// the same maps), each rank renders its share of the rows, rank 0 gathers them in row order and
// alone writes, after every rank succeeded: the same image bits as one process (examples/cluster.hpp).
// --method sppm shares every iteration: each rank traces its rows and photon batches, and the ranks
// exchange them so that every rank merges the same splats in the same order (render/sppm_shard.hpp).
// --method light-trace is not shared yet: every rank computes the whole image, rank 0 writes.
#include <photon/core/progress.hpp>
#include <photon/io/hdr_image.hpp>
#include <photon/io/output_files.hpp>
#include <photon/photon.hpp>
#include <photon/render/photon_map_renderer.hpp>
#include <photon/render/light_tracer.hpp>
#include <photon/render/sppm.hpp>
#include <photon/render/sppm_shard.hpp>
#ifdef PHOTON_RENDER_WITH_OPENEXR
#include <photon/io/exr_image.hpp>
#endif

#include "arguments.hpp"
#include "cluster.hpp"
#include "png.hpp"

#include <CLI/CLI.hpp>
#include <stb_image_write.h>

#include <chrono>
#include <tuple>
#include <limits>
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h> // isatty

namespace {

using scene_type = photon::scene<photon::sphere, photon::plane>;
using clock_type = std::chrono::steady_clock;

#ifdef PHOTON_RENDER_WITH_OPENEXR
constexpr bool with_exr = true;
#else
constexpr bool with_exr = false;
#endif

struct settings {
    std::string scene;
    std::string out = with_exr ? "render.exr" : "render.pfm";
    std::string method = "photon-map";
    std::string filter = "cone";
    std::string exposure = "auto";
    bool preview = false;
    bool lenient = false;
    bool progress = true;
    int width = 0, height = 0;
    photon::photon_map_options map;
    photon::light_trace_options trace;
    photon::sppm_options sppm;
    int checkpoint = 0; // sppm: write the image every K iterations (0: only at the end and on Ctrl-C)
    photon::render_options shared;
};

/// A bad argument: exit 2 before any work.
struct bad_argument : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Refuses an output path that cannot be written, by writing and removing a probe beside it.
void check_writable(const std::filesystem::path& target, const char* option) {
    std::error_code e;
    if (std::filesystem::is_directory(target, e))
        throw bad_argument(std::string(option) + ": " + target.string() + " is a folder");
    std::filesystem::path probe = target;
    probe += ".partial";
    {
        std::ofstream f(probe, std::ios::binary);
        if (!f) throw bad_argument(std::string(option) + ": cannot write " + target.string());
    }
    std::filesystem::remove(probe, e);
}

/// Set by SIGINT (Ctrl-C); SPPM checks it between iterations, writes its last complete image and stops.
volatile std::sig_atomic_t interrupted = 0;
extern "C" void on_interrupt(int) { interrupted = 1; }

double seconds_since(clock_type::time_point start) {
    return std::chrono::duration<double>(clock_type::now() - start).count();
}

} // namespace

const char* const photon::examples::program_name = "photon-render";

/// The program (the former main), on the processes main_local.cpp or main_mpi.cpp gives it.
static int run_program(int argc, char** argv, photon::examples::cluster& processes) {
    settings how;
    CLI::App app{"Renders a scene from Jensen's photon maps and writes a linear HDR image (EXR or PFM) and a PNG."};
    app.add_option("scene", how.scene, "scene file (e.g. scenes/cornell-glass.txt)")->required();
    app.add_option("--out", how.out,
                   with_exr ? "HDR image: .exr (OpenEXR, float RGB) or .pfm; a .png beside it"
                            : "HDR image: .pfm (this build has no OpenEXR); a .png beside it")
        ->capture_default_str();
    app.add_option("--method", how.method, "photon-map (Jensen's two passes), sppm (progressive) or light-trace (a reference)")
        ->check(CLI::IsMember({"photon-map", "sppm", "light-trace"}))
        ->capture_default_str();
    constexpr std::size_t most_photons = 1'000'000'000;
    app.add_option("--caustic", how.map.caustic_photons, "caustic map deposits")
        ->check(CLI::Range(std::size_t(0), most_photons))
        ->capture_default_str();
    app.add_option("--global", how.map.global_photons, "global map deposits")
        ->check(CLI::Range(std::size_t(1), most_photons))
        ->capture_default_str();
    app.add_option("--k", how.map.k, "deposits each radiance estimate gathers")
        ->check(CLI::Range(std::size_t(1), std::size_t(100'000)))
        ->capture_default_str();
    app.add_option("--max-radius", how.map.max_radius, "largest gathering radius r_max (scene units)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--filter", how.filter, "density filter: box, cone (Jensen's, k_c 1.1) or simpson")
        ->check(CLI::IsMember({"box", "cone", "simpson"}))
        ->capture_default_str();
    app.add_option("--gather", how.map.gather_rays, "final-gathering rays at each first diffuse hit")
        ->check(CLI::Range(1, 100'000))
        ->capture_default_str();
    app.add_flag("--preview", how.preview, "read the global map at the hit instead of gathering (fast, blotchy)");
    app.add_option("--spp", how.shared.samples_per_pixel, "jittered camera rays a pixel")
        ->check(CLI::Range(1, 1'000'000))
        ->capture_default_str();
    app.add_option("--depth", how.map.max_depth, "mirror and glass events followed from the camera")
        ->check(CLI::Range(0, 1000))
        ->capture_default_str();
    app.add_option("--max-bounce", how.map.max_bounce, "photon paths end after this many events")
        ->check(CLI::Range(0, 100'000))
        ->capture_default_str();
    app.add_option("--photons", how.trace.photons, "light-trace: photons emitted by each light")
        ->check(CLI::Range(std::uint64_t(2), std::uint64_t(100'000'000'000)))
        ->capture_default_str();
    app.add_option("--iterations", how.sppm.iterations, "sppm: iterations (camera pass + photon pass each)")
        ->check(CLI::Range(1, 100'000'000))
        ->capture_default_str();
    app.add_option("--photons-per-iteration", how.sppm.photons_per_iteration, "sppm: photons emitted per iteration")
        ->check(CLI::Range(std::size_t(1), most_photons))
        ->capture_default_str();
    app.add_option("--radius", how.sppm.initial_radius, "sppm: initial gathering radius of every pixel (scene units)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--alpha", how.sppm.alpha, "sppm: fraction of new photons kept per iteration (2/3)")
        ->check(CLI::Range(1e-9, 1.0))
        ->capture_default_str();
    app.add_option("--batch", how.sppm.batch_size,
                   "sppm: photons a batch, the unit of work handed to threads and ranks (does not change the image)")
        ->check(CLI::Range(std::size_t(1), most_photons))
        ->capture_default_str();
    app.add_option("--checkpoint", how.checkpoint,
                   "sppm: write the image so far every K iterations (0: at the end only; always on Ctrl-C)")
        ->check(CLI::Range(0, 100'000'000))
        ->capture_default_str();
    app.add_option("--width", how.width, "film width (default: the camera's pixeldim)")->check(CLI::Range(2, 16384));
    app.add_option("--height", how.height, "film height (default: the camera's pixeldim)")->check(CLI::Range(2, 16384));
    app.add_option("--exposure", how.exposure, "PNG exposure in stops, or auto (mean lit luminance to 0.18)")
        ->capture_default_str();
    app.add_option("--seed", how.shared.seed, "random seed")
        ->check(photon::examples::whole_number(std::numeric_limits<std::uint64_t>::max()))
        ->capture_default_str();
    how.shared.threads = photon::hardware_threads();
    app.add_option("--threads", how.shared.threads, "threads (0: all cores); the image does not depend on it")
        ->check(CLI::Range(0u, 4096u))
        ->capture_default_str();
    app.add_flag("--lenient", how.lenient, "skip unknown words in the scene with a warning");
    app.add_flag("--no-progress", [&how](std::int64_t) { how.progress = false; },
                 "no progress bar (it is shown on a terminal only, after a second)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int status = app.exit(e);
        return status == 0 ? 0 : 2;
    }
    try {
        // ---- every argument, before any work ----
        const bool light_trace = how.method == "light-trace";
        how.trace.max_bounce = how.map.max_bounce;
        how.map.filter = *photon::parse_filter(how.filter);
        if (how.preview) how.map.gather_rays = 0;
        how.shared.width = how.width;
        how.shared.height = how.height;
        double stops = 0.0;
        const bool auto_exposure = how.exposure == "auto";
        if (!auto_exposure) {
            try {
                std::size_t used = 0;
                stops = std::stod(how.exposure, &used);
                if (used != how.exposure.size() || !std::isfinite(stops)) throw std::invalid_argument("");
            } catch (const std::exception&) {
                throw bad_argument("--exposure: expected a number of stops or auto, got '" + how.exposure + "'");
            }
        }
        const std::filesystem::path hdr_path(how.out);
        const std::string extension = hdr_path.extension().string();
        if (extension != ".pfm" && !(with_exr && extension == ".exr"))
            throw bad_argument("--out: " + how.out + ": the name must end in " + (with_exr ? ".exr or .pfm" : ".pfm (this build has no OpenEXR)"));
        std::filesystem::path png_path = hdr_path;
        png_path.replace_extension(".png");
        if (auto bad = photon::check(how.map)) throw bad_argument(*bad);
        if (auto bad = photon::check(how.trace)) throw bad_argument(*bad);
        if (auto bad = photon::check(how.sppm)) throw bad_argument(*bad);

        auto start = clock_type::now();
        const auto description = photon::read_scene_file(how.scene, {.lenient = how.lenient});
        for (const auto& w : description.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
        const auto scene = photon::make_scene<scene_type>(description);
        for (const auto& w : photon::energy_warnings(scene.materials())) std::fprintf(stderr, "warning: %s\n", w.c_str());
        if (scene.lights().empty())
            throw photon::parse_error({how.scene, 0, 0}, "the scene has no light: the image would be black");
        if (auto bad = photon::check_lights(scene.lights().size())) throw photon::parse_error({how.scene, 0, 0}, *bad);
        if (!scene.view()) std::printf("note: the scene has no camera; using the default one\n");
        const photon::camera view = photon::film_camera(scene.view().value_or(photon::camera{}), how.shared);
        if (auto bad = photon::check(how.shared, view)) throw bad_argument(*bad);
        if (processes.root()) { // only the writer probes (the ranks would race on one probe file)
            check_writable(hdr_path, "--out");
            check_writable(png_path, "--out (its .png)");
        }
        // What a pixel gets: light tracing splats photons on the film and casts no camera ray.
        const std::string per_pixel = how.method == "sppm"          ? "1 camera path an iteration a pixel"
                                      : how.method == "light-trace" ? "no camera rays (photons splatted)"
                                                                    : std::to_string(how.shared.samples_per_pixel) +
                                                                          " samples a pixel";
        std::printf("scene    %s read in %.3f s; film %d x %d, %s, %u thread%s, seed %llu\n",
                    how.scene.c_str(), seconds_since(start), view.width, view.height, per_pixel.c_str(),
                    how.shared.threads == 0 ? photon::hardware_threads() : how.shared.threads,
                    how.shared.threads == 1 ? "" : "s", static_cast<unsigned long long>(how.shared.seed));

        const auto write_image = [&](const photon::film& film, double& stops_used) {
            const photon::hdr_image image{film.width(), film.height(), film.pixels()};
            stops_used = auto_exposure ? photon::auto_exposure(image) : stops;
            photon::output_files files;
#ifdef PHOTON_RENDER_WITH_OPENEXR
            files.write(hdr_path, extension == ".exr" ? photon::exr_bytes(image) : photon::pfm_bytes(image));
#else
            files.write(hdr_path, photon::pfm_bytes(image));
#endif
            files.write(png_path, photon::examples::png_bytes(photon::tone_map(image, stops_used)));
            files.commit(); // temporaries renamed into place: a reader sees the old image or the new one
        };
        if (how.method == "sppm") {
            // ---- SPPM: iterations, checkpoints, Ctrl-C ----
            std::printf("sppm     %d iterations of %zu photons, radius %g, alpha %g, checkpoint %s\n",
                        how.sppm.iterations, how.sppm.photons_per_iteration, how.sppm.initial_radius, how.sppm.alpha,
                        how.checkpoint > 0 ? ("every " + std::to_string(how.checkpoint) + " iterations").c_str()
                                           : "at the end (and on Ctrl-C)");
            std::signal(SIGINT, on_interrupt);
            // The bar: the iteration under way, the mean time of the finished ones, and the run's
            // fraction, which the renderer reports while it traces (after each photon batch).
            photon::progress_bar bar(stderr, how.progress && isatty(fileno(stderr)) == 1);
            int completed = 0;
            double per = 0.0;
            how.shared.progress = [&](double fraction) {
                char label[96];
                if (completed > 0)
                    std::snprintf(label, sizeof label, "sppm %d/%d, %.3g s/it", std::min(completed + 1, how.sppm.iterations),
                                  how.sppm.iterations, per);
                else
                    std::snprintf(label, sizeof label, "sppm 1/%d", how.sppm.iterations);
                bar.update(label, fraction);
            };
            photon::sppm_renderer renderer(scene, view, how.sppm, how.shared);
            // Several ranks: each iteration shared through the cluster's all-gather (render/sppm_shard.hpp),
            // after a round in which the ranks agree whether one was interrupted; the photon
            // batches handed out from the cluster's tickets as the ranks come free; the grid built
            // by the ranks together when they share memory (the cluster's team).
            const bool shared_run = processes.ranks() > 1;
            if (shared_run) processes.start_tickets();
            photon::ticketed_exchange exchange(
                photon::sppm_share{processes.rank(), processes.ranks()},
                [&processes](std::span<const std::byte> mine) { return processes.gather_views(mine); },
                [&processes] { return processes.take_ticket(); });
            photon::sppm_sent sent;
            std::size_t state_sent = 0; // the state rounds' bytes (before each image written)
            int state_rounds = 0;
            start = clock_type::now();
            double stops_used = 0.0;
            int written = 0;
            double first_iteration = 0.0; // wall seconds to the end of the first iteration
            while (renderer.iterations_done() < how.sppm.iterations) {
                if (shared_run ? photon::any_stops(exchange, interrupted != 0) : interrupted != 0) {
                    interrupted = 1;
                    break;
                }
                if (shared_run) {
                    sent += photon::iterate_sharded(renderer, exchange, processes.team());
                } else {
                    renderer.iterate();
                }
                const int done = renderer.iterations_done();
                completed = done;
                per = seconds_since(start) / done;
                if (done == 1) first_iteration = per;
                if (how.checkpoint > 0 && done % how.checkpoint == 0 && done < how.sppm.iterations) {
                    if (shared_run) { // each rank owns only its rows
                        state_sent += photon::gather_state(renderer, exchange);
                        ++state_rounds;
                    }
                    if (processes.root()) write_image(renderer.image(), stops_used);
                    written = done;
                }
            }
            bar.finish();
            const int done = renderer.iterations_done();
            const double total = seconds_since(start);
            if (shared_run && done > 0 && written != done) {
                state_sent += photon::gather_state(renderer, exchange);
                ++state_rounds;
            }
            // Each rank's stages (processor seconds) and waits in the rounds, for rank 0 to print.
            std::vector<std::vector<std::byte>> stages;
            if (shared_run) {
                const photon::sppm_profile& pr = renderer.profile();
                const double mine[7] = {pr.camera.cpu, pr.grid.cpu, pr.photons.cpu, pr.merge.cpu, pr.update.cpu,
                                        sent.camera_wait, sent.photon_wait};
                for (const auto part : exchange.all_gather(std::as_bytes(std::span(mine))))
                    stages.emplace_back(part.begin(), part.end());
            }
            if (done > 0 && written != done && processes.root()) write_image(renderer.image(), stops_used);
            processes.check(); // under MPI: a rank that failed meets the others here (none is left waiting)
            const photon::dvec3 mean = renderer.image().mean();
            std::printf("render   sppm %d iteration%s in %.3f s (%.3g s an iteration)%s\n", done, done == 1 ? "" : "s", total,
                        done > 0 ? total / done : 0.0, interrupted ? "; interrupted" : "");
            // The first iteration apart: it grows the buffers (and, on several ranks, the shared
            // window) and has the largest radii, so the others show the pace of a long run.
            if (done > 1)
                std::printf("pace     the first iteration in %.4f s, the other %d in %.4f s an iteration\n", first_iteration,
                            done - 1, (total - first_iteration) / (done - 1));
            if (shared_run && done > 0) {
                // Rank 0's share: its rows' pixels and the photons of the batches it was handed
                // (sppm_wire.hpp's sizes).
                const auto [row0, row1] = photon::share_range(std::size_t(view.height), exchange.share());
                const double pixels = double((row1 - row0) * std::size_t(view.width));
                const double photons = double(sent.traced) / done;
                std::printf("exchange rank 0 of %u sent an iteration %.1f bytes a pixel of its %g (visible points, radii%s) and "
                            "%.1f bytes a photon of its %g (splats, by owner in each batch; the batches handed out as it came "
                            "free); and %.1f bytes a pixel an image written (its pixels' state)\n",
                            processes.ranks(), double(sent.camera) / done / pixels, pixels,
                            processes.team() ? ": written into the memory the ranks share instead" : "",
                            photons > 0.0 ? double(sent.photons) / done / photons : 0.0, photons,
                            double(state_sent) / std::max(1, state_rounds) / pixels);
                for (std::size_t r = 0; r < stages.size(); ++r) {
                    double t[7] = {};
                    if (stages[r].size() == sizeof t) std::memcpy(t, stages[r].data(), sizeof t);
                    std::printf("stages   rank %zu: cpu s camera %.3f, grid %.3f, photons %.3f, merge %.3f, update %.3f; "
                                "wall s in the camera rounds %.3f, photon rounds %.3f\n",
                                r, t[0], t[1], t[2], t[3], t[4], t[5], t[6]);
                }
            }
            if (done == 0) {
                std::printf("wrote    nothing: interrupted before the first iteration ended\n");
                return 130;
            }
            std::printf("wrote    %s (linear radiance, W sr^-1 m^-2; mean %.6g %.6g %.6g) and %s (exposure %+.3g stops%s, "
                        "sRGB) after %d iterations\n",
                        hdr_path.string().c_str(), mean.x, mean.y, mean.z, png_path.string().c_str(), stops_used,
                        auto_exposure ? ", auto" : "", done);
            return interrupted ? 130 : 0;
        }

        photon::film film;
        if (light_trace) {
            // ---- light tracing: the reference (unbiased where the camera first sees a diffuse surface) ----
            start = clock_type::now();
            photon::progress_bar bar(stderr, how.progress && isatty(fileno(stderr)) == 1);
            how.shared.progress = [&bar](double fraction) { bar.update("trace", fraction); };
            const photon::light_trace_result traced = photon::light_trace(scene, view, how.shared, how.trace);
            bar.finish();
            const auto mask = photon::light_trace_coverage(scene, view, how.shared);
            const auto covered = std::count(mask.begin(), mask.end(), std::uint8_t(1));
            std::printf("trace    %llu photons a light in %.3f s; image mean %.6g +- %.2g (1 SE); %lld of %zu pixels "
                        "see a diffuse surface first (the rest are not a reference)\n",
                        static_cast<unsigned long long>(traced.photons), seconds_since(start), traced.image_mean.x,
                        traced.image_mean_error.x, static_cast<long long>(covered), mask.size());
            film = traced.image;
        } else {
            // ---- photon maps ----
            start = clock_type::now();
            how.shared.sharing = processes.sharing(how.shared.threads == 0 ? photon::hardware_threads() : how.shared.threads);
            const photon::render_maps maps = photon::build_render_maps(scene, how.map, how.shared);
            for (const photon::pass_stats* s : {&maps.caustic_stats, &maps.global_stats}) {
                const char* kind = s->kind == photon::photon_kind::caustic ? "caustic" : "global";
                if (s->skipped) std::printf("%-8s skipped: %s\n", kind, s->note.c_str());
                else
                    std::printf("%-8s %zu deposits from %llu photons\n", kind, s->stored,
                                static_cast<unsigned long long>(s->emitted));
                if (s->gave_up) std::printf("%-8s warning: %s\n", "", s->note.c_str());
            }
            std::printf("maps     shot and built in %.3f s (k %zu, r_max %g, filter %s)\n", seconds_since(start),
                        how.map.k, how.map.max_radius, how.filter.c_str());

            // ---- render ----
            start = clock_type::now();
            photon::progress_bar bar(stderr, how.progress && isatty(fileno(stderr)) == 1);
            how.shared.progress = [&bar](double fraction) { bar.update("render", fraction); };
            std::tie(how.shared.first_row, how.shared.rows) = processes.rows(view.height); // this rank's rows
            film = photon::photon_map_renderer(scene, maps, how.map).render(view, how.shared);
            processes.gather_rows(film); // rank 0's film gets every rank's rows, in row order
            bar.finish();
            std::printf("render   %s in %.3f s\n",
                        how.map.gather_rays == 0 ? "preview (global map at the hit)"
                                                 : ("final gathering, " + std::to_string(how.map.gather_rays) + " rays").c_str(),
                        seconds_since(start));
        }

        // ---- write, all or nothing: rank 0, once every rank has succeeded ----
        processes.root_writes([&] {
            start = clock_type::now();
            const photon::hdr_image image{film.width(), film.height(), film.pixels()};
            if (auto_exposure) stops = photon::auto_exposure(image);
            photon::output_files files;
#ifdef PHOTON_RENDER_WITH_OPENEXR
            files.write(hdr_path, extension == ".exr" ? photon::exr_bytes(image) : photon::pfm_bytes(image));
#else
            files.write(hdr_path, photon::pfm_bytes(image));
#endif
            files.write(png_path, photon::examples::png_bytes(photon::tone_map(image, stops)));
            files.commit();
            const photon::dvec3 mean = film.mean();
            std::printf("wrote    %s (linear radiance, W sr^-1 m^-2; mean %.6g %.6g %.6g) and %s (exposure %+.3g stops%s, "
                        "sRGB) in %.3f s\n",
                        hdr_path.string().c_str(), mean.x, mean.y, mean.z, png_path.string().c_str(), stops,
                        auto_exposure ? ", auto" : "", seconds_since(start));
        });
        return 0;
    } catch (const photon::sharing_failure& e) { // another rank failed (or this one, told back)
        return processes.failed(e);
    } catch (const bad_argument& e) {
        return processes.fail(2, e.what());
    } catch (const photon::parse_error& e) {
        return processes.fail(2, e.what());
    } catch (const std::exception& e) {
        return processes.fail(1, e.what());
    }
}

int photon::examples::program_main(int argc, char** argv, cluster& processes) {
    return run_program(argc, argv, processes);
}
