#pragma once
/// \file
/// `render_pixels`: the deterministic per-pixel loop methods that trace from the camera share
/// (photon-map rendering, SPPM's camera pass). Each pixel is one job: pixel p (row-major, top row
/// first) opens `pcg32::keyed(camera_stream(seed, p, iteration))` and draws, for each of its
/// `samples_per_pixel` samples in order, a jitter (u, v) uniform in [0, 1)^2 of its square
/// (`camera::pixel_ray`) and then whatever the method draws for that sample. The pixel's value is
/// the mean of its samples, summed in sample order. Which thread renders a pixel never changes
/// what it draws or how its sum rounds, so the film has the same bits for any thread count.
#include <photon/core/parallel.hpp>
#include <photon/math/ray.hpp>
#include <photon/random/pcg32.hpp>
#include <photon/render/film.hpp>
#include <photon/render/render_options.hpp>
#include <photon/scene/camera.hpp>

#include <algorithm>
#include <atomic>
#include <concepts>
#include <cstddef>
#include <mutex>

namespace photon {

/// What a camera-side method computes for one sample: the radiance along a camera ray, drawing
/// what it needs from the pixel's stream.
template <class F>
concept camera_sample_function = std::invocable<F&, const ray_t&, pcg32&> &&
                                 std::convertible_to<std::invoke_result_t<F&, const ray_t&, pcg32&>, dvec3>;

/// Renders the film of camera `c` (its width x height; see `film_camera`) with `radiance(ray, rng)`
/// per sample, on rows [options.first_row, + options.rows) only (all rows by default: the others
/// stay black; a row's pixels do not depend on which rows are rendered). `make_radiance()` is called once per worker chunk, so per-thread state (a
/// radiance_estimator's buffers) lives in the functor it returns.
template <class Make>
[[nodiscard]] film render_pixels(const camera& c, const render_options& options, Make&& make_radiance,
                                 std::uint64_t iteration = 0) {
    using radiance_fn = std::invoke_result_t<Make&>;
    static_assert(camera_sample_function<radiance_fn>,
                  "photon::render_pixels: make_radiance() must return a photon::camera_sample_function");
    film out(c.width, c.height);
    const int spp = options.samples_per_pixel < 1 ? 1 : options.samples_per_pixel;
    // Rows [first, first + rows) (options.first_row, options.rows): a share of the film.
    const std::size_t first = std::size_t(std::clamp(options.first_row, 0, c.height));
    const std::size_t rows = options.rows > 0 ? std::min(std::size_t(options.rows), std::size_t(c.height) - first)
                                              : std::size_t(c.height) - first;
    std::atomic<std::size_t> rows_done{0};
    std::mutex progress_mutex;
    // One chunk = one row: enough work a chunk, and rows balance the glass sphere's slow rows.
    parallel_for(rows, options.threads, 1, [&](std::size_t begin, std::size_t end) {
        radiance_fn radiance = make_radiance();
        for (std::size_t row = first + begin; row < first + end; ++row) {
            for (int column = 0; column < c.width; ++column) {
                const std::size_t p = out.index(column, int(row));
                pcg32 rng = pcg32::keyed(camera_stream(options.seed, p, iteration));
                const int j = c.height - 1 - int(row); // the camera's row, up from the bottom
                dvec3 sum(0.0);
                for (int s = 0; s < spp; ++s) {
                    const double u = rng.uniform();
                    const double v = rng.uniform();
                    sum += dvec3(radiance(c.pixel_ray(column, j, u, v), rng));
                }
                out.pixels()[p] = sum / double(spp);
            }
            const std::size_t done = rows_done.fetch_add(1) + 1;
            if (options.progress) {
                const std::lock_guard lock(progress_mutex);
                options.progress(double(done) / double(rows));
            }
        }
    });
    return out;
}

} // namespace photon
