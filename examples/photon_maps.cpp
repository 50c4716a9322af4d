// photon-maps: pictures of Jensen's two photon maps. Reads a scene, shoots the caustic and the
// global map by the BSDF (trace/jensen.hpp), builds the kd-tree maps (map/) and, for each pixel,
// follows the camera ray through the pixel's point on the image plane z = 0 to its first hit and
// evaluates there the map's irradiance estimate E (W/m^2, k nearest deposits within --max-radius
// on the side facing the eye, box filter). Writes DIR/caustic-irradiance.png and
// DIR/global-irradiance.png in false colour (log scales with a scale bar labelled in W/m^2: the
// caustic one from its brightest pixel down 5 decades, the global one from the 99.5th percentile of
// its pixels down 3, so that the bright caustic saturates there and the indirect light shows;
// --caustic-top/--global-top and --*-decades change them), and prints each picture's range and
// its mean over the diffuse pixels.
// Pixels whose first hit has no diffuse lobe (mirror, glass, ambient-only surfaces: nothing is ever
// deposited there) are drawn hatched gray; pixels that see nothing, black.
// Exit status: 0 done, 2 bad scene or argument (nothing written), 1 any other failure.
#include <photon/io/output_files.hpp>
#include <photon/map/photon_map.hpp>
#include <photon/map/radiance_estimate.hpp>
#include <photon/photon.hpp>
#include <photon/trace/jensen.hpp>

#include "arguments.hpp"
#include "png.hpp"

#include "false_colour.hpp"

#include <CLI/CLI.hpp>
#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace {

using scene_type = photon::scene<photon::sphere, photon::plane>;

struct settings {
    std::string scene;
    std::size_t caustic = 200'000;
    std::size_t global = 200'000;
    std::size_t k = 100;
    double max_radius = 0.5;
    double caustic_decades = 5.0, global_decades = 3.0;
    double caustic_top = 100.0, global_top = 99.5; ///< percentiles of the lit pixels the scales top at
    int width = 0, height = 0;
    std::uint64_t seed = 1;
    int max_bounce = 50;
    unsigned threads = photon::hardware_threads();
    std::string out = "out";
};

/// What each pixel sees: its first hit, the side of it facing the eye, and its kind.
struct pixel_hits {
    std::vector<photon::dvec3> point, side;
    std::vector<int> kind; // 1: diffuse surface, 0: no diffuse lobe, -1: nothing
};

pixel_hits first_hits(const scene_type& scene, const photon::camera& view) {
    const photon::course_bsdf bsdf;
    const std::size_t n = std::size_t(view.width) * std::size_t(view.height);
    pixel_hits out{std::vector<photon::dvec3>(n), std::vector<photon::dvec3>(n), std::vector<int>(n, -1)};
    for (int row = 0; row < view.height; ++row) {
        for (int i = 0; i < view.width; ++i) {
            // Row 0 of the written image is j = H - 1 (camera.hpp).
            const photon::dvec3 through = view.pixel_point(i, view.height - 1 - row);
            const photon::dvec3 dir = glm::normalize(through - view.viewpoint);
            const auto h = scene.closest_hit(photon::ray_t(view.viewpoint, dir));
            const std::size_t at = std::size_t(row) * std::size_t(view.width) + std::size_t(i);
            if (!h) continue;
            const photon::dvec3 normal(h->normal);
            out.point[at] = photon::dvec3(h->point);
            out.side[at] = glm::dot(normal, dir) < 0.0 ? normal : -normal;
            out.kind[at] = bsdf.has_diffuse(scene.material_at(*h)) ? 1 : 0;
        }
    }
    return out;
}

/// The irradiance picture of one map, in false colour; prints its figures.
photon::raster picture(const char* name, const photon::photon_map& map, const pixel_hits& hits,
                       const photon::camera& view, const settings& how, double percentile, double decades) {
    const std::size_t n = hits.kind.size();
    std::vector<double> e(n, 0.0); // luminance-like mean of the RGB irradiance
    photon::parallel_for(std::size_t(view.height), how.threads, 1, [&](std::size_t begin, std::size_t end) {
        photon::radiance_estimator<photon::box_filter> estimator({.k = how.k, .max_radius = how.max_radius});
        for (std::size_t row = begin; row < end; ++row)
            for (std::size_t i = 0; i < std::size_t(view.width); ++i) {
                const std::size_t at = row * std::size_t(view.width) + i;
                if (hits.kind[at] != 1 || map.empty()) continue;
                e[at] = photon::mean(estimator.irradiance(map, hits.point[at], hits.side[at]));
            }
    });
    double sum = 0.0, top = 0.0;
    std::size_t diffuse = 0;
    std::vector<double> lit;
    for (std::size_t at = 0; at < n; ++at) {
        if (hits.kind[at] != 1) continue;
        ++diffuse;
        sum += e[at];
        if (e[at] > 0.0) lit.push_back(e[at]);
    }
    // The scale's top: a percentile of the lit pixels (below 100, a few hot pixels do not
    // compress the rest; above it the colour saturates).
    if (!lit.empty()) {
        std::sort(lit.begin(), lit.end());
        top = lit[std::min(lit.size() - 1, std::size_t(double(lit.size() - 1) * percentile / 100.0))];
    }
    std::printf("%-8s %zu deposits; %zu diffuse pixels of %zu, mean E %.6g W/m^2, max %.6g, scale %.3g..%.3g "
                "(top: percentile %g of the lit pixels), %zu pixels at 0\n",
                name, map.size(), diffuse, n, diffuse ? sum / double(diffuse) : 0.0,
                lit.empty() ? 0.0 : lit.back(), top * std::pow(10.0, -decades), top, percentile, diffuse - lit.size());
    return photon::examples::false_colour_picture(e, hits.kind, view.width, view.height, top, decades);
}

} // namespace

