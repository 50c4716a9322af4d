// The convergence study at CI size (rendering-notes, "References that check an image"; the full
// table comes from bench/render_bench.cpp): on cornell-glass (a glass ball's caustic on a diffuse
// floor, coloured walls), the photon-map image approaches a light-traced reference on the pixels
// the reference covers as the photons grow, k growing as sqrt(N) (the consistent schedule: the
// estimate's bias falls with the radius, its variance ~1/k with k) and the camera samples fixed.
// The reference (light tracing, its own seed) is unbiased there, and its own noise is taken out
// of the squared error (render/image_error.hpp: E (x - y)^2 = (x - L)^2 + s^2).
// The assertion is robust, not tuned: the error at 16x the photons is below the error at 1x, for
// relMSE and for the noise-corrected MSE. What it would reject: a photon-map image that does not
// converge to the reference (a wrong caustic weight, a double-counted term: a bias that does not
// shrink with photons), or a reference that disagrees with it.
#include <photon/render/image_error.hpp>
#include <photon/render/light_tracer.hpp>
#include <photon/render/photon_map_renderer.hpp>
#include <photon/scene/build.hpp>
#include <photon/scene/parser.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace photon;
using scene_t = scene<sphere, plane>;

TEST_CASE("cornell-glass: the photon-map image approaches the light-traced reference as photons grow",
          "[render][light-trace][convergence]") {
    const auto s = make_scene<scene_t>(read_scene_file(std::string(PHOTON_SCENES_DIR) + "/cornell-glass.txt"));
    render_options shared;
    shared.width = 32;
    shared.height = 24;
    shared.threads = 2;
    shared.seed = 101;
    const light_trace_result reference = light_trace(s, *s.view(), shared, {.photons = 1'000'000});
    const auto mask = light_trace_coverage(s, *s.view(), shared);
    INFO("reference: light tracing, 1e6 photons, seed 101; maps and camera: seed 7");
    shared.seed = 7;
    shared.samples_per_pixel = 16;
    struct row {
        std::size_t photons, k;
        image_error error;
    };
    std::vector<row> rows;
    for (const auto& [photons, k] : {std::pair<std::size_t, std::size_t>{4'000, 16}, {16'000, 32}, {64'000, 64}}) {
        photon_map_options o;
        o.caustic_photons = o.global_photons = photons;
        o.k = k;
        o.gather_rays = 0; // the preview: its bias, the study's subject, dominates its error
        const render_maps maps = build_render_maps(s, o, shared);
        const film image = photon_map_renderer(s, maps, o).render(*s.view(), shared);
        rows.push_back({photons, k, compare_images(image, reference.image, mask, reference.standard_error)});
    }
    // Measured (seed 7/101): relMSE 8.6e-4, 3.3e-4, 1.6e-4; RMSE 3.5e-3, 2.5e-3, 2.1e-3.
    for (const row& r : rows)
        UNSCOPED_INFO("photons " << r.photons << ", k " << r.k << ": RMSE " << r.error.rmse << ", relMSE " << r.error.rel_mse
                        << ", noise-corrected MSE " << r.error.noise_corrected_mse << " over " << r.error.pixels
                        << " pixels");
    CHECK(rows.back().error.rel_mse < rows.front().error.rel_mse);
    CHECK(rows.back().error.noise_corrected_mse < rows.front().error.noise_corrected_mse);
    CHECK(rows.front().error.pixels > mask.size() / 2);
}