int main(int argc, char** argv) {
    settings how;
    CLI::App app{"Draws the irradiance of Jensen's caustic and global photon maps through the scene's camera "
                 "(false colour, log scale, PNG)."};
    app.add_option("scene", how.scene, "scene file (e.g. scenes/cornell-glass.txt)")->required()->check(CLI::ExistingFile);
    app.add_option("--caustic", how.caustic, "caustic map deposits")->check(CLI::Range(std::size_t(0), std::size_t(50'000'000)))->capture_default_str();
    app.add_option("--global", how.global, "global map deposits")->check(CLI::Range(std::size_t(1), std::size_t(50'000'000)))->capture_default_str();
    app.add_option("--k", how.k, "deposits an estimate gathers")->check(CLI::Range(std::size_t(1), std::size_t(100'000)))->capture_default_str();
    app.add_option("--max-radius", how.max_radius, "largest gathering radius (scene units)")->check(CLI::PositiveNumber)->capture_default_str();
    app.add_option("--caustic-decades", how.caustic_decades, "decades the caustic picture's log scale spans")->check(CLI::Range(0.5, 12.0))->capture_default_str();
    app.add_option("--global-decades", how.global_decades, "decades the global picture's log scale spans")->check(CLI::Range(0.5, 12.0))->capture_default_str();
    app.add_option("--caustic-top", how.caustic_top, "percentile of the lit pixels the caustic scale tops at")->check(CLI::Range(1.0, 100.0))->capture_default_str();
    app.add_option("--global-top", how.global_top, "percentile of the lit pixels the global scale tops at")->check(CLI::Range(1.0, 100.0))->capture_default_str();
    app.add_option("--width", how.width, "picture width (0: the camera's)")->check(CLI::Range(0, 8192));
    app.add_option("--height", how.height, "picture height (0: the camera's)")->check(CLI::Range(0, 8192));
    app.add_option("--seed", how.seed, "random seed")
        ->check(photon::examples::whole_number(std::numeric_limits<std::uint64_t>::max()))
        ->capture_default_str();
    app.add_option("--max-bounce", how.max_bounce, "stop paths after this many bounces")->check(CLI::Range(0, 100000))->capture_default_str();
    app.add_option("--threads", how.threads, "threads (0: all cores)")->check(CLI::Range(0u, 4096u))->capture_default_str();
    app.add_option("--out", how.out, "output folder")->capture_default_str();
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int status = app.exit(e);
        return status == 0 ? 0 : 2;
    }
    try {
        const auto description = photon::read_scene_file(how.scene);
        for (const auto& w : description.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
        const auto scene = photon::make_scene<scene_type>(description);
        for (const auto& w : photon::energy_warnings(scene.materials())) std::fprintf(stderr, "warning: %s\n", w.c_str());
        if (scene.lights().empty())
            throw photon::parse_error({how.scene, 0, 0}, "the scene has no light: there is nothing to shoot");
        photon::camera view = scene.view().value_or(photon::camera{});
        if (how.width > 0) view.width = how.width;
        if (how.height > 0) view.height = how.height;
        if (view.width < 2 || view.height < 2)
            throw photon::parse_error({how.scene, 0, 0}, "the picture needs at least 2 x 2 pixels");

        // The output folder, before any work: a bad --out is a bad argument (exit 2).
        const std::filesystem::path dir(how.out);
        std::error_code failed;
        std::filesystem::create_directories(dir, failed);
        if (failed || !std::filesystem::is_directory(dir))
            throw photon::parse_error({how.out, 0, 0}, "cannot create the output folder" +
                                                           (failed ? ": " + failed.message() : std::string()));

        const photon::jensen_tracer tracer(scene, {.seed = how.seed, .max_bounce = how.max_bounce, .threads = how.threads});
        auto maps = tracer.shoot(how.caustic, how.global);
        for (const auto* r : {&maps.caustic, &maps.global}) {
            const char* kind = r->stats.kind == photon::photon_kind::caustic ? "caustic" : "global";
            if (r->stats.skipped || r->stats.gave_up) std::printf("%-8s note: %s\n", kind, r->stats.note.c_str());
            std::printf("%-8s %zu deposits from %llu photons\n", kind, r->deposits.size(),
                        static_cast<unsigned long long>(r->stats.emitted));
        }
        const photon::photon_map caustic(std::move(maps.caustic.deposits));
        const photon::photon_map global(std::move(maps.global.deposits));
        const pixel_hits hits = first_hits(scene, view);
        std::size_t dull = 0;
        for (int k : hits.kind) dull += k == 0;
        if (dull > 0)
            std::printf("note: %zu pixels see a surface with no diffuse lobe (mirror, glass or ambient only): "
                        "nothing is deposited there; drawn hatched gray\n", dull);

        photon::output_files files;
        files.write(dir / "caustic-irradiance.png", photon::examples::png_bytes(picture("caustic", caustic, hits, view, how, how.caustic_top, how.caustic_decades)));
        files.write(dir / "global-irradiance.png", photon::examples::png_bytes(picture("global", global, hits, view, how, how.global_top, how.global_decades)));
        files.commit();
        std::printf("wrote %s/{caustic,global}-irradiance.png\n", how.out.c_str());
        return 0;
    } catch (const photon::parse_error& e) {
        std::fprintf(stderr, "photon-maps: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "photon-maps: %s\n", e.what());
        return 1;
    }
}
